# tests/store/test_store_trust.sh - runs a user can trust: the migration of
# version-3 files to the lean samples (values kept), a run whose process
# died is not shown as running, a database deleted or replaced during a
# session is noticed, and eight processes storing into one file.
. tests/lib.sh
command -v sqlite3 >/dev/null || { not_ok "sqlite3 shell installed (scripts/deps.sh)"; done_testing; }
J="$TOP/data/jetstar.dmf"
D="$TOP/data/drone.dmf"

# ---- version 3 -> 4 --------------------------------------------------------
# Runs of each kind (option 1 with a model output column added on open, as
# Fconst was to version-3 files; option 2; the constant model) are written
# now, then copied into a file of the version-3 schema (its samples table
# has every variable, as dymoflaps 0.1 wrote them: the view's values are
# dymoflaps's, tests/unit/test_store_view.c) with an output column of a
# model this program lacks.  Opening it migrates it.  (The box falls from
# z = 0 with stop.ground off, as version 3 knew no ground: status complete.)
src=$TMPD/src.db
run_dmf --db "$src" "$J" -c 'set store.every 7; excite phugoid 0.01; run 20'
run_dmf --db "$src" "$D" -c 'set store.every 1; set aero uvlm; run 0.02'
run_dmf --db "$src" -c 'vehicle new box; case new fall; set aero constant; set constant.Fx 3; set store.every 1; set init.uI -5; set stop.ground off; run 1'
assert_eq "three source runs" "$(sqlite3 "$src" 'SELECT count(*) FROM runs')" 3
v3=$TMPD/v3.db
sqlite3 "$v3" < tests/store/schema_v3.sql
# The columns version 3 had (the inputs and the wind came later: a file of
# version 3 has none of them, its runs flew in still air with no inputs).
v3cols="SELECT name FROM pragma_table_info('samples') WHERE name IN (SELECT name FROM pragma_table_info('samples', 'v3')) OR name IN ('Fconst', 'Xother')"
cols=$(sqlite3 "$src" "ATTACH '$v3' AS v3; SELECT group_concat(name, ', ') FROM ($v3cols)")
sqlite3 "$v3" "PRAGMA user_version = 3; ALTER TABLE samples ADD COLUMN Fconst REAL; ALTER TABLE samples ADD COLUMN Xother REAL;
    ATTACH '$src' AS src;
    INSERT INTO runs (id, uuid, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, message, wall_time, version, build, started_at, finished_at)
        SELECT id, uuid, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, message, wall_time, version, build, started_at, finished_at FROM src.runs;
    INSERT INTO run_params SELECT * FROM src.run_params;
    INSERT INTO run_state SELECT * FROM src.run_state;
    INSERT INTO metrics SELECT * FROM src.metrics;
    INSERT INTO samples ($cols) SELECT $cols FROM src.samples;
    UPDATE samples SET Xother = step * 0.5 WHERE run = 3;"
cp "$v3" "$TMPD/v3-before.db"
run_dmf --db "$v3" -c 'db info'
assert_match "migration 3 -> now: the database is at version $SCHEMA_VERSION" "$OUT" "^schema version $SCHEMA_VERSION$"
assert_eq "migration 3 -> 4: every sample kept" \
    "$(sqlite3 "$v3" 'SELECT count(*) FROM samples')" "$(sqlite3 "$TMPD/v3-before.db" 'SELECT count(*) FROM samples')"
assert_eq "migration 3 -> 4: samples is a view, sample_state and no samples_v3 tables" \
    "$(sqlite3 "$v3" "SELECT group_concat(type || ':' || name, ' ') FROM (SELECT type, name FROM sqlite_schema WHERE name IN ('samples', 'sample_state', 'samples_v3') ORDER BY name)")" \
    "table:sample_state view:samples"
