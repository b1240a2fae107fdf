#!/bin/sh
# set: units, deg/rad, deg/s and rad/s, auto, choices, integers, range ends;
# show derivatives against the option-1 formulas; checks made at run time.
. tests/lib.sh
# The session setting that keeps every N-th step (record.every, being renamed store.every).
EVERY=$("$DMF" -c 'help parameters' | awk '$1 ~ /^(record|store)\.every$/ { print $1; exit }')
NL='
'
PI=3.14159265358979323846

# --- plain values and units -------------------------------------------------
run_dmf -c 'set m 5; show m; set m 6 kg; show m; set m 7kg; show m; set m 2.5e1; show m'
assert_rc "set m: exit status 0" 0
assert_eq "set m: bare, with its unit, unit attached, exponent" "$OUT" \
    "m = 5 kg${NL}m = 6 kg${NL}m = 7 kg${NL}m = 25 kg"
run_dmf -c 'set m "8 kg"; show m'
assert_eq "set m \"8 kg\": value and unit in one word" "$OUT" "m = 8 kg"
run_dmf -c 'set Ix 2 "kg m^2"; show Ix'
assert_eq "set Ix 2 \"kg m^2\": a unit with a blank, quoted" "$OUT" "Ix = 2 kg m^2"
run_dmf -c 'set Cmq -3.5; set CDconst 0.02; show Cmq CDconst'
assert_eq "dimensionless parameters show no unit" "$OUT" "Cmq = -3.5${NL}CDconst = 0.02"
run_dmf -c 'set Ixz -0.25; show Ixz'
assert_eq "Ixz takes negative values" "$OUT" "Ixz = -0.25 kg m^2"

# --- angles and rates -----------------------------------------------------------
run_dmf -c 'set init.theta 10; show init.theta; set init.theta 12 deg; show init.theta; set init.theta 0.1 rad; show init.theta'
assert_rc "angles: exit status 0" 0
assert_eq "angles: deg by default, deg or rad suffix" "$OUT" \
    "init.theta = 10 deg${NL}init.theta = 12 deg${NL}init.theta = 5.729577951 deg"
run_dmf -c 'set init.theta 0.1 rad; print theta'
assert_close "set init.theta 0.1 rad: the run starts at 0.1 rad = 5.7296 deg" "$OUT" \
    "$(awk -v pi=$PI 'BEGIN { printf "%.17g", 0.1 * 180 / pi }')" 1e-12
run_dmf -c 'set init.theta 30; print theta q2 q4'
assert_close "set init.theta 30: print theta" "$(field 1 "$OUT")" 30 1e-12
assert_close "set init.theta 30: quaternion q2 = sin 15 deg (eq. 2.18)" "$(field 2 "$OUT")" \
    "$(awk -v pi=$PI 'BEGIN { printf "%.17g", sin(pi / 12) }')" 1e-12
assert_close "set init.theta 30: quaternion q4 = cos 15 deg" "$(field 3 "$OUT")" \
    "$(awk -v pi=$PI 'BEGIN { printf "%.17g", cos(pi / 12) }')" 1e-12
run_dmf -c 'set theta0 0.05 rad; show theta0; set theta0 -3 deg; show theta0'
assert_eq "theta0 is an angle too" "$OUT" "theta0 = 2.864788976 deg${NL}theta0 = -3 deg"
run_dmf -c 'set init.q 10; show init.q; set init.q 2 deg/s; show init.q; set init.q 1 rad/s; show init.q'
assert_eq "rates: deg/s by default, deg/s or rad/s suffix" "$OUT" \
    "init.q = 10 deg/s${NL}init.q = 2 deg/s${NL}init.q = 57.29577951 deg/s"
run_dmf -c 'set init.p 1 rad/s; set init.r -5; print p r'
assert_close "set init.p 1 rad/s: print p in deg/s" "$(field 1 "$OUT")" \
    "$(awk -v pi=$PI 'BEGIN { printf "%.17g", 180 / pi }')" 1e-10
assert_close "set init.r -5: print r" "$(field 2 "$OUT")" -5 1e-12

# --- range ends --------------------------------------------------------------------
run_dmf -c "set dt 10; set tend 0; set m 1e9; set init.theta 90; set init.phi -180; set init.psi 180; set theta0 89; set g 0; set $EVERY 0; set CDconst 10; show dt tend m init.theta init.phi init.psi theta0 g $EVERY CDconst"
assert_rc "closed range ends are accepted" 0
assert_eq "range ends: values" "$OUT" \
    "dt = 10 s${NL}tend = 0 s${NL}m = 1000000000 kg${NL}init.theta = 90 deg${NL}init.phi = -180 deg${NL}init.psi = 180 deg${NL}theta0 = 89 deg${NL}g = 0 m/s^2${NL}$EVERY = 0${NL}CDconst = 10"
run_dmf -c 'set init.theta -1.5 rad; show init.theta'
assert_eq "an angle in rad inside the deg range" "$OUT" "init.theta = -85.94366927 deg"
run_dmf -c 'set init.theta 1.6 rad'
assert_rc "an angle in rad beyond 90 deg: exit status 1" 1
assert_eq "an angle in rad beyond 90 deg: message" "$ERR" \
    "-c:1: init.theta: 1.6 rad is out of range; allowed: -90 <= value <= 90 deg"
