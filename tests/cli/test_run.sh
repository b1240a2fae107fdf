#!/bin/sh
# run, step, reset, print, watch, show of the state and loads, modes,
# excite, compare linear, divergence; physics checked against analytic
# answers through the binary.
. tests/lib.sh
NL='
'
TAB=$(printf '\t')
PI=3.14159265358979323846
# The session setting that keeps every N-th step (record.every, being renamed store.every).
EVERY=$("$DMF" -c 'help parameters' | awk '$1 ~ /^(record|store)\.every$/ { print $1; exit }')
calc() { awk "BEGIN { printf \"%.17g\", $1 }"; }

# --- step, print, run, reset ----------------------------------------------------
# The default case starts at z = 0 and falls: stop.ground off where the
# point is the steps, not the ground (which would stop the run at once).
run_dmf -c 'set stop.ground off; set init.uI 3; set dt 0.1; step 10; print t x'
assert_rc "step 10: exit status 0" 0
assert_eq "step 10, dt 0.1, aero none, uI 3: t = 1 and x = 3 exactly, tab-separated" "$OUT" "1${TAB}3"
run_dmf -c 'set init.uI 0.1; print uI t; print t uI t'
assert_eq "print: 17 significant digits, in the order given, repeats allowed" "$OUT" \
    "0.10000000000000001${TAB}0${NL}0${TAB}0.10000000000000001${TAB}0"
run_dmf -c 'set stop.ground off; set dt 0.25; step; print t; step; step 2; print t'
assert_eq "step without N takes one step" "$OUT" "0.25${NL}1"
run_dmf -c 'set stop.ground off; set dt 0.1; set tend 2; run; print t; show'
assert_eq "run without TIME goes to tend" "$OUT" "2${NL}vehicle default, case default, t = 2 s after 20 steps"
run_dmf -c 'set stop.ground off; set dt 0.1; set tend 2; run; run'
assert_rc "run at tend: exit status 0" 0
assert_eq "run at tend: says so and does nothing" "$OUT" \
    "t = 2 s is already at tend = 2 s (\`run TIME\` goes further)"
run_dmf -c 'set stop.ground off; set dt 0.1; set tend 2; run 0.5; run 0.3 s; print t; run 0; print t; run; print t'
assert_eq "run TIME advances by TIME (also with s); run 0 does nothing; run goes on to tend" "$OUT" \
    "0.80000000000000004${NL}0.80000000000000004${NL}2"
run_dmf -c "source data/drone.dmf; set $EVERY 0; run; show"
assert_eq "run: 200 s at 0.00065 s is 307 693 steps (the last ends just past tend)" "$OUT" \
    "vehicle drone, case drone-glide, t = 200.00045 s after 307693 steps"
run_dmf -c 'set stop.ground off; set dt 0.001; run 10; show'
assert_eq "run: 10 s at 0.001 s is exactly 10 000 steps" "$OUT" \
    "vehicle default, case default, t = 10 s after 10000 steps"
run_dmf -c 'set init.z 5; set dt 0.1; step 7; reset; print t z wI; show'
assert_rc "reset: exit status 0" 0
assert_eq "reset: back to t = 0 and the initial state" "$OUT" \
    "0${TAB}5${TAB}0${NL}vehicle default, case default, t = 0 s after 0 steps"
run_dmf -c 'set dt 0.1; step 3; set init.z 7; reset; print t z'
assert_eq "reset applies edits made during the run" "$OUT" "0${TAB}7"

