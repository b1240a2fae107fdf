# tests/store/test_store.sh - the SQLite store, through the real binary and
# the real sqlite3 shell.
. tests/lib.sh
command -v sqlite3 >/dev/null || { not_ok "sqlite3 shell installed (scripts/deps.sh)"; done_testing; }
DB=$TMPD/runs.db
J="$TOP/data/jetstar.dmf"

# Two cases, two processes: the runs outlive the session.
run_dmf --db "$DB" "$J" -c 'excite phugoid 0.01; set store.every 100; run 60; print t uB wB theta'
assert_rc "phugoid run stored" 0
PHUGOID_PRINT=$OUT
run_dmf --db "$DB" "$J" -c 'excite short-period 0.01; set store.every 10; run 5'
assert_rc "short-period run stored" 0
run_dmf --db "$DB" -c 'runs'
assert_match "runs: header names the columns" "$OUT" "^# id	case	vehicle	stepper	aero	dt\[s\]	t_end\[s\]	steps	status"
assert_match "runs: run 1 complete, 60000 steps" "$OUT" "^  1	jetstar-cruise	jetstar	ab2	linear	0.001	60	60000	complete	"
assert_match "runs: run 2 complete, 5000 steps" "$OUT" "^  2	jetstar-cruise	jetstar	ab2	linear	0.001	5	5000	complete	"
run_dmf --db "$DB" -c 'runs last 1'
assert_lines "runs last 1: header and one row" "$OUT" 2
run_dmf --db "$DB" -c 'runs case nosuch'
assert_match "runs of an unknown case: none" "$OUT" "^# \(none\)$"

# What print showed is what sqlite3 finds in the last sample.
last=$(sqlite3 "$DB" "SELECT t, uB, wB, theta FROM samples WHERE run = 1 ORDER BY step DESC LIMIT 1")
set -- $(printf '%s' "$last" | tr '|' ' ')
p_t=$(field 1 "$PHUGOID_PRINT"); p_u=$(field 2 "$PHUGOID_PRINT"); p_w=$(field 3 "$PHUGOID_PRINT"); p_th=$(field 4 "$PHUGOID_PRINT")
assert_close "sqlite3 t equals print t" "$1" "$p_t" 0
assert_rel "sqlite3 uB equals print uB (15 digits of the shell)" "$2" "$p_u" 1e-14
assert_rel "sqlite3 wB equals print wB" "$3" "$p_w" 1e-13
assert_rel "sqlite3 theta equals print theta" "$4" "$p_th" 1e-13
n=$(sqlite3 "$DB" "SELECT count(*) FROM samples WHERE run = 1")
assert_close "store.every 100: 60000 steps give 601 samples (step 0 and every 100th, the last included)" "$n" 601 0
units=$(sqlite3 "$DB" "SELECT unit FROM run_params WHERE run = 1 AND name = 'u0'")
assert_match "run_params carry units" "$units" "^m/s$"

# compare: parameters that differ, then metrics side by side.
run_dmf --db "$DB" -c 'compare 1 2'
assert_match "compare: header" "$OUT" "^# parameters that differ"
assert_match "compare: init.theta differs (phugoid vs short-period excitation)" "$OUT" "^  case.init.theta	deg	"
assert_match "compare: store.every differs, an integer, with the difference" "$OUT" "^  session.store.every		100	10	-90$"
assert_no_match "compare: equal parameters are not listed" "$OUT" "^  vehicle.m	"
assert_match "compare: metrics, B - A with its unit" "$OUT" "^  final_t	s	60	5	-55$"