run_dmf -c 'set dt 10.0001'
assert_eq "dt above 10 s" "$ERR" "-c:1: dt: 10.0001 is out of range; allowed: 0 < value <= 10 s"
run_dmf -c 'set theta0 90'
assert_eq "theta0 90" "$ERR" "-c:1: theta0: 90 is out of range; allowed: -89 <= value <= 89 deg"
run_dmf -c 'set g -1'
assert_eq "g negative" "$ERR" "-c:1: g: -1 is out of range; allowed: 0 <= value <= 1000 m/s^2"

# --- auto ------------------------------------------------------------------------------
run_dmf -c 'set Zw 123; show Zw; set Zw -5 kg/s; show Zw; set Zw auto; show Zw'
assert_rc "dimensional derivative: exit status 0" 0
assert_eq "dimensional derivative: a value, with its unit, then auto" "$OUT" \
    "Zw = 123 kg/s${NL}Zw = -5 kg/s${NL}Zw = auto"
run_dmf -c 'set Mq -4.43 "kg m^2/s"; show Mq'
assert_eq "Mq with its unit" "$OUT" "Mq = -4.43 kg m^2/s"
run_dmf -c 'set m auto'
assert_rc "auto on a plain parameter: exit status 1" 1
assert_eq "auto on a plain parameter: message" "$ERR" \
    "-c:1: m: 'auto' is not a number; allowed: 0 < value <= 1e+09 kg"

# --- choices ---------------------------------------------------------------------------
run_dmf -c 'set stepper euler; show stepper; set stepper ab3; show stepper; set stepper ab4; show stepper; set stepper rk4; show stepper; set stepper ab2; show stepper'
assert_rc "stepper choices: exit status 0" 0
assert_eq "stepper choices" "$OUT" "stepper = euler${NL}stepper = ab3${NL}stepper = ab4${NL}stepper = rk4${NL}stepper = ab2"
run_dmf -c 'show aero; set aero linear; show aero; set aero none; show aero'
assert_eq "aero choices, none by default" "$OUT" "aero = none${NL}aero = linear${NL}aero = none"
run_dmf -c 'set aero Linear'
assert_eq "choices are case-sensitive" "$ERR" "-c:1: aero: 'Linear' is not allowed; one of: none linear uvlm constant"

# --- integers ----------------------------------------------------------------------------
run_dmf -c "set $EVERY 3; show $EVERY; set $EVERY 1e2; show $EVERY"
assert_eq "$EVERY: integers, also written 1e2" "$OUT" "$EVERY = 3${NL}$EVERY = 100"
run_dmf -c "set $EVERY 1.5"
assert_eq "$EVERY 1.5" "$ERR" \
    "-c:1: $EVERY: 1.5 is not an integer; allowed: 0 <= value <= 1000000000 (an integer)"
run_dmf -c "set $EVERY 5; case new other; vehicle new other; show $EVERY"
assert_eq "$EVERY belongs to the session, not to a case" "$OUT" "$EVERY = 5"

# --- where a parameter lives ---------------------------------------------------------
run_dmf -c 'set m 3; set dt 0.5; vehicle new v2; case new c2; show m dt; vehicle use default; case use default; show m dt'
assert_eq "set changes the current vehicle or case only" "$OUT" \
    "m = 1 kg${NL}dt = 0.001 s${NL}m = 3 kg${NL}dt = 0.5 s"

# --- edits during a run wait for reset -----------------------------------------------
run_dmf -c 'set aero none; set dt 0.1; step 1; set dt 0.5; step continue 1; print t; reset; step 1; print t'
assert_eq "set dt during a run applies at reset (step continue goes on with the old one)" "$OUT" "0.20000000000000001${NL}0.5"
run_dmf -c 'set dt 0.1; set dt 0.2; step 1; print t'
assert_eq "set before the first step applies at once" "$OUT" "0.20000000000000001"

# --- show derivatives ---------------------------------------------------------------
run_dmf -c 'source data/jetstar.dmf; show derivatives'
assert_rc "show derivatives: exit status 0" 0
assert_eq "show derivatives: title" "$(printf '%s\n' "$OUT" | head -1)" \
    "# option-1 derivatives of vehicle jetstar, FM axes, about u0 = 136.33 m/s, theta0 = 0 deg"
assert_match "show derivatives: second line is a header" "$(printf '%s\n' "$OUT" | sed -n 2p)" \
    "^# nondim	value	dim	value	unit	source$"
