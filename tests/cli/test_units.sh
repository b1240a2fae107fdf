#!/bin/sh
# set with units of other systems (the factors: tests/unit/test_units.c):
# the note on stderr and nothing on stdout, -q, units with blanks unquoted,
# the errors (another quantity, a decimal comma, integers out of range)
# and "did you mean" for a mistyped command or parameter.
. tests/lib.sh
NL='
'

# --- converted, said on stderr -------------------------------------------------------
run_dmf -c 'set m 1 lb; show m'
assert_rc "set m 1 lb: exit status 0" 0
assert_eq "set m 1 lb: stdout has only what show printed" "$OUT" "m = 0.45359237 kg"
assert_eq "set m 1 lb: stderr says the converted value" "$ERR" "m = 0.45359237 kg (from 1 lb)"
run_dmf -c 'set u0 250 kt; set init.q 30 rpm; set init.psi 0.25 rev'
assert_eq "knots, rpm and revolutions: one note each, in the parameter's unit" "$ERR" \
    "u0 = 128.6111111 m/s (from 250 kt)${NL}init.q = 180 deg/s (from 30 rpm)${NL}init.psi = 90 deg (from 0.25 rev)"
run_dmf -c 'set m 2 kg; set init.theta 3; set dt 1e-3 s; set Ix 4 "kg m^2"; set init.theta 0.1 rad; set init.q 1 rad/s'
assert_eq "a value in the parameter's own unit, its SI unit (rad, rad/s) or none: no note" "$ERR" ""
run_dmf -c 'set Xu auto; set Xu 3 slug/s; set Xu auto'
assert_eq "auto: no note; a derivative in slug/s: one" "$ERR" "Xu = 43.78170881 kg/s (from 3 slug/s)"
run_dmf -q -c 'set m 1 lb'
assert_eq "-q: no note" "$ERR" ""
run_dmf -c 'set g 1 g; set m 500 g; show g m'
assert_eq "g: standard gravity on an acceleration, a gram on a mass" "$OUT" \
    "g = 9.80665 m/s^2${NL}m = 0.5 kg"

# --- units with blanks need no quotes -----------------------------------------------
run_dmf -c 'set Ix 4 kg m^2; set Iy 4 slug ft^2; show Ix Iy'
assert_rc "set Ix 4 kg m^2 unquoted: exit status 0" 0
assert_eq "set Ix 4 kg m^2 unquoted: the words make the unit" "$OUT" \
    "Ix = 4 kg m^2${NL}Iy = 5.423271793 kg m^2"
run_dmf -c 'set Mq -4 slug ft^2 / s; show Mq'
assert_eq "a unit of four words" "$OUT" "Mq = -5.423271793 kg m^2/s"

# --- errors ------------------------------------------------------------------------------
run_dmf -c 'set m 1 ft; show m'
assert_rc "a unit of another quantity: exit status 1" 1
assert_eq "a unit of another quantity: one line naming both units" "$ERR" \
    "-c:1: m: '1 ft': unit 'ft' cannot be converted to kg; allowed: 0 < value <= 1e+09 kg"
run_dmf -c 'set flap.f 60 rpm'
assert_eq "rpm is no frequency in Hz" "$ERR" \
    "-c:1: flap.f: '60 rpm': unit 'rpm' cannot be converted to Hz; allowed: 0 <= value <= 1000 Hz"
run_dmf -c 'set c 5 furlongz'
assert_eq "an unknown unit" "$ERR" \
    "-c:1: c: '5 furlongz': unknown unit 'furlongz'; allowed: 0 < value <= 10000 m"
run_dmf -c 'set c 1,49'
assert_rc "set c 1,49: exit status 1" 1
assert_eq "set c 1,49: the decimal separator is a point" "$ERR" \
    "-c:1: c: '1,49': the decimal separator is a point (1.49); allowed: 0 < value <= 10000 m"
run_dmf -c 'set store.every 20000000001'
assert_eq "an integer out of range: the range in integers" "$ERR" \
    "-c:1: store.every: 20000000001 is out of range; allowed: 0 <= value <= 1000000000 (an integer)"
run_dmf -c 'set store.every 2.5'
assert_eq "not an integer: said so" "$ERR" \
    "-c:1: store.every: 2.5 is not an integer; allowed: 0 <= value <= 1000000000 (an integer)"

# --- a time with a unit: run ----------------------------------------------------------
run_dmf -c 'set stop.ground off; set dt 0.01; run 0.5 min; print t'
assert_close "run 0.5 min runs 30 s" "$OUT" 30 1e-9

# --- did you mean -------------------------------------------------------------------------
run_dmf -c 'sett dt 1'
assert_eq "sett: did you mean set" "$ERR" \
    "-c:1: unknown command 'sett'; did you mean set? (\`help\` lists the commands)"
run_dmf -c 'plto t'
assert_match "plto: a swap of two letters is one edit" "$ERR" "did you mean plot\?"
run_dmf -c 'set theta 3'
assert_match "set theta: init.theta first" "$ERR" "^-c:1: unknown parameter 'theta'; did you mean init\.theta, theta0"
run_dmf -c 'show IX'
assert_match "show IX: case does not count" "$ERR" "did you mean Ix\?"
run_dmf -c 'set gnuplot x'
assert_match "set gnuplot: the last part of a name" "$ERR" "did you mean plot\.gnuplot\?"
run_dmf -c 'set farw on'
assert_match "set farw: a name that contains it" "$ERR" "did you mean uvlm\.farwake\?"
run_dmf -c 'frobnicate'
assert_eq "nothing near: no suggestion" "$ERR" \
    "-c:1: unknown command 'frobnicate' (\`help\` lists the commands)"

done_testing
