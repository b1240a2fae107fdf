# tests/validation/uvlm.sh - option 2 through the real binary: the wing in a
# captive (wind-tunnel) run against theory, the coupled glide's equilibrium
# (seed table 4.2's check), the added-mass limit of the explicit coupling.
. tests/lib.sh
D="$TOP/data/drone.dmf"
captive() { run_dmf --db :memory: "$D" -c "set aero uvlm; set motion captive; set tail.S 0; set store.every 0; $1; print t alpha CLw CDw CMw wake heave wpitch FzB"; }

# Lift slope of the AR-16.4 wing, 4 x 20 rings: the lattice converges to
# 5.29 /rad (tests/unit/test_uvlm_steady.c); the cosine spacing of the
# drone's lattice is within 0.1 % of that (uniform panels: 5.42, 2.5 %
# high).  0.5 %: the limit's own uncertainty.
captive "set init.theta 1; run 0.2"
assert_rc "captive run" 0
cla=$(awk -v cl="$(field 3 "$OUT")" 'BEGIN { print cl / (1 * 3.14159265358979 / 180) }')
assert_rel "captive: CL_alpha of the drone's wing vs the converged lattice's 5.29 /rad" "$cla" 5.29 0.005
captive "set wing.spacing uniform; set init.theta 1; run 0.2"
assert_rel "captive, uniform spacing: CL_alpha 5.42 /rad (the coarse tips, 2.5 % high)" \
    "$(awk -v cl="$(field 3 "$OUT")" 'BEGIN { print cl / (1 * 3.14159265358979 / 180) }')" 5.42 0.005
captive "set init.theta 1; run 0.2"
assert_close "captive: 4-chord wake, 62 rows (+1 far row) at dt = 0.00065 s" "$(field 6 "$OUT")" 63 0
# Induced drag: CDi = CL^2 / (pi AR e); lifting line for AR 16.4 gives
# 1/e = 1.137.  Katz & Plotkin's induced drag converges slowly in nx (the
# cosine lattice: 1/e = 1.195 at nx = 4, 1.114 at 16), so 6 % at 4 x 20.
cdi=$(awk -v cl="$(field 3 "$OUT")" 'BEGIN { print cl * cl * 1.137 / (3.14159265358979 * 16.4) }')
assert_rel "captive: induced drag vs lifting line" "$(field 4 "$OUT")" "$cdi" 0.06
# Lift is linear in alpha at these angles (flat plate, no stall): 1 %.
captive "set init.theta 3; run 0.2"
ratio=$(awk -v a="$(field 3 "$OUT")" -v b="$cla" 'BEGIN { print a / (b * 3 * 3.14159265358979 / 180) }')
assert_rel "captive: CL at 3 deg is 3 times CL at 1 deg" "$ratio" 1 0.01
# Body force: the wing's lift in body axes, q S CL (q = rho 20^2 / 2).
assert_rel "captive: FzB = q S CL cos(alpha) + (in-plane part)" "$(field 9 "$OUT")" \
    "$(awk -v cl="$(field 3 "$OUT")" 'BEGIN { print 0.5 * 1.225 * 400 * 0.656 * cl * cos(3 * 3.14159265358979 / 180) }')" 0.01

# Prescribed heave: h(t) = h0 sin(2 pi f t); wpitch = ThetaM + Theta0 sin(w t + Phi).
captive "set flap.h0 0.1; set flap.f 0.25; set flap.theta0 5; set flap.phase 90; run 1"
t=$(field 1 "$OUT")
assert_close "heave at t = 1 s: 0.1 sin(2 pi 0.25 t)" "$(field 7 "$OUT")" \
    "$(awk -v t="$t" 'BEGIN { printf "%.17g", 0.1 * sin(3.14159265358979 / 2 * t) }')" 1e-9
assert_close "pitch at t = 1 s: 5 sin(2 pi 0.25 t + pi/2) deg" "$(field 8 "$OUT")" \
    "$(awk -v t="$t" 'BEGIN { printf "%.17g", 5 * sin(3.14159265358979 / 2 * t + 3.14159265358979 / 2) }')" 1e-9