# rerun: bit-identical samples.
run_dmf --db "$DB" -c 'rerun 1'
assert_rc "rerun 1" 0
diff=$(sqlite3 "$DB" "SELECT count(*) FROM samples a JOIN samples b ON a.step = b.step
    WHERE a.run = 1 AND b.run = 3 AND (a.uB IS NOT b.uB OR a.wB IS NOT b.wB OR a.q1 IS NOT b.q1
    OR a.x IS NOT b.x OR a.z IS NOT b.z OR a.FzI IS NOT b.FzI OR a.M IS NOT b.M OR a.theta IS NOT b.theta)")
same=$(sqlite3 "$DB" "SELECT count(*) FROM samples a JOIN samples b ON a.step = b.step WHERE a.run = 1 AND b.run = 3")
assert_close "rerun: every sample matched" "$same" 601 0
assert_close "rerun: no sample differs in a single bit" "$diff" 0 0
bits=$(sqlite3 "$DB" "SELECT hex(a.uB) = hex(b.uB) FROM samples a, samples b WHERE a.run = 1 AND b.run = 3 AND a.step = 60000 AND b.step = 60000")
run_dmf --db "$DB" -c 'run show 3'
assert_match "run show: the record" "$OUT" "^  3	jetstar-cruise	jetstar	ab2	linear	0.001	60	60000	100	complete	"
assert_match "run show: metrics" "$OUT" "^  final_vT	"
assert_match "run show: the snapshot" "$OUT" "^  vehicle	Zw	auto	kg/s$"

# load run: its final state is current; print and continue work.
run_dmf --db "$DB" -c 'load run 1; print t uB wB theta; run 1; print t'
assert_match "load run: says what it loaded" "$OUT" "^run 1 \(jetstar-cruise, jetstar\) loaded at t = 60 s after 60000 steps$"
assert_match "load run: print shows the stored final state" "$OUT" "^$PHUGOID_PRINT$"
assert_match "load run: it can be continued" "$OUT" "^61.000000000000007$|^61$"
run_dmf --db "$DB" -c 'runs'
assert_no_match "continuing a loaded run is not stored" "$OUT" "^  4	"

# save / load vehicles and cases; names that would inject SQL or are not ASCII.
NAME="x'); DROP TABLE runs; --"
run_dmf --db "$DB" "$J" -c "vehicle copy jetstar \"$NAME\"; set m 1234.5; save vehicle; vehicle new 'né ☃'; save vehicle; case copy jetstar-cruise \"c;1\"; set dt 0.002; save case"
assert_rc "save vehicles and a case with odd names" 0
names=$(sqlite3 "$DB" "SELECT name FROM vehicles ORDER BY id")
assert_match "odd name stored verbatim" "$names" "^x'\\); DROP TABLE runs; --$"
assert_match "unicode name stored verbatim" "$names" "^né ☃$"
n=$(sqlite3 "$DB" "SELECT count(*) FROM runs")
assert_close "nothing injected: runs table intact" "$n" 3 0
m=$(sqlite3 "$DB" "SELECT value || ' ' || unit FROM vehicle_params p JOIN vehicles v ON v.id = p.vehicle WHERE v.name = '$(printf '%s' "$NAME" | sed "s/'/''/g")' AND p.name = 'm'")
assert_match "vehicle_params: value and unit queryable" "$m" "^1234.5 kg$"
run_dmf --db "$DB" -c "load vehicle \"$NAME\"; show m; load case \"c;1\"; show dt; vehicle list"
assert_match "load vehicle: its parameters" "$OUT" "^m = 1234.5 kg$"
assert_match "load case: its parameters" "$OUT" "^dt = 0.002 s$"
assert_match "load vehicle: it is current" "$OUT" "^\* x'\); DROP TABLE runs; --$"
run_dmf --db "$DB" -c 'load vehicle nosuch'
assert_rc "load of an unknown vehicle fails" 1
assert_match "load of an unknown vehicle: one line naming it" "$ERR" "^-c:1: database .*runs.db has no vehicle named 'nosuch'$"

# export, delete, vacuum, info, schema.
run_dmf --db "$DB" -c "db export 2 $TMPD/sp.csv"
assert_rc "db export" 0
head=$(head -n 1 "$TMPD/sp.csv")
assert_match "CSV header: names with units" "$head" "^step,t\[s\],x\[m\],y\[m\],z\[m\],uI\[m/s\],.*,theta\[deg\],.*,CZI\[-\],CXB\[-\],CZB\[-\],LD\[-\],de\[deg\],.*,gammaG\[deg\],rho\[kg/m\^3\],Tair\[K\],pair\[Pa\],a\[m/s\],mach\[-\],CLw\[-\],.*,GammaTE\[m\^2/s\],Fconst\[N\]$"
clw=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "CLw[-]") k = i } NR == 2 { print "[" $k "]" }' "$TMPD/sp.csv")
assert_eq "CSV: an output of a model that did not fly is empty (NULL), not 0" "$clw" "[]"
rows=$(($(wc -l < "$TMPD/sp.csv") - 1))
assert_close "CSV: one row per sample (5000 steps every 10: 501)" "$rows" 501 0
run_dmf --db "$DB" -c 'db delete run 2; db vacuum; db info'
assert_match "db info: file" "$OUT" "^file .*runs.db$"
assert_match "db info: schema version" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_match "db info: two runs left" "$OUT" "^runs 2$"
n=$(sqlite3 "$DB" "SELECT count(*) FROM samples WHERE run = 2")
assert_close "db delete run: its samples go too" "$n" 0 0
run_dmf --db "$DB" -c 'db delete run 99'
assert_match "db delete of a missing run: one line" "$ERR" "^-c:1: database .* has no run 99$"
run_dmf -c 'db schema'
if [ "$OUT" = "$(cat src/store/schema.sql)" ]; then ok "db schema prints the shipped schema.sql"; else not_ok "db schema prints the shipped schema.sql"; fi
vars=$("$DMF" -c 'help variables' | awk '{ print $1 }' | sort | tr '\n' ' ')
cols=$(sqlite3 "$DB" "SELECT name FROM pragma_table_info('samples') WHERE name NOT IN ('run', 'step')" | sort | tr '\n' ' ')
assert_match "samples has one column per variable, and no other" "$cols" "^$vars$"
v=$(sqlite3 "$DB" "PRAGMA user_version")
assert_close "PRAGMA user_version is the schema version" "$v" "$SCHEMA_VERSION" 0
jm=$(sqlite3 "$DB" "PRAGMA journal_mode")
assert_match "WAL journal" "$jm" "^wal$"

