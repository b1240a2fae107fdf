# tests/cli/test_atmosphere.sh - atmosphere constant | isa through the
# binary (the variables, the loads scaling with the density, a glide at
# altitude), run until COND [max TIME] and stop.ground: the statuses
# stored, every bad input one line.
. tests/lib.sh
J="$TOP/data/jetstar.dmf"
DRONE="$TOP/data/drone.dmf"
DB=$TMPD/atm.db

# The air at 5 km: the 1976 standard's Table I (0.73643 kg/m^3, 255.676 K,
# 54 048 Pa, 320.545 m/s) to 0.1 %; constant keeps the vehicle's rho.
run_dmf -q --db :memory: "$J" -c 'set init.z 5000; set atmosphere isa; print rho Tair pair a mach'
assert_rel "isa at 5 km: rho" "$(field 1 "$OUT")" 0.73643 1e-3
assert_rel "isa at 5 km: Tair" "$(field 2 "$OUT")" 255.676 1e-3
assert_rel "isa at 5 km: pair" "$(field 3 "$OUT")" 54048 1e-3
assert_rel "isa at 5 km: a" "$(field 4 "$OUT")" 320.545 1e-3
assert_rel "isa at 5 km: mach = 136.33 / a" "$(field 5 "$OUT")" "$(echo "136.33 / $(field 4 "$OUT")" | bc -l)" 1e-12
run_dmf -q --db :memory: "$J" -c 'set init.z 5000; print rho Tair'
assert_match "constant: the vehicle's rho at any altitude, 288.15 K" "$OUT" "^1.2250000000000001	288.14999999999998$"

# cell ROW N: the N-th field of line ROW of $OUT.
cell() { printf '%s\n' "$OUT" | awk -v r="$1" -v n="$2" 'NR == r { print $n }'; }

# scales NAME SCRIPT SETUP TOL: SCRIPT prints FzI and a coefficient after a
# captive step at sea level, then (SETUP) in the standard atmosphere with rho:
# the force is rho / rho_ref times the first, the coefficient the same.
scales() {
    run_dmf -q --db :memory: "$2" -c "$3; set motion captive; run 0.02; print FzI $5; set atmosphere isa; $4; reset; run 0.02; print FzI $5 rho"
    assert_rel "$1: FzI is rho / rho_ref of the sea-level one" "$(cell 2 1)" "$(echo "$(cell 1 1) * $(cell 2 3) / 1.225" | bc -l)" "$6"
    assert_rel "$1: the same $5" "$(cell 2 2)" "$(cell 1 2)" 1e-12
}
# Option 1's loads scale with the density ratio (captive: the loads at the
# initial state; Czadot 0, so that no w-dot term enters), its coefficients do not;
# option 2's (a captive vortex-lattice wing) with the local density too.
scales "option 1 at 5 km" "$J" "set Czadot 0; set init.z 0" "set init.z 5000" CL 1e-12
scales "option 2 at 3 km" "$DRONE" "set aero uvlm; set init.theta 4; set init.z 0" "set init.z 3000" CLw 1e-9

# A glide at altitude: the speed of a model quadratic in the airspeed scales
# with 1/sqrt(sigma), sigma = rho / rho_ref at the end (1.06 / 1.225); option
# 1, linear about u0, gives (1/sigma - 1) u0 / 2 more, its first order: 0.3 %
# apart at this sigma, so 0.5 %.  The glide angle stays (L/D does).
run_dmf -q --db :memory: "$DRONE" -c 'set init.z 2000; set dt 0.005; run 200; print vT gamma; set atmosphere isa; reset; run 200; print vT gamma rho'
assert_rel "glide at altitude: vT / vT(constant) = 1/sqrt(sigma) to 0.5 %" "$(echo "$(cell 2 1) / $(cell 1 1)" | bc -l)" \
    "$(echo "1 / sqrt($(cell 2 3) / 1.225)" | bc -l)" 5e-3
assert_rel "glide at altitude: the same glide angle to 1 %" "$(cell 2 2)" "$(cell 1 2)" 1e-2

# Outside the standard atmosphere: one line naming the altitude.
run_dmf -q --db :memory: "$J" -c 'set atmosphere isa; set init.z 90000; run 1'
assert_rc "isa above 80 km: refused" 1
assert_match "isa above 80 km: one line" "$ERR" "^-c:3: atmosphere isa: the altitude z = 90000 m is outside the standard atmosphere's -5 km to 80 km \(init.z\)$"
assert_lines "isa above 80 km: only that line" "$ERR" 1