# --- ballistic: aero none, z against -g t^2/2 --------------------------------------
# w is exactly linear in t, so Adams-Bashforth 2 integrates z' = w exactly;
# the only error is the Euler first step (eq. 2.20), which misses -g dt^2/2:
#   z(t) = -g t^2/2 + g dt^2/2      (dt = 0.01: 4.905e-4 above -g t^2/2).
# Rounding over 200 steps stays below 1e-11, so 1e-9 tells the two apart
# by a factor of 5e5.  (stop.ground off: the fall from z = 0 goes below it.)
run_dmf -c 'set stop.ground off; set aero none; set dt 0.01; set tend 2; set init.uI 3; run; print t x z uI wI'
assert_rc "ballistic ab2: exit status 0" 0
assert_close "ballistic ab2: t" "$(field 1 "$OUT")" 2 1e-12
assert_close "ballistic ab2: x = uI t" "$(field 2 "$OUT")" 6 1e-9
assert_close "ballistic ab2: z = -g t^2/2 + g dt^2/2" "$(field 3 "$OUT")" "$(calc '-9.81 * 4 / 2 + 9.81 * 0.0001 / 2')" 1e-9
assert_close "ballistic ab2: uI stays" "$(field 4 "$OUT")" 3 1e-12
assert_close "ballistic ab2: wI = -g t" "$(field 5 "$OUT")" -19.62 1e-9
# Euler: z_n = -g dt^2 n (n - 1)/2 = -g t^2/2 + g t dt/2.
run_dmf -c 'set stop.ground off; set stepper euler; set dt 0.01; run 2; print z'
assert_close "ballistic euler: z = -g t^2/2 + g t dt/2" "$OUT" "$(calc '-9.81 * 4 / 2 + 9.81 * 2 * 0.01 / 2')" 1e-9
# RK4, and AB3/AB4 started with RK4, integrate a quadratic exactly.
for s in rk4 ab3 ab4; do
    run_dmf -c "set stop.ground off; set stepper $s; set dt 0.01; run 2; print z wI"
    assert_rc "ballistic $s: exit status 0" 0
    assert_close "ballistic $s: z = -g t^2/2" "$(field 1 "$OUT")" -19.62 1e-9
    assert_close "ballistic $s: wI = -g t" "$(field 2 "$OUT")" -19.62 1e-9
done
run_dmf -c 'set g 3.5; set init.z 100; set init.wI 10; set stepper rk4; set dt 0.01; run 2; print z wI'
assert_close "ballistic, thrown up from 100 m with g = 3.5: z = z0 + w0 t - g t^2/2" "$(field 1 "$OUT")" \
    "$(calc '100 + 10 * 2 - 3.5 * 4 / 2')" 1e-9
assert_close "ballistic, thrown up: wI = w0 - g t" "$(field 2 "$OUT")" 3 1e-9
# Torque-free spin of a body with Ix = Iy = Iz: the rate stays, the angle grows as rate * t.
for ax in p:phi q:theta r:psi; do
    rate=${ax%%:*} angle=${ax#*:}
    run_dmf -c "set g 0; set init.$rate 10; set dt 0.01; run 1; print $rate $angle"
    assert_close "spin about one axis: $rate stays 10 deg/s" "$(field 1 "$OUT")" 10 1e-9
    assert_close "spin about one axis: $angle = 10 deg after 1 s" "$(field 2 "$OUT")" 10 1e-5
done

# --- show of the state ---------------------------------------------------------
run_dmf -c 'set stop.ground off; set init.uI 3; set dt 0.1; step 10; show state'
assert_eq "show state" "$OUT" "t = 1 s  (step 10, dt = 0.1 s)
position  x = 3  y = 0  z = -4.85595 m (inertial)
velocity  uI = 3  vI = 0  wI = -9.81 m/s (inertial)
rates     p = 0  q = 0  r = 0 deg/s (body)
quaternion Q1 = 0  Q2 = 0  Q3 = 0  Q4 = 1"
run_dmf -c 'set init.p -3; set init.q 12.5; set init.r 0.25; show state'
assert_eq "show state: rates in deg/s, as init.p/q/r take them" "$(printf '%s\n' "$OUT" | sed -n 4p)" \
    "rates     p = -3  q = 12.5  r = 0.25 deg/s (body)"
run_dmf -c 'set init.theta 30; show quat; show rotation; show euler'
assert_rc "show quat/rotation/euler: exit status 0" 0
assert_eq "show quat, rotation, euler at theta = 30 deg" "$OUT" "Q = (0, 0.258819045103, 0 | 0.965925826289)  |Q| - 1 = 0
axis (0, 1, 0), angle 30 deg
R (eq. 2.15, inertial to body: v_B = R v_I)
    0.8660254038   0.0000000000  -0.5000000000
    0.0000000000   1.0000000000   0.0000000000
    0.5000000000   0.0000000000   0.8660254038
phi = 0 deg  theta = 30 deg  psi = 0 deg (3-2-1, body frame)
alpha = 0 deg  gamma = 0 deg"
run_dmf -c 'set init.phi 10; set init.theta 20; set init.psi 30; print phi theta psi; show euler'
assert_close "3-2-1 angles come back: phi" "$(field 1 "$OUT")" 10 1e-12
assert_close "3-2-1 angles come back: theta" "$(field 2 "$OUT")" 20 1e-12
assert_close "3-2-1 angles come back: psi" "$(field 3 "$OUT")" 30 1e-12
assert_match "show euler: the three angles" "$OUT" "^phi = 10 deg  theta = 20 deg  psi = 30 deg \(3-2-1, body frame\)$"
run_dmf -c 'set init.theta 20; set init.uI -10; set init.wI 1; show euler'
# vI = (-10, 0, 1) seen from a body pitched 20 deg: vB = R vI, alpha = atan2(-wB, -uB).
assert_eq "show euler: alpha and gamma = asin(wI / vT)" "$(printf '%s\n' "$OUT" | tail -1)" \
    "$(awk -v pi=$PI 'BEGIN { s = sin(20 * pi / 180); c = cos(20 * pi / 180)
        printf "alpha = %.10g deg  gamma = %.10g deg", atan2(10 * s - c, 10 * c + s) * 180 / pi,
               atan2(1, sqrt(100)) * 180 / pi }')"