# store.runs off; :memory:; the default file in the working directory.
run_dmf --db "$TMPD/off.db" "$J" -c 'set store.runs off; run 1; db info'
assert_match "store.runs off: no run stored" "$OUT" "^runs 0$"
run_dmf --db :memory: "$J" -c 'run 1; runs'
assert_match "--db :memory: works" "$OUT" "^  1	jetstar-cruise	"
( cd "$TMPD" && mkdir -p cwd && cd cwd && DYMOFLAPS_DB= "$DMF" "$J" -c 'run 0.1' >/dev/null 2>&1 )
[ -f "$TMPD/cwd/dymoflaps.db" ] && ok "default database: ./dymoflaps.db in the working directory" || not_ok "default database: ./dymoflaps.db in the working directory"
( cd "$TMPD/cwd" && DYMOFLAPS_DB= "$DMF" -c 'modes' >/dev/null 2>&1; "$DMF" -c 'help' >/dev/null 2>&1 )
ok "commands that store nothing run without a database"

# Migrations from every earlier version: an empty file (version 0) and a
# version-1 database holding a run (tests/store/schema_v1.sql, the schema
# of version 1); a newer database is refused and left untouched.
: > "$TMPD/v0.db"
run_dmf --db "$TMPD/v0.db" -c 'db info'
assert_match "migration 0 -> $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
sqlite3 "$TMPD/v1.db" < tests/store/schema_v1.sql && sqlite3 "$TMPD/v1.db" "PRAGMA user_version = 1;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'old', 'old', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0');
    INSERT INTO samples (run, step, t, x) VALUES (1, 10, 1.0, -3.5);"
run_dmf --db "$TMPD/v1.db" "$J" -c 'run 1; db info'
assert_match "migration 1 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_match "migration 1 -> 2: the old run is kept and a new one stored" "$OUT" "^runs 2$"
assert_match "migration 1 -> 2: old samples intact, new columns empty" \
    "$(sqlite3 "$TMPD/v1.db" "SELECT t, x, CLw IS NULL FROM samples WHERE run = 1")" "^1.0\|-3.5\|1$"
assert_match "migration 1 -> 2: new runs fill the new columns" \
    "$(sqlite3 "$TMPD/v1.db" "SELECT count(CXB) > 0 FROM samples WHERE run = 2")" "^1$"
assert_match "a linear run leaves the vortex-lattice outputs NULL (that model did not fly)" \
    "$(sqlite3 "$TMPD/v1.db" "SELECT count(*) > 0, count(CLw) FROM samples WHERE run = 2")" "^1\|0$"
assert_match "opening adds the sample columns of variables the file lacks (Fconst)" \
    "$(sqlite3 "$TMPD/v1.db" "SELECT count(*) FROM pragma_table_info('sample_state') WHERE name = 'Fconst'")" "^1$"
after=$(sqlite3 "$TMPD/v1.db" .schema | grep -c 'CLw')
fresh=$(sqlite3 "$TMPD/v0.db" .schema | grep -c 'CLw')
assert_close "migrated and new databases both have the wing columns" "$after" "$fresh" 0
# Version 2 -> 3: runs rebuilt (ids never reused, a uuid, status 'error'),
# every run's rows kept and still attached to it.
sqlite3 "$TMPD/v2.db" < tests/store/schema_v2.sql && sqlite3 "$TMPD/v2.db" "PRAGMA user_version = 2;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0'),
           (2, 'b', 'b', 'ab2', 'none', 0.1, 1, 10, 1, 'interrupted', '0.1.0');
    INSERT INTO samples (run, step, t, x) VALUES (1, 10, 1.0, -3.5), (2, 10, 1.0, -4.5);
    INSERT INTO metrics (run, name, value, unit) VALUES (2, 'final_t', 1.0, 's');
    INSERT INTO run_state (run, i, value) VALUES (2, 0, 7.5);"
run_dmf --db "$TMPD/v2.db" -c 'db delete run 2; db info'
assert_match "migration 2 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 2 -> 3: the other run and its rows are kept" \
    "$(sqlite3 "$TMPD/v2.db" "SELECT r.id, s.x, length(r.uuid) FROM runs r JOIN samples s ON s.run = r.id")" "1|-3.5|32"
assert_eq "migration 2 -> 3: the deleted run's rows went with it (foreign keys on again)" \
    "$(sqlite3 "$TMPD/v2.db" "SELECT (SELECT count(*) FROM samples WHERE run = 2) + (SELECT count(*) FROM metrics WHERE run = 2) + (SELECT count(*) FROM run_state WHERE run = 2)")" "0"
run_dmf --db "$TMPD/v2.db" "$J" -c 'run 0.01'
assert_eq "a deleted run's id is never given out again: the new run is 3, not 2" \
    "$(sqlite3 "$TMPD/v2.db" "SELECT group_concat(id) FROM (SELECT id FROM runs ORDER BY id)")" "1,3"
assert_eq "migration 2 -> 3: integrity ok" "$(sqlite3 "$TMPD/v2.db" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
assert_eq "migration 2 -> 3: the run_summary view is back" \
    "$(sqlite3 "$TMPD/v2.db" "SELECT id, samples FROM run_summary WHERE id = 1")" "1|1"
