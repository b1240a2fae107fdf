# tests/store/test_store_null.sh - the outputs of a model that did not fly
# are NULL in the database, not 0: the vortex-lattice (option 2) columns
# and metrics of an option-1 run, in a new file and in one migrated from
# version 2 (which wrote 0); the tables show them as "-".
. tests/lib.sh
command -v sqlite3 >/dev/null || { not_ok "sqlite3 shell installed (scripts/deps.sh)"; done_testing; }
DB=$TMPD/null.db
WING="'CLw', 'CDw', 'CMw', 'wake', 'heave', 'wpitch', 'GammaTE'"
FINAL="'final_CLw', 'final_CDw', 'final_CMw', 'final_wake', 'final_heave', 'final_wpitch', 'final_GammaTE'"

# Run 1: option 1 (aero linear); run 2: option 2 (aero uvlm), same drone.
run_dmf -q --db "$DB" data/drone.dmf -c 'run 0.05' -c 'set aero uvlm; reset; run 0.05'
assert_rc "an option-1 and an option-2 run stored" 0
assert_eq "option-1 run: its vortex-lattice metrics are NULL (7 of them, none with a value)" \
    "$(sqlite3 "$DB" "SELECT count(*), count(value) FROM metrics WHERE run = 1 AND name IN ($FINAL)")" "7|0"
assert_eq "option-2 run: the same metrics have values" \
    "$(sqlite3 "$DB" "SELECT count(value) FROM metrics WHERE run = 2 AND name IN ($FINAL)")" "7"
assert_eq "option-1 run: the wing columns of every sample are NULL" \
    "$(sqlite3 "$DB" "SELECT count(*) > 0, count(CLw) + count(CDw) + count(CMw) + count(wake) + count(heave) + count(wpitch) + count(GammaTE) FROM samples WHERE run = 1")" "1|0"
assert_eq "option-2 run: its samples have wing values" \
    "$(sqlite3 "$DB" "SELECT count(*) = count(CLw) AND count(CLw) > 0 FROM samples WHERE run = 2")" "1"
assert_eq "option-1 run: its own metrics have values (final_CL)" \
    "$(sqlite3 "$DB" "SELECT value IS NOT NULL FROM metrics WHERE run = 1 AND name = 'final_CL'")" "1"

# The tables show NULL as "-"; compare has no difference for it.
run_dmf -q --db "$DB" -c 'run show 1'
assert_match "run show: a NULL metric shows as -" "$OUT" "^  final_CLw	-	$"
run_dmf -q --db "$DB" -c 'compare 1 2'
assert_match "compare: NULL in the option-1 run, a value in the other, no difference" "$OUT" \
    "^  final_CLw		-	[0-9.e+-]+	-$"

# Version 2 wrote 0 there: migrating a version-2 file makes them NULL for a
# run of another model and keeps the values of a uvlm run.
V2=$TMPD/v2.db
sqlite3 "$V2" < tests/store/schema_v2.sql && sqlite3 "$V2" "PRAGMA user_version = 2;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'linear', 0.1, 1, 10, 1, 'complete', '0.1.0'),
           (2, 'b', 'b', 'ab2', 'uvlm', 0.1, 1, 10, 1, 'complete', '0.1.0');
    INSERT INTO samples (run, step, t, CL, CLw, CDw, CMw, wake, heave, wpitch, GammaTE)
    VALUES (1, 10, 1.0, 0.3, 0, 0, 0, 0, 0, 0, 0), (2, 10, 1.0, 0.3, 0.5, 0.01, -0.1, 40, 0.02, 3, 0.7);
    INSERT INTO metrics (run, name, value, unit) VALUES (1, 'final_CLw', 0, ''), (1, 'final_CL', 0.3, ''),
           (2, 'final_CLw', 0.5, ''), (1, 'final_GammaTE', 0, 'm^2/s');"
run_dmf -q --db "$V2" -c 'db info'
assert_rc "a version-2 file opens (migrated)" 0
assert_eq "migration from 2: the option-1 run's wing samples are NULL, its t kept" \
    "$(sqlite3 "$V2" "SELECT t, CLw IS NULL, GammaTE IS NULL FROM samples WHERE run = 1")" "1.0|1|1"
assert_eq "migration from 2: the option-1 run's wing metrics are NULL, final_CL kept" \
    "$(sqlite3 "$V2" "SELECT group_concat(name || '=' || coalesce(value, 'NULL'), ' ') FROM (SELECT * FROM metrics WHERE run = 1 ORDER BY name)")" \
    "final_CL=0.3 final_CLw=NULL final_GammaTE=NULL"
assert_eq "migration from 2: the uvlm run keeps its wing values" \
    "$(sqlite3 "$V2" "SELECT s.CLw, s.wake, m.value FROM samples s JOIN metrics m ON m.run = s.run WHERE s.run = 2")" "0.5|40.0|0.5"
done_testing