# rk4 evaluates trial states: they must not shed wake (rows stay 62 + 1).
run_dmf --db :memory: "$D" -c 'set aero uvlm; set stepper rk4; set init.theta 1.66; set store.every 0; run 0.1; print t wake'
assert_rc "rk4 with the vortex-lattice model" 0
assert_close "rk4: trial stages shed no wake" "$(field 2 "$OUT")" 63 0

# The coupled glide (seed section 4.4.1, case 3 settings) reaches an
# equilibrium where tan(gamma) = 1 / (L/D) (the seed's table 4.2 check) and
# the aerodynamic force is vertical (C_XI = 0).  dt = 0.0025 s is a quarter
# chord per step: 16 wake rows; the equilibrium matches dt = 0.00065 s to 0.1 %.
run_dmf --db :memory: "$D" -c 'set aero uvlm; set init.theta 1.66; set tail.incidence -2.58; set dt 0.0025; set store.every 0; run 150; print t alpha vT LD gamma CXI CZI'
assert_rc "coupled glide, 150 s" 0
tg=$(awk -v g="$(field 5 "$OUT")" 'BEGIN { print -sin(g * 3.14159265358979 / 180) / cos(g * 3.14159265358979 / 180) }')
assert_rel "glide: tan(gamma) = 1 / (L/D) (0.5 %)" "$tg" "$(awk -v ld="$(field 4 "$OUT")" 'BEGIN { print 1 / ld }')" 0.005
assert_close "glide: the aerodynamic force is vertical, C_XI = 0" "$(field 6 "$OUT")" 0 2e-4
assert_rel "glide: lift carries the weight, C_ZI = m g / (q S)" "$(field 7 "$OUT")" \
    "$(awk -v v="$(field 3 "$OUT")" 'BEGIN { print 2 * 9.81 / (0.5 * 1.225 * v * v * 0.656) }')" 0.005

# The constant drag replaces the wing's force along its airspeed: with
# uvlm.suction full that discards the suction thrust, which one warning says.
suction_warning='^warning: uvlm\.suction full with drag\.model constant: the constant drag replaces the wing.s force along its airspeed, its leading-edge suction thrust with it \(drag\.model computed keeps it\)$'
run_dmf -q --db :memory: "$D" -c 'set aero uvlm; set uvlm.suction full; set drag.model constant; set store.every 0; run 0.02; reset; run 0.02'
assert_rc "suction full + constant drag: runs" 0
assert_eq "suction full + constant drag: one warning per run (two runs)" "$(printf '%s\n' "$ERR" | grep -Ec "$suction_warning")" 2
for other in "uvlm.suction full; set drag.model computed" "uvlm.suction kp; set drag.model constant"; do
    run_dmf -q --db :memory: "$D" -c "set aero uvlm; set $other; set store.every 0; run 0.02"
    assert_no_match "no suction warning with $other" "$ERR" "suction"
done

# Added mass: rho pi c^2 b / 4 = 0.126 kg.  Light vehicles are refused...
run_dmf --db :memory: "$D" -c 'set aero uvlm; set m 0.25; set tail.S 0; run 0.1'
assert_rc "a light vehicle is refused" 1
assert_match "refusal names the added mass, the ratio and the limit" "$ERR" \
    "^-c:4: aero uvlm: the wing's added mass rho pi c\^2 b / 4 = 0.126 kg is 0.50 of the vehicle's 0.25 kg, above uvlm.massratio = 0.2: the explicit coupling would diverge \(set uvlm.coupling partitioned, or a heavier vehicle\)$"