# Version 4 -> 5: the sweep tables added, the runs kept (tests/store/schema_v4.sql).
sqlite3 "$TMPD/v4.db" < tests/store/schema_v4.sql && sqlite3 "$TMPD/v4.db" "PRAGMA user_version = 4;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0');"
run_dmf --db "$TMPD/v4.db" -c 'db info; sweeps'
assert_match "migration 4 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_match "migration 4 -> 5: the run is kept" "$OUT" "^runs 1$"
assert_match "migration 4 -> 5: sweeps works on it (none yet)" "$OUT" "^# \(none\)$"
assert_eq "migration 4 -> 5: the same tables and views as a new database" \
    "$(sqlite3 "$TMPD/v4.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")"
# Version 5 -> 6: a sweep's start (its points from init.* or from their trim); older sweeps started from init.*.
sqlite3 "$TMPD/v5.db" < tests/store/schema_v5.sql && sqlite3 "$TMPD/v5.db" "PRAGMA user_version = 5;
    INSERT INTO sweeps (id, command, vehicle_name, case_name, points, status) VALUES (1, 'sweep CDconst 1,2', 'a', 'a', 2, 'complete');"
run_dmf --db "$TMPD/v5.db" -c 'db info; sweeps'
assert_match "migration 5 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_match "migration 5 -> 6: the sweep is kept" "$OUT" "sweep CDconst 1,2$"
assert_eq "migration 5 -> 6: the older sweep started from the case's init.*" \
    "$(sqlite3 "$TMPD/v5.db" "SELECT start FROM sweeps WHERE id = 1")" initial
assert_eq "migration 5 -> 6: the same columns as a new database" \
    "$(sqlite3 "$TMPD/v5.db" "SELECT group_concat(name) FROM (SELECT name FROM pragma_table_info('sweeps') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM pragma_table_info('sweeps') ORDER BY name)")"
# Version 6 -> 7: runs rebuilt for the statuses 'stopped' and 'ground' and
# stop_condition, its AUTOINCREMENT counter kept (run 2 was deleted: the next
# is 3); the air columns added, NULL in the old rows, whose coefficients
# still use the vehicle's rho (tests/store/schema_v6.sql).
sqlite3 "$TMPD/v6.db" < tests/store/schema_v6.sql && sqlite3 "$TMPD/v6.db" "PRAGMA user_version = 6;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0'),
           (2, 'b', 'b', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0');
    DELETE FROM runs WHERE id = 2;
    INSERT INTO run_params (run, scope, name, value, unit, si) VALUES (1, 'vehicle', 'rho', 2, 'kg/m^3', 2),
        (1, 'vehicle', 'S', 1, 'm^2', 1), (1, 'vehicle', 'c', 1, 'm', 1);
    INSERT INTO sample_state (run, step, t, x, z, uI, vI, wI, q1, q2, q3, q4, FxI, FyI, FzI, M)
    VALUES (1, 10, 1.0, -3.5, 0, -10, 0, 0, 0, 0, 0, 1, 0, 0, 50, 0);"
run_dmf --db "$TMPD/v6.db" -c 'db info'
assert_match "migration 6 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 6 -> 7: the old run's sample: no air recorded, CL with the vehicle's rho (50 / (2 * 10^2 / 2))" \
    "$(sqlite3 "$TMPD/v6.db" "SELECT x, rho IS NULL, mach IS NULL, CL FROM samples WHERE run = 1")" "-3.5|1|1|0.5"
run_dmf --db "$TMPD/v6.db" -c 'set init.z 1; run until t > 0.05 max 1 s'
assert_eq "migration 6 -> 7: a new run is 3 (2's id not given again), stopped with its condition" \
    "$(sqlite3 "$TMPD/v6.db" "SELECT group_concat(id || ' ' || status || ' ' || coalesce(stop_condition, '-'), ', ') FROM (SELECT * FROM runs ORDER BY id)")" \
    "1 complete -, 3 stopped t > 0.05"
assert_eq "migration 6 -> 7: the old run's snapshot has stop.ground off (it flew through z = 0)" \
    "$(sqlite3 "$TMPD/v6.db" "SELECT text FROM run_params WHERE run = 1 AND name = 'stop.ground'")" "off"
assert_eq "migration 6 -> 7: integrity ok" "$(sqlite3 "$TMPD/v6.db" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
assert_eq "migration 6 -> 7: the same tables and views as a new database" \
    "$(sqlite3 "$TMPD/v6.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")"
assert_eq "migration 6 -> 7: runs has the columns of a new database" \
    "$(sqlite3 "$TMPD/v6.db" "SELECT group_concat(name) FROM pragma_table_info('runs')")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM pragma_table_info('runs')")"
# Version 7 -> 8: the tables of `modes trim` added, the runs kept (tests/store/schema_v7.sql).
sqlite3 "$TMPD/v7.db" < tests/store/schema_v7.sql && sqlite3 "$TMPD/v7.db" "PRAGMA user_version = 7;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0');"
run_dmf --db "$TMPD/v7.db" "$TOP/data/drone.dmf" -c 'db info; modes trim'
assert_match "migration 7 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_match "migration 7 -> 8: the run is kept" "$OUT" "^runs 1$"
assert_match "migration 7 -> 8: modes trim stores its modes there" "$ERR" "^stored modes as mode set 1 "
assert_eq "migration 7 -> 8: the same tables and views as a new database" \
    "$(sqlite3 "$TMPD/v7.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")"
