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
impossible "option 1 has no elevator" "set aero linear" "trim vT 15" \
    "trim vT: aero linear has no elevator to free \(option 1 has no control derivatives yet\)"
impossible "drag beyond the weight" "set CDconst 10" "trim" \
    "trim: no steady flight: duB/dt = 0 could not be satisfied \(residual .* m/s\^2\); closest point: vT .* m/s, alpha .* deg, gamma -80 deg, theta .*; gamma hit its bound -80 deg \(a vertical dive\)"
impossible "a captive case" "set motion captive" "trim" "trim needs \`set motion free\`"
run_dmf -q data/drone.dmf -c 'trim speed 3'
assert_match "a bad argument names the usage" "$ERR" "trim: 'speed' is not a trim; usage: trim \[vT SPEED \[UNIT\]\]"
run_dmf -q data/drone.dmf -c 'set aero uvlm; trim vT 3 kg'
assert_match "a bad speed names the unit" "$ERR" "trim vT: .*unit 'kg' cannot be converted to m/s"
done_testing
