#!/bin/sh
# Many processes storing into one database file at the same time: each
# run is written in short transactions while it goes on, so no writer is
# refused for a busy file; every run is stored complete, with all its
# samples, and the file stays sound.  Ids are never given out again.
. tests/lib.sh
J="$TOP/data/jetstar.dmf"
db="$TMPD/eight.db"

# Eight writers, each a 200-s flight with every step stored (200 001
# samples each); they start together.
pids=""
for k in 1 2 3 4 5 6 7 8; do
    "$DMF" -q --db "$db" "$J" -c "set store.every 1; set init.z $k; run 200" \
        >"$TMPD/w$k.out" 2>"$TMPD/w$k.err" &
    pids="$pids $!"
done
failed=0
for p in $pids; do wait "$p" || failed=$((failed + 1)); done
assert_eq "eight writers: every process exits 0" "$failed" 0
assert_eq "eight writers: no warnings" "$(cat "$TMPD"/w?.err)" ""
assert_eq "eight writers: eight runs, all complete with 200 000 steps and 200 001 samples" \
    "$(sqlite3 "$db" "SELECT count(*), sum(status = 'complete' AND steps = 200000 AND
        (SELECT count(*) FROM samples s WHERE s.run = r.id) = 200001) FROM runs r")" "8|8"
assert_eq "eight writers: each run is its own (init.z 1..8, one each)" \
    "$(sqlite3 "$db" "SELECT group_concat(v) FROM (SELECT DISTINCT value AS v FROM run_params
        WHERE scope = 'case' AND name = 'init.z' ORDER BY value)")" "1.0,2.0,3.0,4.0,5.0,6.0,7.0,8.0"
assert_eq "eight writers: every run's samples start at its own height" \
    "$(sqlite3 "$db" "SELECT count(*) FROM samples s JOIN run_params p ON p.run = s.run AND
        p.scope = 'case' AND p.name = 'init.z' WHERE s.step = 0 AND s.z = p.value")" 8
assert_eq "eight writers: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"

# A deleted id is never given out again, also to another process.
last=$(sqlite3 "$db" 'SELECT max(id) FROM runs')
run_dmf -q --db "$db" -c "db delete run $last"
run_dmf -q --db "$db" "$J" -c 'run 1'
assert_eq "a deleted id is not given out again" "$(sqlite3 "$db" 'SELECT max(id) FROM runs')" "$((last + 1))"
done_testing