# ... because the explicit coupling does diverge for them, within tens of
# steps and sooner in time at a smaller dt (an instability of the coupling,
# not of the time step) ...
run_dmf --db :memory: "$D" -c 'set aero uvlm; set m 0.25; set tail.S 0; set uvlm.massratio 10; set store.every 0; run 0.1'
assert_match "mass ratio 0.5: the explicit coupling diverges" "$ERR" "diverged at t = [0-9.]+ s \(step [0-9]+\)"
steps=$(printf '%s' "$ERR" | sed -n 's/.*(step \([0-9]*\)).*/\1/p')
assert_lt "mass ratio 0.5: within 100 steps" "$steps" 100
# ... while below the limit it is stable (ratio 0.25 for 0.3 s: 460 steps).
run_dmf --db :memory: "$D" -c 'set aero uvlm; set m 0.5; set tail.S 0; set uvlm.massratio 0.3; set init.theta 1.66; set store.every 0; run 0.3; print t vT'
assert_rc "mass ratio 0.25: stable" 0
# The partitioned coupling (uvlm.coupling partitioned) treats the heave
# added mass implicitly: where the explicit one is stable the two agree
# (mass ratio 0.25: 1e-4), and it flies vehicles 50 times lighter, converging
# in dt.
pc() { run_dmf --db :memory: "$D" -c "set aero uvlm; set tail.S 0; set init.theta 1.66; set store.every 0; set uvlm.massratio 1; $1; print t alpha vT wB q"; }
pc "set uvlm.coupling explicit; set m 0.5; run 1"; ex=$OUT
pc "set uvlm.coupling partitioned; set m 0.5; run 1"; pa=$OUT
assert_rel "partitioned = explicit where both are stable: vT" "$(field 3 "$pa")" "$(field 3 "$ex")" 1e-4
assert_rel "partitioned = explicit where both are stable: wB" "$(field 4 "$pa")" "$(field 4 "$ex")" 1e-4
for m in 0.25 0.1 0.01; do
    pc "set uvlm.coupling partitioned; set m $m; run 1"
    assert_rc "partitioned: a $m kg vehicle (mass ratio $(awk -v m=$m 'BEGIN { printf "%.2g", 0.126 / m }')) flies 1 s" 0
done
pc "set uvlm.coupling partitioned; set m 0.1; run 1"; a=$OUT
pc "set uvlm.coupling partitioned; set m 0.1; set dt 0.0003; run 1"; b=$OUT
assert_rel "partitioned, mass ratio 1.26: converges in dt (dt 0.00065 vs 0.0003, 0.2 %)" "$(field 3 "$a")" "$(field 3 "$b")" 0.002
# Settings that cannot work are refused with a message.
run_dmf --db :memory: "$D" -c 'set aero uvlm; set uvlm.rows 0; set uvlm.nc 0.001; run 0.1'
assert_rc "a wake of zero rows is refused" 1
assert_match "zero wake rows: the solver's message" "$ERR" "^-c:4: aero uvlm: "
# The thesis' case scripts print the stationary values of table 4.2; run
# case 3 at dt = 0.0025 s (a quarter chord per step) to keep the suite fast.
printf 'case use drone-glide\nset dt 0.0025\n' > "$TMPD/fast.dmf"
run_dmf --db :memory: -q "$D" "$TMPD/fast.dmf" "$TOP/scripts/thesis/case3.dmf"
assert_rc "scripts/thesis/case3.dmf runs" 0
assert_match "case 3 prints the stationary values' names" "$OUT" "^alpha\[deg\] vT\[m/s\] CZB CXB CZI CXI L/D gamma"
last=$(printf '%s\n' "$OUT" | tail -1)
tg=$(awk -v g="$(field 8 "$last")" 'BEGIN { print -sin(g * 3.14159265358979 / 180) / cos(g * 3.14159265358979 / 180) }')
assert_rel "case 3 at 200 s: tan(gamma) = 1 / (L/D)" "$tg" "$(awk -v ld="$(field 7 "$last")" 'BEGIN { print 1 / ld }')" 0.002
assert_close "case 3 trims near alpha_B = 2.41 deg (lift slope 5.3 /rad; the seed's 2.73 implies 2.9)" "$(field 1 "$last")" 2.41 0.02
# modes full needs loads that are a function of the state: refused, with no partial output.
run_dmf --db :memory: "$D" -c 'set aero uvlm; modes full'
assert_rc "modes full with a wake model: refused" 1
assert_lines "modes full with a wake model: nothing printed" "$OUT" 0
assert_match "modes full with a wake model: why" "$ERR" "aero uvlm has memory \(its wake\)"
done_testing
