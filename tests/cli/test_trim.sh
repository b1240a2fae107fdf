#!/bin/sh
# trim: the steady flight, printed with units and residuals, written into
# the case's init.* so that `run` starts from it and `print` shows it; and
# trims that cannot exist, each with its reason and the case unchanged.
. tests/lib.sh

# Option 1, the drone: printed values with units, residuals, then what
# `print` shows is the trim, and a 20-s run keeps it.
run_dmf -q data/drone.dmf -c 'set store.runs off; trim; print alpha vT gamma theta; run 20; print alpha vT gamma'
assert_rc "trim of the option-1 drone" 0
assert_match "header: what was free" "$OUT" "^# trim: steady flight of vehicle 'drone', case 'drone-glide' \(aero linear\): vT, alpha, gamma free"
assert_match "vT in m/s" "$OUT" "^vT +[0-9.]+ m/s$"
assert_match "alpha in deg" "$OUT" "^alpha +[-0-9.e]+ deg$"
assert_match "gamma in deg" "$OUT" "^gamma +-[0-9.]+ deg$"
assert_match "theta in deg" "$OUT" "^theta +-[0-9.]+ deg$"
assert_match "a residual per equation" "$OUT" "^dq/dt +[-0-9.e]+ deg/s\^2$"
vT=$(printf '%s\n' "$OUT" | awk '$1 == "vT" { print $2 }')
gamma=$(printf '%s\n' "$OUT" | awk '$1 == "gamma" { print $2 }')
at0=$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 1p)
at20=$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 2p)
assert_rel "print shows the trimmed vT" "$(field 2 "$at0")" "$vT" 1e-9
assert_rel "print shows the trimmed gamma" "$(field 3 "$at0")" "$gamma" 1e-9
assert_close "20 s later alpha is the same to 1e-6 deg" "$(field 1 "$at20")" "$(field 1 "$at0")" 1e-6
assert_rel "and vT to 1e-6" "$(field 2 "$at20")" "$(field 2 "$at0")" 1e-6
assert_close "and gamma to 1e-6 deg" "$(field 3 "$at20")" "$(field 3 "$at0")" 1e-6

# The JetStar's trim is its reference condition: u0 = 136.33 m/s, level.
run_dmf -q data/jetstar.dmf -c 'set store.runs off; trim; show init.uI init.wI init.theta init.q'
assert_match "JetStar: vT = u0" "$OUT" "^vT +136\.33 m/s$"
assert_match "JetStar: init.uI = -u0 (forward is -X)" "$OUT" "^init\.uI = -136\.33 m/s$"
assert_match "JetStar: level" "$OUT" "^init\.theta = 0 deg$"

# Option 2, the thesis' case 3: the steady glide with the prerolled wake.
# The stationary values of a 150-s simulation from the case's start
# (theta 1.66 deg, 20 m/s; `run 150; print alpha vT gamma` after
# scripts/thesis/case3.dmf without its run, OMP_NUM_THREADS=1) are
# alpha = 2.39962 deg, vT = 14.7109 m/s, gamma = -3.42639 deg (its phugoid
# still swings gamma by +-0.006 deg between 130 and 150 s); the trim gives
# them to the issue's 0.2 % (alpha, vT) and 0.5 % (gamma).  That simulation
# takes minutes, too slow for make check, so its values are written here;
# that a run from the trim stays put is tested in tests/unit/test_trim.c.
# The simulation flew the uniform spanwise spacing of the time (the drone
# now has cosine panels, whose trim is 1.1 % faster): so does this trim.
run_dmf -q data/drone.dmf -c 'case copy drone-glide c3; set aero uvlm; set init.theta 1.66
set wing.spacing uniform; set tail.incidence -2.58; set store.runs off; trim'
assert_match "option 2: the model named" "$OUT" "\(aero uvlm\): vT, alpha, gamma free"
assert_rel "case 3: alpha of the 150-s simulation to 0.2 %" "$(printf '%s\n' "$OUT" | awk '$1 == "alpha" { print $2 }')" 2.39962 0.002
assert_rel "case 3: vT to 0.2 %" "$(printf '%s\n' "$OUT" | awk '$1 == "vT" { print $2 }')" 14.7109 0.002
assert_rel "case 3: gamma to 0.5 %" "$(printf '%s\n' "$OUT" | awk '$1 == "gamma" { print $2 }')" -3.42639 0.005