run_dmf -c 'source data/jetstar.dmf; show forces; print FxI FzI FxB FzB M'
assert_rc "show forces: exit status 0" 0
assert_match "show forces at trim: the lift carries the weight m g = 169 997.49 N" "$OUT" \
    "^aerodynamic force, inertial: FxI = 0  FyI = 0  FzI = 169997\.49 N$"
assert_match "show forces: body axes" "$OUT" "^aerodynamic force, body: +FxB = 0  FyB = 0  FzB = 169997\.49 N$"
assert_match "show forces: moment line" "$OUT" "^moment about the CG, body: +L = -?0  M = -?0  N = -?0 N m$"
assert_match "show forces: weight" "$OUT" "^weight 169997\.49 N along -Z inertial$"
assert_close "print FzI = m g" "$(printf '%s\n' "$OUT" | tail -1 | awk '{ print $2 }')" 169997.49 1e-6
run_dmf -c 'source data/drone.dmf; show coeffs; print CL CD CM vT'
assert_match "show coeffs: the drone at trim (CD = CDconst)" "$OUT" \
    "^CL = 0\.1220756595  CD = 0\.0141  CM = 0  CXI = 0\.0141  CZI = 0\.1220756595  \(vT = 20 m/s\)$"
vals=$(printf '%s\n' "$OUT" | tail -1)
assert_rel "print CL = m g / (rho vT^2 S / 2)" "$(field 1 "$vals")" "$(calc '2 * 9.81 / (0.5 * 1.225 * 400 * 0.656)')" 1e-12
assert_close "print CD = CDconst" "$(field 2 "$vals")" 0.0141 1e-15