# Every value of every column: the same to 1e-12 relative (theta, phi and
# psi to an ulp or so, test_store_view.c), NULL where it was NULL.
cmp=$(sqlite3 "$v3" "ATTACH '$TMPD/v3-before.db' AS old; SELECT count(*), sum($(sqlite3 "$src" "ATTACH '$TMPD/v3-before.db' AS v3; SELECT group_concat(printf('(a.\"%s\" IS b.\"%s\" OR abs(a.\"%s\" - b.\"%s\") <= 1e-12 * abs(b.\"%s\"))', name, name, name, name, name), ' AND ') FROM ($v3cols) WHERE name NOT IN ('run', 'step')"))
    FROM samples a JOIN old.samples b USING (run, step)")
n=$(sqlite3 "$v3" 'SELECT count(*) FROM samples')
assert_eq "migration 3 -> 4: every value of every variable equal (NULL where NULL)" "$cmp" "$n|$n"
assert_match "migration 3 -> 4: a NaN output (another model's) is NULL" \
    "$(sqlite3 "$v3" "SELECT count(*) > 0, count(CLw), count(Fconst) FROM samples WHERE run = 1")" "^1\|0\|0$"
assert_match "migration 3 -> 4: the option-2 run keeps its wing outputs" \
    "$(sqlite3 "$v3" "SELECT count(*) = count(CLw) AND count(*) > 0 FROM samples WHERE run = 2")" "^1$"
assert_eq "migration 3 -> 4: the output column of a model this program lacks is kept" \
    "$(sqlite3 "$v3" "SELECT sum(Xother = step * 0.5), count(Xother) FROM samples WHERE run = 3")" \
    "$(sqlite3 "$v3" "SELECT count(*), count(*) FROM samples WHERE run = 3")"
assert_eq "migration 3 -> 4: integrity and foreign keys ok" \
    "$(sqlite3 "$v3" 'PRAGMA integrity_check; PRAGMA foreign_key_check')" "ok"
run_dmf --db "$v3" -c 'db delete run 2'
assert_eq "migration 3 -> 4: a deleted run's samples go with it (foreign keys cascade)" \
    "$(sqlite3 "$v3" "SELECT (SELECT count(*) FROM sample_state WHERE run = 2), (SELECT count(*) FROM sample_state WHERE run = 1) > 0")" "0|1"
assert_eq "migration 3 -> 4: run_summary counts the samples" \
    "$(sqlite3 "$v3" "SELECT samples FROM run_summary WHERE id = 3")" "$(sqlite3 "$v3" "SELECT count(*) FROM samples WHERE run = 3")"
run_dmf --db "$v3" "$J" -c 'set store.every 10; run 1'
assert_eq "migration 3 -> 4: new runs are stored next to the old ones" \
    "$(sqlite3 "$v3" "SELECT count(*) FROM samples WHERE run = 4")" 101
assert_eq "db export reads the view: one row per sample" \
    "$("$DMF" --db "$v3" -c "db export 3 $TMPD/e.csv" 2>&1; tail -n +2 "$TMPD/e.csv" | wc -l)" \
    "wrote $(sqlite3 "$v3" "SELECT count(*) FROM samples WHERE run = 3") samples of run 3 to $TMPD/e.csv
$(sqlite3 "$v3" "SELECT count(*) FROM samples WHERE run = 3")"

# store_dt: NULL when store.every rules, else store.dt.
run_dmf --db "$TMPD/dt.db" "$J" -c 'set store.every 5; run 0.1; reset; set store.every 0; set store.dt 0.01; run 0.1'
assert_eq "runs.store_dt: NULL under store.every, store.dt under store.every 0" \
    "$(sqlite3 "$TMPD/dt.db" "SELECT group_concat(coalesce(store_dt, 'NULL') || ':' || store_every, ' ') FROM runs")" "NULL:5 0.01:0"

# ---- a run whose process died ------------------------------------------------
db=$TMPD/kill.db
"$DMF" --db "$db" "$D" -c 'set stop.ground off; set store.every 100; run 1e4' >/dev/null 2>&1 &
pid=$!
i=0; while [ $i -lt 50 ] && [ "$(sqlite3 "$db" 'SELECT count(*) FROM runs' 2>/dev/null)" != 1 ]; do sleep 0.1; i=$((i + 1)); done
sleep 1
kill -9 $pid; wait $pid 2>/dev/null
assert_eq "SIGKILL: the run row is left 'running' with its writer" \
    "$(sqlite3 "$db" "SELECT status, writer_pid, writer_host = '$(hostname)', length(writer_boot) > 0, writer_start > 0 FROM runs")" "running|$pid|1|1|1"
# A run of another host, and one of a live process of this one, stay running.
sqlite3 "$db" "INSERT INTO runs (case_name, vehicle_name, stepper, aero, dt, store_every, status, version, writer_pid, writer_host, writer_boot, writer_start)
    VALUES ('far', 'far', 'ab2', 'none', 0.1, 1, 'running', '0.1.0', $pid, 'another-host', 'x', 1),
           ('live', 'live', 'ab2', 'none', 0.1, 1, 'running', '0.1.0', $$, '$(hostname)', '$(cat /proc/sys/kernel/random/boot_id)', $(awk '{ sub(/.*\) /, ""); print $20 }' /proc/$$/stat))"
run_dmf --db "$db" -c 'runs'
assert_match "runs: the killed run is interrupted" "$OUT" "^  1	drone-glide	.*	interrupted	"
assert_eq "the database says why" "$(sqlite3 "$db" 'SELECT status, message FROM runs WHERE id = 1')" \
    "interrupted|its process (pid $pid on host $(hostname)) ended without finishing it; the samples written are kept"
assert_eq "another host's running run and a live process's are left alone" \
    "$(sqlite3 "$db" "SELECT group_concat(status, ' ') FROM runs WHERE id > 1")" "running running"
assert_eq "SIGKILL: integrity_check passes" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"
# A pid reused by another process (another start time) is not the writer.
sqlite3 "$db" "UPDATE runs SET writer_start = writer_start + 1 WHERE id = 3"
run_dmf --db "$db" -c 'runs'
assert_eq "a reused pid (another start time): interrupted" "$(sqlite3 "$db" 'SELECT status FROM runs WHERE id = 3')" "interrupted"

# ---- the database deleted or replaced during a session ---------------------------
# assert_line NAME TEXT LINE: LINE is one of the lines of TEXT, verbatim.
assert_line() {
    if printf '%s\n' "$2" | grep -Fxq -- "$3"; then ok "$1"; else not_ok "$1" "no line '$3' in:" "$2"; fi
}
# Commands come through a FIFO (one a line), so the file can change between
# two of them.
for how in rm mv wal truncate; do
    db=$TMPD/gone-$how.db
    rm -f "$TMPD/fifo"; mkfifo "$TMPD/fifo"
    "$DMF" --db "$db" -i "$J" < "$TMPD/fifo" >"$TMPD/out" 2>"$TMPD/err" &
    pid=$!
    exec 3>"$TMPD/fifo"
    printf 'set store.every 10\nrun 1\n' >&3
    i=0; while [ $i -lt 100 ] && [ "$(sqlite3 "$db" "SELECT status FROM runs" 2>/dev/null)" != complete ]; do sleep 0.05; i=$((i + 1)); done
    case $how in
    rm) rm -f "$db" "$db-wal" "$db-shm"; why="no file has that name now" ;;
    mv) "$DMF" --db "$TMPD/other.db" -c 'db info' >/dev/null 2>&1; mv "$TMPD/other.db" "$db"; why="the name now leads to another file" ;;
    wal) rm -f "$db-wal"; why="its -wal file is gone" ;;
    truncate) : >"$db-wal"; why="its -wal file was truncated" ;;
    esac
    printf 'reset\nrun 1\n' >&3
    echo 'db info' >&3
    exec 3>&-
    wait $pid; RC=$?
    ERR=$(cat "$TMPD/err")
    line="database $db was deleted or replaced during the session ($why): nothing more is stored in it; \`db open $db\` to start a new one"
    assert_line "$how: the next run is not stored, with one line saying why" "$ERR" "warning: run not stored: $line"
    assert_line "$how: db info says so too" "$ERR" "<stdin>:5: $line"
    assert_eq "$how: the session exits non-zero (db info failed)" "$RC" 1