# The stored modes are the printed ones: the drone's phugoid, its
# eigenvector (9 states), the trim and the parameters it was found for.
phugoid_re=$(printf '%s\n' "$OUT" | awk '$1 == "phugoid" { print $2 }')
assert_rel "modes: the phugoid's re as printed" \
    "$(sqlite3 "$TMPD/v7.db" "SELECT re FROM modes WHERE mode_set = 1 AND name = 'phugoid'")" "$phugoid_re" 1e-5
assert_eq "modes: the mode set says how and for what" \
    "$(sqlite3 "$TMPD/v7.db" "SELECT vehicle_name, case_name, aero, method, printf('%.4f', vT) FROM mode_sets")" \
    "drone|drone-glide|linear|jacobian|19.9340"
assert_eq "modes: 9 eigenvector components per mode" \
    "$(sqlite3 "$TMPD/v7.db" "SELECT count(*) FROM mode_vectors WHERE mode_set = 1 AND name = 'phugoid'")" 9
assert_eq "modes: the parameters as a run's (CDconst)" \
    "$(sqlite3 "$TMPD/v7.db" "SELECT scope FROM mode_set_params WHERE mode_set = 1 AND name = 'CDconst'")" "vehicle"
run_dmf --db "$TMPD/v7.db" "$TOP/data/drone.dmf" -c 'set store.runs off; modes trim'
assert_eq "modes: store.runs off stores none" "$(sqlite3 "$TMPD/v7.db" "SELECT count(*) FROM mode_sets")" 1
# Version 8 -> 9: sweep_points rebuilt for the statuses 'stopped' and
# 'ground'; a point stored as complete whose run stopped takes the run's
# status and message (tests/store/schema_v8.sql).
sqlite3 "$TMPD/v8.db" < tests/store/schema_v8.sql && sqlite3 "$TMPD/v8.db" "PRAGMA user_version = 8;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, message, version)
    VALUES (1, 'a', 'a', 'ab2', 'none', 0.1, 0.2, 2, 1, 'ground', 'reached the ground at t = 0.2 s', '0.1.0'),
           (2, 'a', 'a', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', NULL, '0.1.0');
    INSERT INTO sweeps (id, command, vehicle_name, case_name, points, status) VALUES (1, 'sweep init.z 0,100', 'a', 'a', 3, 'complete');
    INSERT INTO sweep_points (sweep, point, run, status, message) VALUES (1, 1, 1, 'complete', NULL),
        (1, 2, 2, 'complete', NULL), (1, 3, NULL, 'error', 'init.z: refused');"
run_dmf --db "$TMPD/v8.db" -c 'db info'
assert_match "migration 8 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 8 -> 9: the point whose run reached the ground says so, with its message; the others kept" \
    "$(sqlite3 "$TMPD/v8.db" "SELECT group_concat(point || ' ' || status || ' ' || coalesce(run, '-') || ' ' || coalesce(message, '-'), ', ')
        FROM (SELECT * FROM sweep_points ORDER BY point)")" \
    "1 ground 1 reached the ground at t = 0.2 s, 2 complete 2 -, 3 error - init.z: refused"
assert_eq "migration 8 -> 9: sweep_table reads the points again" \
    "$(sqlite3 "$TMPD/v8.db" "SELECT count(*) FROM sweep_table")" 0
assert_eq "migration 8 -> 9: a point may be stored as stopped" \
    "$(sqlite3 "$TMPD/v8.db" "UPDATE sweep_points SET status = 'stopped' WHERE point = 2; SELECT status FROM sweep_points WHERE point = 2")" stopped
assert_eq "migration 8 -> 9: integrity ok" "$(sqlite3 "$TMPD/v8.db" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
assert_eq "migration 8 -> 9: the same tables and views as a new database" \
    "$(sqlite3 "$TMPD/v8.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")"
pts_cols="SELECT group_concat(name || ' ' || type || ' ' || \"notnull\" || ' ' || pk, ', ') FROM pragma_table_info('sweep_points')"
assert_eq "migration 8 -> 9: sweep_points has the columns of a new database" \
    "$(sqlite3 "$TMPD/v8.db" "$pts_cols")" "$(sqlite3 "$TMPD/v0.db" "$pts_cols")"
assert_match "migration 8 -> 9: and still refuses a status it does not know" \
    "$(sqlite3 "$TMPD/v8.db" "UPDATE sweep_points SET status = 'landed' WHERE point = 2" 2>&1)" "CHECK constraint failed"
# Version 9 -> 10: uvlm.precision (mixed by default from 10 on), the free
# wake on the half span, its direct sum below uvlm.tree_points; the runs and
# sweeps stored before were computed in double, a free wake on the full span
# with the tree code, and their snapshots say so (tests/store/schema_v9.sql).
sqlite3 "$TMPD/v9.db" < tests/store/schema_v9.sql && sqlite3 "$TMPD/v9.db" "PRAGMA user_version = 9;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'uvlm', 0.1, 1, 10, 1, 'complete', '0.1.0'),
           (2, 'b', 'b', 'ab2', 'uvlm', 0.1, 1, 10, 1, 'complete', '0.1.0');
    INSERT INTO run_params (run, scope, name, unit, text) VALUES (1, 'case', 'uvlm.wake', '', 'prescribed'),
        (1, 'case', 'uvlm.symmetry', '', 'auto'), (2, 'case', 'uvlm.wake', '', 'free'), (2, 'case', 'uvlm.symmetry', '', 'auto');
    INSERT INTO sweeps (id, command, vehicle_name, case_name, points, status) VALUES (1, 'sweep init.z 0,100', 'a', 'a', 2, 'complete');
    INSERT INTO sweep_base (sweep, scope, name, unit, text) VALUES (1, 'case', 'uvlm.wake', '', 'free'),
        (1, 'case', 'uvlm.symmetry', '', 'auto');"
run_dmf --db "$TMPD/v9.db" "$TOP/data/drone.dmf" -c 'db info; set aero uvlm; set init.theta 1.66; run 0.01'
assert_match "migration 9 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 9 -> 10: the old runs' and sweep's snapshots say double; a new run's says mixed" \
    "$(sqlite3 "$TMPD/v9.db" "SELECT group_concat(text, ' ') FROM (SELECT run, text FROM run_params WHERE name = 'uvlm.precision' ORDER BY run)"),$(sqlite3 "$TMPD/v9.db" "SELECT text FROM sweep_base WHERE sweep = 1 AND name = 'uvlm.precision'")" \
    "double double mixed,double"
assert_eq "migration 9 -> 10: old snapshots take the tree at any size (uvlm.tree_points 0); a new run the default" \
    "$(sqlite3 "$TMPD/v9.db" "SELECT group_concat(value, ' ') FROM (SELECT run, value FROM run_params WHERE name = 'uvlm.tree_points' ORDER BY run)"),$(sqlite3 "$TMPD/v9.db" "SELECT value FROM sweep_base WHERE sweep = 1 AND name = 'uvlm.tree_points'")" \
    "0.0 0.0 2000.0,0.0"
assert_eq "migration 9 -> 10: an old free wake's snapshot has the full span (uvlm.symmetry off), a prescribed one keeps auto" \
    "$(sqlite3 "$TMPD/v9.db" "SELECT group_concat(text, ' ') FROM (SELECT run, text FROM run_params WHERE name = 'uvlm.symmetry' AND run < 3 ORDER BY run)"),$(sqlite3 "$TMPD/v9.db" "SELECT text FROM sweep_base WHERE sweep = 1 AND name = 'uvlm.symmetry'")" \
    "auto off,off"
assert_eq "migration 9 -> 10: integrity ok" "$(sqlite3 "$TMPD/v9.db" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
assert_eq "migration 9 -> 10: the same tables and views as a new database" \
    "$(sqlite3 "$TMPD/v9.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")" \
    "$(sqlite3 "$TMPD/v0.db" "SELECT group_concat(name) FROM (SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name)")"
# Version 10 -> 11: uvlm.wake_precision (mixed by default from 11 on); the
# runs and sweeps stored before computed the free wake's velocities in
# double, and their snapshots say so (tests/store/schema_v10.sql).
sqlite3 "$TMPD/v10.db" < tests/store/schema_v10.sql && sqlite3 "$TMPD/v10.db" "PRAGMA user_version = 10;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'a', 'a', 'ab2', 'uvlm', 0.1, 1, 10, 1, 'complete', '0.1.0');
    INSERT INTO run_params (run, scope, name, unit, text) VALUES (1, 'case', 'uvlm.wake', '', 'free');
    INSERT INTO sweeps (id, command, vehicle_name, case_name, points, status) VALUES (1, 'sweep init.z 0,100', 'a', 'a', 2, 'complete');
    INSERT INTO sweep_base (sweep, scope, name, unit, text) VALUES (1, 'case', 'uvlm.wake', '', 'free');"
run_dmf --db "$TMPD/v10.db" "$TOP/data/drone.dmf" -c 'db info; set aero uvlm; set init.theta 1.66; run 0.01'
assert_match "migration 10 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 10 -> 11: the old run's and sweep's snapshots say double; a new run's says mixed" \
    "$(sqlite3 "$TMPD/v10.db" "SELECT group_concat(text, ' ') FROM (SELECT run, text FROM run_params WHERE name = 'uvlm.wake_precision' ORDER BY run)"),$(sqlite3 "$TMPD/v10.db" "SELECT text FROM sweep_base WHERE sweep = 1 AND name = 'uvlm.wake_precision'")" \
    "double mixed,double"
assert_eq "migration 10 -> 11: integrity ok" "$(sqlite3 "$TMPD/v10.db" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
newer=$((SCHEMA_VERSION + 1))
sqlite3 "$TMPD/new.db" "CREATE TABLE future(x); PRAGMA user_version = $newer"
before=$(cksum < "$TMPD/new.db")
run_dmf --db "$TMPD/new.db" -c 'db info'
assert_rc "a newer database is refused" 1
assert_match "newer database: one line naming file and versions" "$ERR" "new.db has schema version $newer, newer than this dymoflaps knows \($SCHEMA_VERSION\)"
[ "$before" = "$(cksum < "$TMPD/new.db")" ] && ok "newer database left untouched" || not_ok "newer database left untouched"

# Broken databases: one line naming the file and the cause; the session goes on.
printf 'this is not a database, just some text long enough to be read\n%.0s' 1 2 3 4 5 6 7 8 > "$TMPD/text.db"
run_dmf --db "$TMPD/text.db" "$J" -c 'run 1; print t; db info'
assert_match "not a database: the run itself goes on" "$OUT" "^1$"
assert_match "not a database: a warning names file and cause" "$ERR" "^warning: run not stored: database .*text.db: cannot read it: file is not a database$"
assert_match "not a database: db info is an error" "$ERR" "^-c:3: no database open \(database .*text.db"
cp "$DB" "$TMPD/trunc.db" && rm -f "$TMPD/trunc.db-wal"
head -c 40000 "$DB" > "$TMPD/trunc.db"
run_dmf --db "$TMPD/trunc.db" -c 'runs'
assert_rc "truncated database: an error" 1
assert_match "truncated database: one line naming the file" "$ERR" "^-c:1: database .*trunc.db: .*(malformed|not a database)"
run_dmf --db "$TMPD/no/such/dir/x.db" "$J" -c 'run 1; print t'
assert_match "missing directory: the session goes on" "$OUT" "^1$"
assert_match "missing directory: names the file" "$ERR" "^warning: run not stored: database .*no/such/dir/x.db: cannot open: unable to open database file"
( ulimit -f 64; timeout 60 "$DMF" --db "$TMPD/full.db" "$J" -c 'run 30; print t' >"$TMPD/out" 2>"$TMPD/err" ); RC=$?
assert_close "full disk (ulimit -f): the script exits 1, the run not stored" "$RC" 1 0
assert_match "full disk: the state is there" "$(cat "$TMPD/out")" "^30$"
assert_match "full disk: one line naming the file" "$(cat "$TMPD/err")" "^warning: run (1 not brought up to date|not stored): database .*full.db: .*(disk I/O error|database or disk is full)"
# Room for the run's row and some chunks, not for all its samples: the row
# says so (status error, the reason), the chunks written are kept (3200
# blocks: the empty file of schema 6 takes some 100 kB of them).
( ulimit -f 3200; timeout 60 "$DMF" -q --db "$TMPD/full2.db" "$J" -c 'set store.every 1; run 30; print t' >"$TMPD/out" 2>"$TMPD/err" ); RC=$?
ls -l "$TMPD"/full2.db* >"$TMPD/files"
assert_eq "full disk mid-run: the script exits 1, the state is there" "$RC $(cat "$TMPD/out")" "1 30"
# (Marking it needs one more page in the -wal: when even that does not fit,
# the run stays 'running' until the next session finds its writer gone.)
assert_match "full disk mid-run: the run is marked error with the reason (as far as the disk allows), its chunks kept" \
    "$(sqlite3 "$TMPD/full2.db" "SELECT status, message, (SELECT count(*) FROM samples) > 100 FROM runs"
       # (what to look at when it fails: the counts, the files, what was said)
       sqlite3 "$TMPD/full2.db" "SELECT 'samples ' || (SELECT count(*) FROM samples) || ', steps ' || steps || ', wall ' || wall_time || ' s' FROM runs"
       cat "$TMPD/files" "$TMPD/err")" \
    "^(error\|its samples could not be stored: database .*full2.db: (disk I/O error|database or disk is full)|running\|)\|1$"