# --- watch ----------------------------------------------------------------------
run_dmf -c 'set stop.ground off; set dt 0.1; set init.uI 2; watch t x z every 3; step 10; step 2'
assert_rc "watch: exit status 0" 0
assert_eq "watch every 3: header, t = 0, every 3rd step and the last one" "$OUT" "# t[s]${TAB}x[m]${TAB}z[m]
0${TAB}0${TAB}0
0.3${TAB}0.6${TAB}-0.3924
0.6${TAB}1.2${TAB}-1.71675
0.9${TAB}1.8${TAB}-3.924
1${TAB}2${TAB}-4.85595
1.2${TAB}2.4${TAB}-7.01415"
run_dmf -c 'set stop.ground off; set dt 0.001; watch t every 100; run 1'
assert_eq "watch during run: header plus 11 lines (0, 0.1, ... 1)" "$(printf '%s\n' "$OUT" | grep -c '')" 12
assert_eq "watch during run: the last line is t = 1" "$(printf '%s\n' "$OUT" | tail -1)" "1"
run_dmf -c 'set dt 0.5; watch t q CL alpha; step 2'
assert_eq "watch: header units, none for coefficients" "$(printf '%s\n' "$OUT" | head -1)" \
    "# t[s]${TAB}q[deg/s]${TAB}CL${TAB}alpha[deg]"
assert_lines "watch every 1: header, t = 0 and each step" "$OUT" 4
run_dmf -c 'set stop.ground off; set dt 0.1; watch t; step 2; watch off; step 3; print t'
assert_eq "watch off: no more lines" "$OUT" "# t[s]${NL}0${NL}0.1${NL}0.2${NL}0.5"
run_dmf -c 'set stop.ground off; set dt 0.1; watch t; step 1; watch x t every 2; step 4'
assert_eq "a new watch replaces the old one, with a new header" "$OUT" \
    "# t[s]${NL}0${NL}0.1${NL}# x[m]${TAB}t[s]${NL}0${TAB}0.2${NL}0${TAB}0.4${NL}0${TAB}0.5"
run_dmf -c 'set dt 0.1; watch t; step 2; reset; step 1'
assert_eq "after reset the header and t = 0 come again" "$OUT" \
    "# t[s]${NL}0${NL}0.1${NL}0.2${NL}# t[s]${NL}0${NL}0.1"
run_dmf -c 'set init.uI 0.1; watch uI; step 1'
assert_eq "watch prints 10 significant digits" "$(printf '%s\n' "$OUT" | sed -n 2p)" "0.1"

# --- modes ---------------------------------------------------------------------------
run_dmf -c 'source data/jetstar.dmf; modes'
assert_rc "modes: exit status 0" 0
assert_match "modes: header line starts with #" "$(printf '%s\n' "$OUT" | head -1)" \
    "^# mode +re\[1/s\] +im\[rad/s\] +zeta +wn\[rad/s\] +period\[s\] +t_half\[s\] +t_double\[s\]$"
assert_lines "modes: header and five Jetstar modes" "$OUT" 6
assert_eq "modes: names, longitudinal then lateral" "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $1 }')" \
    "short-period phugoid dutch-roll roll-subsidence spiral "
M=$OUT
mode() { printf '%s\n' "$M" | awk -v n="$1" -v k="$2" '$1 == n { print $k }'; }
assert_close "Jetstar short period: re = -0.70 (seed 3.3.1)" "$(mode short-period 2)" -0.703 0.005
assert_close "Jetstar short period: im = 2.43" "$(mode short-period 3)" 2.432 0.01
assert_close "Jetstar phugoid: re = -0.0043" "$(mode phugoid 2)" -0.00432 0.0001
assert_close "Jetstar phugoid: im = 0.0773" "$(mode phugoid 3)" 0.0773 0.0002
for m in short-period phugoid dutch-roll; do
    re=$(mode $m 2) im=$(mode $m 3)
    assert_rel "$m: period = 2 pi / im" "$(mode $m 6)" "$(calc "2 * $PI / $im")" 2e-5
    assert_rel "$m: wn = |lambda|" "$(mode $m 5)" "$(calc "sqrt($re * $re + $im * $im)")" 2e-5
    assert_rel "$m: zeta = -re / wn" "$(mode $m 4)" "$(calc "0 - ($re) / sqrt($re * $re + $im * $im)")" 2e-5
    assert_rel "$m: t_half = ln 2 / |re|" "$(mode $m 7)" "$(calc "log(2) / (0 - ($re))")" 2e-5
    assert_eq "$m: no t_double" "$(mode $m 8)" "-"