done
# Without the db info: the run that could not be stored alone makes the script fail.
db=$TMPD/gone-only.db
rm -f "$TMPD/fifo"; mkfifo "$TMPD/fifo"
"$DMF" -q --db "$db" -i "$J" < "$TMPD/fifo" >"$TMPD/out" 2>"$TMPD/err" &
pid=$!
exec 3>"$TMPD/fifo"
printf 'set store.every 10\nrun 1\n' >&3
i=0; while [ $i -lt 100 ] && [ "$(sqlite3 "$db" "SELECT status FROM runs" 2>/dev/null)" != complete ]; do sleep 0.05; i=$((i + 1)); done
rm -f "$db" "$db-wal" "$db-shm"
printf 'reset\nrun 1\nprint t\n' >&3
exec 3>&-
wait $pid; RC=$?
assert_eq "deleted database: the script goes on (t = 1 s) and exits 1, its run not stored" "$RC $(cat "$TMPD/out")" "1 1"
# (The first run may show in it: the old -wal is still named after it.)
assert_eq "mv: the second run was not written into the file put in its place" \
    "$(sqlite3 "$TMPD/gone-mv.db" 'SELECT count(*) FROM runs WHERE id > 1')" 0

# ---- eight processes, one file ------------------------------------------------------
db=$TMPD/eight.db
pids=
for k in 1 2 3 4 5 6 7 8; do
    "$DMF" -q --db "$db" "$J" -c "set store.every 10; run $((k * 3)); save case; run 1" >/dev/null 2>"$TMPD/e$k" &
    pids="$pids $!"
done
rcs=
for p in $pids; do wait $p; rcs="$rcs $?"; done
assert_eq "eight writers: every process exits 0" "$rcs" " 0 0 0 0 0 0 0 0"
assert_eq "eight writers: no warnings" "$(cat "$TMPD"/e[1-8])" ""
assert_eq "eight writers: eight complete runs, each with all its samples" \
    "$(sqlite3 "$db" "SELECT count(*), sum(status = 'complete' AND (SELECT count(*) FROM sample_state s WHERE s.run = r.id) = steps / 10 + 1) FROM runs r")" "8|8"
assert_eq "eight writers: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"
done_testing