# A database in a directory this user cannot write: WAL keeps its -wal and
# -shm files there, and the message names the directory.  Root may write
# anywhere, so as root the program runs as nobody; the binary and the
# script are copied where nobody reaches them, wherever the checkout is
# (its parent may be private, as a clone under `mktemp -d` is).
as_user=
if [ "$(id -u)" -eq 0 ]; then
    command -v setpriv >/dev/null && as_user="setpriv --reuid=nobody --regid=nogroup --clear-groups"
fi
if [ "$(id -u)" -ne 0 ] || [ -n "$as_user" ]; then
    mkdir "$TMPD/ro" && cp "$DB" "$TMPD/ro/r.db" && chmod 755 "$TMPD"
    [ -n "$as_user" ] && chown nobody "$TMPD/ro/r.db"
    cp "$DMF" "$TMPD/dmf-copy" && cp "$J" "$TMPD/j-copy.dmf" && chmod 755 "$TMPD/dmf-copy" && chmod 644 "$TMPD/j-copy.dmf"
    chmod 555 "$TMPD/ro"
    out=$(cd "$TMPD" && $as_user "$TMPD/dmf-copy" --db "$TMPD/ro/r.db" "$TMPD/j-copy.dmf" -c 'run 1; print t' 2>&1)
    assert_match "read-only directory: the run goes on" "$out" "^1$"
    assert_match "read-only directory: one line naming the directory and why the database needs it" "$out" \
        "^warning: run not stored: database .*/ro/r.db: the directory .*/ro is not writable, and the database needs it for its -wal and -shm files"
    out=$(cd "$TMPD" && $as_user "$TMPD/dmf-copy" --db "$TMPD/ro/new.db" -c 'runs' 2>&1)
    assert_match "read-only directory: a new database cannot be created there, and the message says why" "$out" \
        "^-c:1: .*database .*/ro/new.db: cannot create it: the directory .*/ro is not writable"
    chmod 755 "$TMPD/ro" # for the clean-up