done
assert_eq "roll subsidence: real, no period" "$(mode roll-subsidence 3):$(mode roll-subsidence 6)" "0:-"
assert_close "Jetstar phugoid period is about 81.3 s" "$(mode phugoid 6)" 81.29 0.05
run_dmf -c 'source data/jetstar.dmf; modes long'
assert_eq "modes long: the two longitudinal modes" "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $1 }')" "short-period phugoid "
assert_match "modes long: header" "$(printf '%s\n' "$OUT" | head -1)" "^# mode "
run_dmf -c 'source data/jetstar.dmf; modes lat'
assert_eq "modes lat: the three lateral modes" "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $1 }')" \
    "dutch-roll roll-subsidence spiral "
run_dmf -c 'source data/jetstar.dmf; modes full'
assert_rc "modes full: exit status 0" 0
F=$OUT
assert_close "modes full: short period as the linear model" \
    "$(printf '%s\n' "$F" | awk '$1 == "short-period" { print $2 }')" "$(mode short-period 2)" 1e-3
assert_close "modes full: phugoid frequency as the linear model" \
    "$(printf '%s\n' "$F" | awk '$1 == "phugoid" { print $3 }')" "$(mode phugoid 3)" 1e-4
# Names come from the eigenvectors, not from the rank of |lambda|: the
# option-1 drone's full model has a real lateral root that is the sideslip
# damping of the constant drag, -rho S CDconst u0 / (2 m) (its lateral
# derivatives are zero), not a roll subsidence.
run_dmf -q -c 'source data/drone.dmf; set aero linear; modes full'
assert_eq "drone, modes full: the sideslip root is unnamed, with its dominant state" \
    "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $1 }')" "short-period phugoid unnamed(beta) "
assert_rel "drone, modes full: unnamed(beta) is -rho S CDconst u0 / (2 m)" \
    "$(printf '%s\n' "$OUT" | awk '$1 == "unnamed(beta)" { print $2 }')" \
    "$(calc "0 - 1.225 * 0.656 * 0.0141 * 20 / (2 * 2)")" 1e-3 # drone.dmf: rho S CDconst u0 m
run_dmf -q -c 'source data/drone.dmf; modes lat'
assert_eq "drone, modes lat: zero lateral derivatives are said in one line" "$OUT" \
"# mode                        re[1/s]      im[rad/s]       zeta    wn[rad/s]    period[s]    t_half[s]  t_double[s]
# no lateral modes: the vehicle's Y, L, N option-1 derivatives are all zero (set Cyv ... Cnr)"
run_dmf -q -c 'modes'
assert_eq "default vehicle, modes: one line, no neutral modes" "$(printf '%s\n' "$OUT" | sed 1d)" \
    "# no modes: the vehicle's option-1 derivatives are all zero (set Cxu ... Cnr, or source drone.dmf or jetstar.dmf)"
# modes long|lat, excite and compare linear describe option 1 whatever the model.
run_dmf -q -c 'source data/drone.dmf; set aero uvlm; modes long; excite phugoid; run 0.01; compare linear'
assert_eq "aero uvlm: modes, excite and compare linear say they use the option-1 derivatives" "$ERR" \
"note: modes uses the option-1 derivatives (aero linear), not aero uvlm
note: excite uses the option-1 derivatives (aero linear), not aero uvlm
note: compare linear uses the option-1 derivatives (aero linear), not aero uvlm"
run_dmf -q -c 'source data/drone.dmf; set aero linear; modes long; excite phugoid; run 0.01; compare linear'
assert_eq "aero linear: no note" "$ERR" ""

# An unstable vehicle: Cmq > 0; the growing mode shows t_double = ln 2 / re.
run_dmf -c 'source data/jetstar.dmf; set Cmq 50; modes long'
U=$(printf '%s\n' "$OUT" | awk 'NR > 1 && $2 > 0 { print; exit }')
assert_match "Cmq > 0: a real mode with re > 0, a pitch divergence (alpha and theta)" "$U" "^unnamed\(alpha,theta\) +[0-9.]+ +0 "
assert_eq "Cmq > 0: its t_half is -" "$(field 7 "$U")" "-"
assert_rel "Cmq > 0: t_double = ln 2 / re" "$(field 8 "$U")" "$(calc "log(2) / $(field 2 "$U")")" 2e-5