assert_lines "show derivatives: 30 derivatives (9 of controls) and 2 header lines" "$OUT" 32
D=$OUT
dim() { printf '%s\n' "$D" | awk -v n="$1" '$3 == n { print $4 }'; }
# Formulas (model.h), with the Jetstar's rho = 1.225, u0 = 136.33, S = 50.4,
# b = 16.38, c = 3.33, m = 17329, g = 9.81, theta0 = 0.
jet() { awk -v r=1.225 -v u=136.33 -v S=50.4 -v b=16.38 -v c=3.33 -v m=17329 -v g=9.81 "BEGIN { printf \"%.17g\", $1 }"; }
assert_rel "Zw = rho u0 S Czw / 2 = -21 884 kg/s (the seed's erratum)" "$(dim Zw)" "$(jet 'r*u*S*(-5.2)/2')" 1e-7
assert_rel "Xu = rho u0 S Cxu / 2 (no weight term at theta0 = 0)" "$(dim Xu)" "$(jet 'r*u*S*(-0.05)/2')" 1e-7
assert_rel "Zu = -2 m g / u0 (weight term, Czu = 0)" "$(dim Zu)" "$(jet '-2*m*g/u')" 1e-7
assert_rel "Zq = rho u0 c S Czq / 4" "$(dim Zq)" "$(jet 'r*u*c*S*(-0.3709)/4')" 1e-7
assert_rel "Zwdot = rho c S Czadot / 4" "$(dim Zwdot)" "$(jet 'r*c*S*(-0.1266)/4')" 1e-7
assert_rel "Mw = rho u0 c S Cmw / 2" "$(dim Mw)" "$(jet 'r*u*c*S*(-0.6)/2')" 1e-7
assert_rel "Mq = rho u0 c^2 S Cmq / 4" "$(dim Mq)" "$(jet 'r*u*c*c*S*(-0.82)/4')" 1e-7
assert_rel "Mwdot = rho c^2 S Cmadot / 4" "$(dim Mwdot)" "$(jet 'r*c*c*S*(-0.28)/4')" 1e-7
assert_rel "Yp = rho u0 b S Cyp / 4" "$(dim Yp)" "$(jet 'r*u*b*S*0.1779/4')" 1e-7
assert_rel "Lv = rho u0 b S Clv / 2" "$(dim Lv)" "$(jet 'r*u*b*S*(-0.08)/2')" 1e-7
assert_rel "Lp = rho u0 b^2 S Clp / 4" "$(dim Lp)" "$(jet 'r*u*b*b*S*(-0.366)/4')" 1e-7
assert_rel "Nr = rho u0 b^2 S Cnr / 4" "$(dim Nr)" "$(jet 'r*u*b*b*S*(-0.16)/4')" 1e-7
assert_match "show derivatives: units" "$D" "^  Cmq	-0\.82	Mq	-19133\.763	kg m\^2/s	computed$"
assert_no_match "show derivatives: no override yet" "$D" "override$"

run_dmf -c 'source data/jetstar.dmf; set theta0 10; show derivatives'
D=$OUT
assert_match "show derivatives: title has theta0" "$D" "theta0 = 10 deg$"
assert_rel "Xu gains + 2 m g sin(theta0) / u0" "$(dim Xu)" \
    "$(jet "r*u*S*(-0.05)/2 + 2*m*g*sin(10*$PI/180)/u")" 1e-7
assert_rel "Zu = -2 m g cos(theta0) / u0" "$(dim Zu)" "$(jet "-2*m*g*cos(10*$PI/180)/u")" 1e-7
run_dmf -c 'source data/jetstar.dmf; set g 5; show derivatives'
D=$OUT
assert_rel "Zu follows the case's g" "$(dim Zu)" "$(awk 'BEGIN { printf "%.17g", -2 * 17329 * 5 / 136.33 }')" 1e-7
run_dmf -c 'source data/jetstar.dmf; set Zw -20000; set Cmq -1; show derivatives'
D=$OUT
assert_match "show derivatives: an override is marked" "$D" "^  Czw	-5\.2	Zw	-20000	kg/s	override$"
assert_rel "show derivatives: a new non-dimensional value is used" "$(dim Mq)" "$(jet 'r*u*c*c*S*(-1)/4')" 1e-7
run_dmf -c 'source data/jetstar.dmf; set Zw -20000; set Zw auto; show derivatives'
D=$OUT
assert_match "show derivatives: auto goes back to computed" "$D" "^  Czw	-5\.2	Zw	-21884\.237	kg/s	computed$"

# --- checks made when a run is built ---------------------------------------------
run_dmf -c 'set Ixz 2; echo set-ok; step'
assert_rc "Ixz^2 > Ix Iz: exit status 1" 1
assert_eq "Ixz^2 > Ix Iz: set is accepted" "$OUT" "set-ok"
assert_eq "Ixz^2 > Ix Iz: the run is refused" "$ERR" \
    "-c:3: vehicle 'default': Ix Iz must exceed Ixz^2 (Ix=1, Iz=1, Ixz=2 kg m^2)"
run_dmf -c 'set Iz 5; print t'
assert_rc "inertia triangle inequality: exit status 1" 1
assert_eq "inertia triangle inequality: message" "$ERR" \
    "-c:2: vehicle 'default': inertia violates the triangle inequality (Ix=1, Iy=1, Iz=5 kg m^2)"
run_dmf -c 'source data/drone.dmf; step; print t'
assert_rc "the drone's rounded inertias (Iz = Ix + Iy - 1e-4) are accepted" 0

done_testing