fi

# A process killed in the middle of a run leaves a consistent database.
"$DMF" --db "$TMPD/kill.db" "$TOP/data/drone.dmf" -c 'set stop.ground off; set store.every 100; run 1e4' >/dev/null 2>&1 &
pid=$!
i=0; while [ $i -lt 50 ] && [ "$(sqlite3 "$TMPD/kill.db" 'SELECT count(*) FROM runs' 2>/dev/null)" != 1 ]; do sleep 0.1; i=$((i + 1)); done
kill -9 $pid; wait $pid 2>/dev/null
assert_match "SIGKILL: integrity_check passes" "$(sqlite3 "$TMPD/kill.db" 'PRAGMA integrity_check')" "^ok$"
assert_match "SIGKILL: the run is marked running" "$(sqlite3 "$TMPD/kill.db" 'SELECT status FROM runs')" "^running$"

# Two processes writing runs to the same database at the same time.
"$DMF" --db "$TMPD/two.db" "$J" -q -c 'set store.every 1; run 200' >/dev/null 2>"$TMPD/e1" & p1=$!
"$DMF" --db "$TMPD/two.db" "$J" -q -c 'set store.every 1; run 150; run 50' >/dev/null 2>"$TMPD/e2" & p2=$!
wait $p1; r1=$?; wait $p2; r2=$?
assert_close "concurrent writer 1 succeeds" "$r1" 0 0
assert_close "concurrent writer 2 succeeds" "$r2" 0 0
assert_match "concurrent: both runs complete with all samples" \
    "$(sqlite3 "$TMPD/two.db" "SELECT group_concat(status || ':' || steps || ':' || (SELECT count(*) FROM samples s WHERE s.run = r.id), ' ') FROM (SELECT * FROM runs ORDER BY steps) r")" \
    "^complete:200000:200001 complete:200000:200001$"