# run until: stops when the condition holds, stored as stopped with it.
run_dmf -q --db "$DB" "$DRONE" -c 'set init.z 100; run until z < 95 or abs(phi) > 60 max 60 s; print t z'
assert_rc "run until: ran" 0
assert_match "run until: says where it stopped" "$ERR" "^stopped at t = [0-9.]+ s: z < 95 or abs\(phi\) > 60$"
Z=$(field 2 "$OUT")
assert_lt "run until: z just below 95 m" "$Z" 95
assert_lt "run until: within a step of it" 94.99 "$Z"
assert_eq "run until: stored with the status stopped and the condition" \
    "$(sqlite3 "$DB" "SELECT status, stop_condition FROM runs ORDER BY id DESC LIMIT 1")" "stopped|z < 95 or abs(phi) > 60"
run_dmf -q --db "$DB" "$DRONE" -c 'set init.z 100; run until vT > 1000 max 0.5; print t'
assert_match "run until ... max: the condition never held, the run took TIME" "$OUT" "^0.5"
assert_eq "run until ... max: complete, the condition kept" \
    "$(sqlite3 "$DB" "SELECT status, stop_condition FROM runs ORDER BY id DESC LIMIT 1")" "complete|vT > 1000"

# stop.ground: the drone let go from rest at 10 m stops at the first step below z = 0.
run_dmf -q --db "$DB" "$DRONE" -c 'set init.uI 0; set init.z 10; run 10; print t z; run 1; print t z'
assert_lt "stop.ground: the run stops just below z = 0" "$(cell 1 2)" 0
assert_lt "stop.ground: within a step (less than 2 cm at under 20 m/s)" -0.02 "$(cell 1 2)"
assert_lt "stop.ground: after the fall of 10 m (more than sqrt(2 h / g) = 1.43 s)" 1.42 "$(cell 1 1)"
assert_match "stop.ground: a message" "$ERR" "^reached the ground at t = [0-9.]+ s \(z = -[0-9.e-]+ m after the step\); \`set stop.ground off\` and \`reset\` fly on below z = 0$"
assert_eq "stop.ground: a later run takes no step" "$(cell 2 1) $(cell 2 2)" "$(cell 1 1) $(cell 1 2)"
assert_eq "stop.ground: stored with the status ground" \
    "$(sqlite3 "$DB" "SELECT status FROM runs ORDER BY id DESC LIMIT 1")" "ground"
run_dmf -q --db :memory: "$DRONE" -c 'set init.uI 0; set init.z 10; set stop.ground off; run 10; print t'
assert_match "stop.ground off: flies on below 0" "$OUT" "^10\.0"
# A case that starts at z = 0 (the default case: no altitude given) stops
# too.  Let go from rest with aero none and ab2: the Euler first step
# leaves z at 0 (z' = wI = 0), the second takes it to 1.5 dt (-g dt) =
# -1.5 g dt^2 = -1.4715e-05 m at dt = 0.001 s; the line says why and what to do.
run_dmf -q --db "$DB" -c 'run 1; print t z; set init.z 100; reset; run 1; print t z' \
    -c 'set init.z 0; set stop.ground off; reset; run 1; print t z'
assert_rc "a case that starts at z = 0: ran" 0
assert_close "a case that starts at z = 0: stops after two steps" "$(cell 1 1)" 0.002 1e-15
assert_close "a case that starts at z = 0: z = -1.5 g dt^2" "$(cell 1 2)" "$(awk 'BEGIN { print -1.5 * 9.81 * 1e-6 }')" 1e-15
assert_eq "a case that starts at z = 0: the line says it started there and what to do" "$(printf '%s\n' "$ERR" | head -1)" \
    "reached the ground at t = 0.002 s (z = -1.47e-05 m after the step); the case started at z = 0 m: \`set init.z\` gives it an altitude, \`set stop.ground off\` flies on (then \`reset\`)"
assert_eq "a case that starts at z = 0: stored with the status ground and the line" \
    "$(sqlite3 "$DB" "SELECT status, message LIKE '%the case started at z = 0 m%' FROM runs ORDER BY id DESC LIMIT 1 OFFSET 2")" "ground|1"
assert_close "after it, set init.z and reset: the run flies 1 s" "$(cell 2 1)" 1 1e-12
assert_close "... from 100 m: z = 100 - g t^2/2 + g dt^2/2 (ab2)" "$(cell 2 2)" \
    "$(awk 'BEGIN { printf "%.17g", 100 - 9.81 / 2 + 9.81 * 1e-6 / 2 }')" 1e-9
assert_close "after it, set stop.ground off and reset: the run flies 1 s" "$(cell 3 1)" 1 1e-12
assert_close "... below z = 0: z = -g t^2/2 + g dt^2/2" "$(cell 3 2)" \
    "$(awk 'BEGIN { printf "%.17g", -9.81 / 2 + 9.81 * 1e-6 / 2 }')" 1e-9