# The phugoid period through a simulation: excite it, time theta's zero crossings.
run_dmf -c "source data/jetstar.dmf; excite phugoid 0.01; set $EVERY 0; watch t theta every 100; run 250"
cross=$(printf '%s\n' "$OUT" | awk '!/^#/ { if (n++ && p * $2 < 0) printf "%.10g\n", pt - p * ($1 - pt) / ($2 - p); p = $2; pt = $1 }')
ncross=$(printf '%s\n' "$cross" | grep -c '')
assert_eq "phugoid run: six zero crossings of theta in 250 s" "$ncross" 6
first=$(printf '%s\n' "$cross" | head -1) last=$(printf '%s\n' "$cross" | tail -1)
assert_rel "phugoid run: period from the crossings = 2 pi / im of modes" \
    "$(calc "2 * ($last - $first) / ($ncross - 1)")" "$(calc "2 * $PI / $(mode phugoid 3)")" 2e-3

# --- excite ----------------------------------------------------------------------
run_dmf -c 'source data/jetstar.dmf; step 5; excite short-period; print t wB; show'
assert_rc "excite: exit status 0" 0
assert_close "excite short-period: resets to t = 0" "$(field 1 "$OUT")" 0 0
assert_close "excite short-period (default 0.01): w = 0.01 u0, the largest part" "$(field 2 "$OUT")" -1.3633 1e-9
assert_match "excite: the run restarts" "$OUT" "t = 0 s after 0 steps$"
# excite keeps init.z, the altitude: the Jetstar's 2000 m, where the 1976
# standard atmosphere (geometric 2000 m) has rho = 1.0066 kg/m^3.
run_dmf -q --db :memory: -c 'source data/jetstar.dmf; set atmosphere isa; excite phugoid; print x y z rho'
assert_eq "excite: x = y = 0, z stays the case's altitude" "$(field 1 "$OUT") $(field 2 "$OUT") $(field 3 "$OUT")" "0 0 2000"
assert_close "excite: the air is that of the altitude (1976 standard, 2000 m)" "$(field 4 "$OUT")" 1.0066 1e-4
run_dmf -c 'source data/jetstar.dmf; excite phugoid 0.05; print theta'
assert_close "excite phugoid 0.05: theta = 0.05 rad" "$OUT" "$(calc "0.05 * 180 / $PI")" 1e-9
run_dmf -c 'source data/jetstar.dmf; excite dutch-roll 0.02; print phi'
assert_close "excite dutch-roll 0.02: |phi| = 0.02 rad" "$(calc "($OUT) < 0 ? 0 - ($OUT) : ($OUT)")" "$(calc "0.02 * 180 / $PI")" 1e-9
run_dmf -c 'source data/jetstar.dmf; excite short-period -0.01; print wB'
assert_close "excite with a negative amplitude flips the sign" "$OUT" 1.3633 1e-9
run_dmf -c 'source data/jetstar.dmf; excite short-period; case show' 
assert_no_match "excite writes the initial state into the case" "$OUT" "^  init\.wI +0 m/s"

# --- compare linear ----------------------------------------------------------------
run_dmf -c 'source data/jetstar.dmf; excite short-period 0.01; run 10; compare linear'
assert_rc "compare linear: exit status 0" 0
assert_match "compare linear: header starts with #" "$(printf '%s\n' "$OUT" | head -1)" \
    "^# system var +max_error normalized +at_t\[s\]$"
assert_eq "compare linear after a longitudinal excite: the four longitudinal variables" \
    "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s:%s:%s ", $1, $2, $4 }')" \
    "long:du:by-u0 long:w:by-u0 long:q:by-max long:dtheta:by-max "