# trim vT frees the tail incidence and writes it into the vehicle.
run_dmf -q data/drone.dmf -c 'case copy drone-glide c3; set aero uvlm; set init.theta 1.66
set tail.incidence -2.58; set store.runs off; trim vT 57.6 km/h; show tail.incidence; print vT'
assert_match "trim vT: alpha, gamma and the control free" "$OUT" "alpha, gamma and the control free"
assert_match "trim vT: the speed in a unit" "$OUT" "^vT +16 m/s$"
tail=$(printf '%s\n' "$OUT" | awk '$1 == "tail.incidence" { print $2 }')
assert_match "trim vT: tail.incidence printed" "$tail" "^-?[0-9.]+$"
shown=$(printf '%s\n' "$OUT" | awk '$1 == "tail.incidence" && $2 == "=" { print $3 }')
assert_rel "trim vT: tail.incidence set to it" "$shown" "$tail" 1e-9
assert_rel "trim vT: print shows 16 m/s" "$(printf '%s\n' "$OUT" | tail -1)" 16 1e-12

# A flapping wing: the periodic flight (coarse here, dt 0.002 s and f = 1 Hz,
# to be quick; the thesis' case is in tests/unit/test_trim.c).
run_dmf -q data/drone.dmf -c 'case copy drone-glide c5; set aero uvlm; set dt 0.002
set tail.incidence -2.58; set flap.h0 0.1; set flap.f 1; set store.runs off; trim; print q'
assert_rc "periodic trim" 0
assert_match "periodic: the header" "$OUT" "^# trim: periodic flight of vehicle 'drone', case 'c5' \(aero uvlm, period 1 s\): the state at the start of a cycle"
assert_match "periodic: q at the cycle start" "$OUT" "^q +[-0-9.e]+ deg/s$"
assert_match "periodic: the cycle means" "$OUT" "^mean_vT +[0-9.]+ m/s$"
assert_match "periodic: mean_gamma" "$OUT" "^mean_gamma +-[0-9.]+ deg$"
assert_match "periodic: the residual of one period" "$OUT" "^theta\(T,2T\)-theta\(0\) +[-0-9.e]+ deg$"
q=$(printf '%s\n' "$OUT" | awk '$1 == "q" { print $2 }')
assert_close "periodic: init.q is the cycle start's q" "$(printf '%s\n' "$OUT" | tail -1)" "$q" 1e-8

# trim gamma: the flight-path angle fixed, the thrust (input thrust, along
# the body axis) free; option 1, the drone climbing less steeply than its
# glide: a 20-s run keeps gamma to 1e-6 deg.
run_dmf -q data/drone.dmf -c 'set store.runs off; trim gamma -3; show thrust; print gamma vT; run 20; print gamma vT'
assert_rc "trim gamma -3" 0
assert_match "trim gamma: vT, alpha and the thrust free" "$OUT" "vT, alpha and the thrust \(gamma fixed\) free"
assert_match "trim gamma: the thrust in N" "$OUT" "^thrust +[0-9.]+ N$"
assert_match "trim gamma: written into the case's input" "$OUT" "^thrust = [0-9.]+ N"
at0=$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 1p)
at20=$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 2p)
assert_close "trim gamma: print shows gamma -3 deg" "$(field 1 "$at0")" -3 1e-9
assert_close "trim gamma: 20 s later gamma is the same to 1e-6 deg" "$(field 1 "$at20")" -3 1e-6
assert_rel "trim gamma: and vT to 1e-6" "$(field 2 "$at20")" "$(field 2 "$at0")" 1e-6

# trim vT on option 1 frees the elevator de when the vehicle has a Cmde.
run_dmf -q data/drone.dmf -c 'set store.runs off; set Cmde -0.5; set Czde -0.3; trim vT 22; show de; print vT; run 20; print vT'
assert_rc "option 1, trim vT 22 with a Cmde" 0
assert_match "trim vT: de printed" "$OUT" "^de +-?[0-9.]+ deg$"
assert_match "trim vT: de written" "$OUT" "^de = -?[0-9.]+ deg"
assert_rel "trim vT: print shows 22 m/s" "$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 1p)" 22 1e-12
assert_rel "trim vT: 20 s later vT is 22 m/s to 1e-6" "$(printf '%s\n' "$OUT" | grep -v '^[#a-zA-Z]' | sed -n 2p)" 22 1e-6