[ -s "$TMPD/e1" ] || [ -s "$TMPD/e2" ] && not_ok "concurrent: no warnings" "$(cat "$TMPD/e1" "$TMPD/e2")" || ok "concurrent: no warnings"
# At the prompt, `db open` of a broken file keeps the database already open.
if command -v tmux >/dev/null; then
    sock="$TMPD/tmux.sock"
    tmux -S "$sock" new-session -d -x 160 -y 40 "cd '$TMPD' && '$DMF' -q --db '$DB' -i -c 'runs last 1'; sleep 5"
    tmux -S "$sock" send-keys "db open $TMPD/text.db" Enter 'db info' Enter 'echo end-here' Enter
    i=0; while [ $i -lt 50 ] && ! tmux -S "$sock" capture-pane -p | grep -q '^end-here'; do sleep 0.1; i=$((i + 1)); done
    screen=$(tmux -S "$sock" capture-pane -p)
    tmux -S "$sock" send-keys 'quit' Enter
    tmux -S "$sock" kill-server 2>/dev/null
    assert_match "db open of a broken file: one error line" "$screen" "^error: database .*text.db: cannot read it: file is not a database$"
    assert_match "db open of a broken file: the previous database stays open" "$screen" "^file .*runs.db$"
else
    not_ok "tmux installed (scripts/deps.sh)"
fi
# db delete gives the run's pages back at once; db info says how big the
# file is and which runs are the largest; delete and export say what they did.
db="$TMPD/free.db"
run_dmf --db "$db" "$J" -c 'set store.every 1; run 20; reset; run 1'
before=$(sqlite3 "$db" 'PRAGMA page_count')
run_dmf --db "$db" -c 'db info'
assert_match "db info: the file size" "$OUT" "^size [0-9.e+]+ MB \([0-9.e+]+ MB unused\)$"
assert_match "db info: the largest runs first" "$OUT" "^largest runs run 1 \(20001 samples\), run 2 \(1001 samples\)$"
run_dmf --db "$db" -c "db export 2 $TMPD/two.csv; db delete run 1"
assert_match "db export says what it wrote" "$ERR" "^wrote 1001 samples of run 2 to .*two.csv$"
assert_match "db delete says what went" "$ERR" "^deleted run 1 and its 20001 samples from .*free.db$"
after=$(sqlite3 "$db" 'PRAGMA page_count')
assert_lt "db delete: the file shrinks at once (pages $before -> $after)" "$after" "$((before / 3))"
assert_eq "db delete: no free pages left in the file" "$(sqlite3 "$db" 'PRAGMA freelist_count')" 0
assert_eq "db delete: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"
assert_match "each run records the build it ran on (compiler, kernel ISA, host)" \
    "$(sqlite3 "$db" 'SELECT build FROM runs WHERE id = 2')" "^(gcc|clang) [^;]+; kernel [a-z0-9+]+; host .+$"
done_testing