C1=$OUT
run_dmf -c 'source data/jetstar.dmf; excite short-period 0.02; run 10; compare linear'
C2=$OUT
cmp_err() { printf '%s\n' "$1" | awk -v v="$2" '$2 == v { print $3 }'; }
assert_lt "compare linear: the nonlinear run stays within 1e-4 u0 of the linear one" "$(cmp_err "$C1" du)" 1e-4
assert_lt "compare linear: w within 1e-5 u0" "$(cmp_err "$C1" w)" 1e-5
# The difference is the model's nonlinearity: second order in the amplitude.
assert_close "compare linear: twice the amplitude, four times the du difference" \
    "$(calc "$(cmp_err "$C2" du) / $(cmp_err "$C1" du)")" 4 0.4
run_dmf -c 'source data/jetstar.dmf; excite short-period; run 2; compare linear lat'
assert_eq "compare linear lat after a longitudinal excite: the lateral variables, all zero" \
    "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s:%s:%s ", $1, $2, $3 }')" "lat:v:0 lat:p:0 lat:r:0 lat:phi:0 "
run_dmf -c 'source data/jetstar.dmf; excite dutch-roll; run 20; compare linear'
assert_eq "compare linear after a lateral excite: the lateral variables" \
    "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $2 }')" "v p r phi "
assert_lt "compare linear, dutch roll: v within 1e-4 u0" "$(cmp_err "$OUT" v)" 1e-4
run_dmf -c 'source data/jetstar.dmf; set init.wI 1; run 1; compare linear'
assert_eq "compare linear without excite: both systems" "$(printf '%s\n' "$OUT" | awk 'NR > 1 { printf "%s ", $1 }')" \
    "long long long long lat lat lat lat "

# --- divergence -----------------------------------------------------------------
# (stop.ground off: it sinks through z = 0 before it diverges)
run_dmf -c 'source data/jetstar.dmf; set stop.ground off; set init.q 1; set dt 1; echo before; run 100; echo after'
assert_rc "diverging run (dt = 1 s on the Jetstar): exit status 1" 1
assert_eq "diverging run: what came before ran, what follows did not" "$OUT" "before"
assert_lines "diverging run: one line on stderr" "$ERR" 1
assert_match "diverging run: names the time, the step, the time step, and suggests a smaller one" "$ERR" \
    "^-c:6: diverged at t = [0-9.e+]+ s \(step [0-9]+\): the state became (unbounded|non-finite); try a smaller time step \(dt = 1 s\), or see .modes. for an unstable vehicle$"
t_div=$(printf '%s\n' "$ERR" | sed -n 's/.*at t = \([0-9.e+]*\) s (step \([0-9]*\)).*/\1 \2/p')
assert_close "diverging run: the time is the step times dt" "$(field 1 "$t_div")" "$(field 2 "$t_div")" 0
run_dmf -c "source data/jetstar.dmf; set Cmq 50; set init.q 1; set $EVERY 0; run 100"
assert_rc "unstable vehicle (Cmq > 0): exit status 1" 1
assert_match "unstable vehicle: diverges within seconds, with time, step and advice" "$ERR" \
    "^-c:5: diverged at t = [0-9.]+ s \(step [0-9]+\): the state became unbounded; try a smaller time step \(dt = 0\.001 s\), or see .modes. for an unstable vehicle$"

# motion captive: loads are computed, the motion is not integrated; the body
# moves on at its initial velocity (a wind-tunnel run).
run_dmf -c 'source data/drone.dmf; set motion captive; run 10; print t x z uB wB theta FzB'
assert_rc "motion captive: runs" 0
assert_close "captive: x moves at the initial velocity (-20 m/s for 10 s)" "$(field 2 "$OUT")" -200.005 1e-6
assert_close "captive: no fall (z stays at init.z = 2000 m)" "$(field 3 "$OUT")" 2000 0
assert_close "captive: velocity kept" "$(field 4 "$OUT")" -20 0
assert_close "captive: attitude kept" "$(field 6 "$OUT")" 0 0
assert_close "captive: the loads are there (lift = weight = 19.62 N at the reference)" "$(field 7 "$OUT")" 19.62 1e-9
done_testing
