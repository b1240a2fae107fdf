# tests/cli/test_inputs.sh - `input`: schedules as case parameters, their
# list, the errors, the applied values as variables, the schedule stored
# with the run (rerun flies it again bit for bit), the wind table.
. tests/lib.sh
J="$TOP/data/jetstar.dmf"
DB=$TMPD/in.db

printf '0 0\n1, 2   # a comment\n\n3 1\n' > "$TMPD/thrust.txt"
run_dmf -q --db "$DB" "$J" -c "set Cmde -1.1; set Czde -0.4; input de doublet 1 0.5 0.02rad; input thrust table $TMPD/thrust.txt; input list"
assert_rc "input: schedules set" 0
assert_match "input list: the doublet in deg (0.02 rad), exact" "$OUT" "^  de +0 deg +doublet 1 0.5 1.1459155902616465$"
assert_match "input list: the table's numbers, not its file" "$OUT" "^  thrust +0 N +table 0 0 1 2 3 1$"
assert_match "input list: the others off" "$OUT" "^  flap.f +0 Hz +off$"
assert_lines "input list: a header, nine inputs and the gust" "$OUT" 11

run_dmf -q --db "$DB" "$J" -c 'show derivatives'
assert_match "show derivatives: the control derivatives" "$OUT" "^  Cmde[[:space:]]+0[[:space:]]+Mde[[:space:]]+0[[:space:]]+N m/rad[[:space:]]+computed$"

run_dmf -q --db "$DB" "$J" -c 'set Cmde -1.1; modes long matrices'
assert_match "modes long matrices: the header names the states and the inputs" "$OUT" "^# x' +du +w +q +dtheta +de +thrust +ug +wg$"
assert_match "modes long matrices: q' from de is Mde / Iy (no Mwdot)" "$OUT" "^  q .* -11.51711 +0 +"
assert_match "modes long matrices: thrust gives du' = 1 / m" "$OUT" "^  du .* 5.770673e-05 "
run_dmf -q --db "$DB" "$J" -c 'modes full matrices'
assert_match "modes full matrices: refused with the reason" "$ERR" "the full Jacobian has no inputs"

# The applied values are variables; the schedule is in the run's snapshot.
run_dmf -q --db "$DB" "$J" -c 'set Cmde -1.1; input de doublet 1 0.5 2; set thrust 100; run 1.2; print de thrust; run 0.4; print de; run 1; print de t q theta'
assert_rc "a doublet flown" 0
FIRST=$(printf '%s\n' "$OUT" | tail -1)
assert_eq "de and thrust applied: the doublet's + half, then its - half, then the set value" \
    "$(printf '%s\n' "$OUT" | head -3 | tr '\n' '|')" "2	100|-2|$FIRST|"
assert_match "the elevator moved the aircraft" "$(field 3 "$FIRST")" "^-?[0-9]"
run_dmf -q --db "$DB" -c 'run show 1'
assert_match "the run's snapshot holds the schedule" "$OUT" "input.de.*doublet 1 0.5 2"
run_dmf -q --db "$DB" -c 'rerun 1; print de t q theta'
assert_eq "rerun flies the schedule again, bit for bit" "$OUT" "$FIRST"
assert_eq "the stored samples hold de" "$(sqlite3 "$DB" 'SELECT max(de), min(de) FROM samples WHERE run = 1')" "2.0|-2.0"

# Errors: one line each, naming what is wrong.
run_dmf -q --db "$DB" "$J" -c 'input dx step 1 2'
assert_match "an unknown input is named" "$ERR" "^-c:1: no input 'dx'; one of: de da dr thrust flap.f"
run_dmf -q --db "$DB" "$J" -c 'input de step 1'
assert_eq "a schedule short of numbers" "$ERR" "-c:1: input de: step takes these numbers: \`step T VALUE\`"
run_dmf -q --db "$DB" "$J" -c 'input de ramp 2 1 3'
assert_eq "a ramp backwards" "$ERR" "-c:1: input de: ramp: T1 = 1 s must come after T0 = 2 s"
run_dmf -q --db "$DB" "$J" -c 'input de step 1 2 kg'
assert_match "a unit of another quantity" "$ERR" "^-c:1: input de: "
run_dmf -q --db "$DB" "$J" -c "input de table $TMPD/none.txt"
assert_match "a table file that is not there" "$ERR" "^-c:1: .*none.txt: cannot read"
printf '0 1 2\n' > "$TMPD/three.txt"
run_dmf -q --db "$DB" "$J" -c "input de table $TMPD/three.txt"
assert_match "a table line of three numbers" "$ERR" "^-c:1: .*three.txt:1: 3 numbers; each line holds two"
run_dmf -q --db "$DB" "$J" -c 'set input.de jump 1'
assert_match "set input.NAME checks the schedule" "$ERR" "^-c:1: input.de: 'jump' is not a schedule"
run_dmf -q --db "$DB" "$TOP/data/drone.dmf" -c 'set aero uvlm; input dr step 0 1; run 0.01'
assert_match "option 2 refuses the rudder, with the reason" "$ERR" "^-c:3: dr is set or scheduled, but aero uvlm has no such control surface: .*no aileron or rudder"
run_dmf -q --db "$DB" "$J" -c 'input flap.f step 1 2; run 0.01'
assert_match "a flapping input without a flapping wing" "$ERR" "no flapping wing"

# The wind table: against distance flown; the wind is a variable.
printf '0 0\n100 0\n200 -3\n1000 -3\n' > "$TMPD/wind.txt"
run_dmf -q --db "$DB" "$J" -c "input gust table $TMPD/wind.txt; set gust.dir vertical; run 2; print wzI vT vG alpha gamma gammaG"
assert_rc "a wind table flown" 0
assert_eq "the wind at the CG after 272 m: -3 m/s (down)" "$(field 1 "$OUT")" "-3"
assert_match "vT (air) and vG (ground) differ in the wind" "$(field 2 "$OUT") $(field 3 "$OUT")" "^13[0-9.]+ 13[0-9.]+$"
run_dmf -q --db "$DB" "$J" -c "input gust table $TMPD/wind.txt; show gust.model gust.table"
assert_match "input gust table sets gust.model table" "$OUT" "^gust.model = table"

# A file of before the wind (sample_state without wxI wyI wzI): opening it
# adds them, 0 in its rows, and its samples read as before (vT = vG).
old=$TMPD/old.db
run_dmf -q --db "$old" "$J" -c 'set store.every 100; run 1'
VT_BEFORE=$(sqlite3 "$old" 'SELECT vT FROM samples WHERE run = 1 ORDER BY step DESC LIMIT 1')
sqlite3 "$old" 'DROP VIEW samples; ALTER TABLE sample_state DROP COLUMN wxI; ALTER TABLE sample_state DROP COLUMN wyI; ALTER TABLE sample_state DROP COLUMN wzI'
run_dmf -q --db "$old" -c 'runs'
assert_rc "a file without the wind columns opens" 0
assert_eq "its samples read as before: the wind 0, vT = vG" \
    "$(sqlite3 "$old" 'SELECT wxI, wzI, vT, vT = vG FROM samples WHERE run = 1 ORDER BY step DESC LIMIT 1')" "0.0|0.0|$VT_BEFORE|1"
done_testing