# excite trim: the trimmed flight started on a mode of `modes trim` (the
# option-1 drone: its phugoid, 13.57 s, damping 0.150): a 120-s run swings
# at that period and damping (period_uB, zeta_uB from its peaks).
run_dmf -q data/drone.dmf -c 'set store.runs off; modes trim'
period=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $6 }')
zeta=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $4 }')
run_dmf -q --db "$TMPD/excite.db" data/drone.dmf -c 'excite trim phugoid 0.01; run 120; metrics uB'
assert_rc "excite trim phugoid" 0
line=$(printf '%s\n' "$OUT" | awk '$1 == "uB"')
assert_rel "excite trim phugoid: the run's period_uB is the mode's (0.1 %)" "$(field 9 "$line")" "$period" 0.001
assert_rel "excite trim phugoid: its zeta_uB is the mode's (1 %)" "$(field 11 "$line")" "$zeta" 0.01
run_dmf -q data/drone.dmf -c 'excite trim nosuch'
assert_match "excite trim: an unknown mode names those there are" "$ERR" \
    "^-c:1: excite trim: no mode named 'nosuch'; \`modes trim\` has: short-period phugoid"
run_dmf -q data/drone.dmf -c 'excite trim'
assert_match "excite trim: the usage without a mode" "$ERR" "usage: excite trim MODE \[AMPLITUDE\]"

# Impossible trims: one line each naming the reason, exit status 1 (that
# the case is unchanged is tested in tests/unit/test_trim.c: a script
# stops at its first error).
impossible() { # NAME SETUP TRIM REGEX
    run_dmf -q data/drone.dmf -c "set store.runs off; $2; $3"
    assert_rc "$1: fails" 1
    assert_match "$1: says why" "$ERR" "$4"
    assert_lines "$1: one line" "$ERR" 1
}
impossible "aero none" "set aero none" "trim" \
    "^-c:[0-9]+: trim: aero none makes no aerodynamic force, so nothing holds the weight"
impossible "option 1 without a Cmde" "set aero linear" "trim vT 15" \
    "trim vT: the vehicle's Cmde is 0, so the elevator de makes no pitching moment"
impossible "a vertical flight path" "set aero linear" "trim gamma 85" \
    "trim gamma: 85 deg is out of range; allowed: between -80 and 80 deg"
impossible "trim gamma of a flapping wing" "set aero uvlm; set flap.h0 0.1; set flap.f 1" "trim gamma 0" \
    "trim gamma: not for a flapping wing \(yet\)"
impossible "drag beyond the weight" "set CDconst 10" "trim" \
    "trim: no steady flight: duB/dt = 0 could not be satisfied \(residual .* m/s\^2\); closest point: vT .* m/s, alpha .* deg, gamma -80 deg, theta .*; gamma hit its bound -80 deg \(a vertical dive\)"
impossible "the tail cannot hold 5 m/s" "set aero uvlm; set wing.spacing uniform; set dt 0.002" "trim vT 5" \
    "trim: no steady flight: dq/dt = 0 could not be satisfied .*; closest point: vT 5 m/s, alpha 15 deg, .*tail\.incidence .* deg; alpha hit its bound 15 deg \(beyond attached flow"
impossible "a captive case" "set motion captive" "trim" "trim needs \`set motion free\`"
run_dmf -q data/drone.dmf -c 'trim speed 3'
assert_match "a bad argument names the usage" "$ERR" "trim: 'speed' is not a trim; usage: trim \[vT SPEED \[UNIT\] \| gamma ANGLE \[UNIT\]\]"
run_dmf -q data/drone.dmf -c 'set aero uvlm; trim vT 3 kg'
assert_match "a bad speed names the unit" "$ERR" "trim vT: .*unit 'kg' cannot be converted to m/s"
done_testing