assert_eq "only the first stopped: one line on stderr" "$(printf '%s\n' "$ERR" | grep -c '')" 1
run_dmf -q --db :memory: "$DRONE" -c 'set init.uI 0; set init.z -10; run 1; print t'
assert_match "a case that starts below 0 flies on" "$OUT" "^1\.0"

# rerun: a stopped run arms its condition again (its steps the max), a run
# that reached the ground stops there again (stop.ground is in its
# snapshot): the same status, steps, samples and final state, bit for bit.
RDB=$TMPD/rerun.db
record() { sqlite3 "$RDB" "SELECT status, steps, t_end, stop_condition, message FROM runs WHERE id = $1"; }
# rerun_same WHAT ID SCRIPT STATUS: SCRIPT stores run ID with STATUS (a
# pattern of its record), `rerun ID` stores ID + 1: the same record, every
# sample in every column (SQL compares REALs exactly) and the final state.
rerun_same() {
    run_dmf -q --db "$RDB" "$DRONE" -c "set store.every 50; $3" -c "rerun $2"
    assert_rc "rerun of $1: ran" 0
    assert_match "$1: stored as such" "$(record "$2")" "$4"
    assert_eq "rerun of $1: the same status, steps, t_end, condition and message" "$(record $(($2 + 1)))" "$(record "$2")"
    _eq=$(sqlite3 "$RDB" "SELECT group_concat(printf('a.\"%s\" IS b.\"%s\"', name, name), ' AND ')
        FROM pragma_table_info('sample_state') WHERE name <> 'run'")
    _n=$(sqlite3 "$RDB" "SELECT count(*) FROM sample_state WHERE run = $2")
    assert_lt "$1: samples stored" 0 "$_n"
    assert_eq "rerun of $1: every sample and the final state the same, bit for bit" \
        "$(sqlite3 "$RDB" "SELECT (SELECT count(*) FROM sample_state WHERE run = $(($2 + 1))),
            (SELECT count(*) FROM sample_state a JOIN sample_state b ON a.step = b.step WHERE a.run = $2 AND b.run = $(($2 + 1)) AND $_eq),
            (SELECT count(*) FROM run_state a JOIN run_state b ON a.i = b.i WHERE a.run = $2 AND b.run = $(($2 + 1)) AND a.value IS b.value)")" \
        "$_n|$_n|13"
    assert_eq "rerun of $1: its line again" "$(printf '%s\n' "$ERR" | sed -n 2p)" "$(printf '%s\n' "$ERR" | sed -n 1p)"
}
rerun_same "a stopped run" 1 'set init.z 100; run until z < 95 or abs(phi) > 60 max 60 s' \
    "^stopped\|[0-9]+\|[0-9.]+\|z < 95 or abs\(phi\) > 60\|stopped at t = "
rerun_same "a run that reached the ground" 3 'set init.uI 0; set init.z 10; run 10' "^ground\|[0-9]+\|[0-9.]+\|\|reached the ground at t = "
# A `run until` after other steps: a rerun arms it from t = 0, so it may stop sooner, and says so.
run_dmf -q --db "$RDB" "$DRONE" -c 'set init.z 100; run 1; run until t > 0.5' -c 'rerun 5'
assert_eq "run until that holds at once after other steps: stopped, no step more" "$(record 5 | cut -d'|' -f1,2)" "stopped|1539"
assert_match "its rerun stops sooner and says why" "$ERR" \
    "^warning: rerun of run 5 stopped at step 770, before the run's 1539: its \`run until t > 0.5\` began after other steps, a rerun arms it from t = 0$"

# Bad inputs: one line each.
for c in 'run until z <|a number, a variable or .\(. expected at the end of .z <.' \
         'run until foo > 1|.foo. in .foo > 1. is neither a variable' \
         'run until z + 1|.z \+ 1. is no condition' \
         'run until|a condition is expected' \
         'run until z < 0 < 1|one comparison at a time' \
         'run until z < 0 and 3|a comparison is expected after and/or' \
         'run until z < 0 max|max expects a TIME' \
         'run until z < 0 max -3|TIME -3 is negative' \
         'run max 3|max TIME goes with until' \
         'run until z < 0 max 3 parsecs|'; do
    cmd=${c%%|*}; msg=${c#*|}
    run_dmf -q --db :memory: "$DRONE" -c "$cmd"
    assert_rc "$cmd: refused" 1
    assert_lines "$cmd: one line" "$ERR" 1
    [ -n "$msg" ] && assert_match "$cmd: says what" "$ERR" "$msg"
done
done_testing
