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
# kill -9 five seconds into a stored 200-s option-2 flight: the chunks
# written every half second keep all but about the last second; the next
# session shows the run as interrupted, its samples kept.
db="$TMPD/kill-uvlm.db"
"$DMF" -q --db "$db" "$TOP/data/drone.dmf" -c 'set aero uvlm; run 200' >/dev/null 2>&1 &
pid=$!
i=0; while [ $i -lt 100 ] && [ "$(sqlite3 "$db" 'SELECT count(*) FROM runs' 2>/dev/null)" != 1 ]; do sleep 0.05; i=$((i + 1)); done
sleep 5
kill -9 $pid
{ wait $pid; } 2>/dev/null
assert_eq "kill -9 at 5 s: at least 4 s of the run's wall time is in the file" \
    "$(sqlite3 "$db" 'SELECT wall_time >= 4 AND steps > 0 FROM runs')" 1
# (on failure the values: t_end, the last sample's t, store_dt, steps, samples)
assert_eq "kill -9 at 5 s: the samples reach the stored state (within one store.dt)" \
    "$(sqlite3 "$db" "SELECT CASE WHEN t_end - (SELECT max(t) FROM samples) <= store_dt + 1e-9 THEN 1
        ELSE printf('t_end %.6f, last sample %.6f, store_dt %g, steps %d, samples %d', t_end,
                    (SELECT max(t) FROM samples), store_dt, steps, (SELECT count(*) FROM samples)) END FROM runs")" 1
assert_eq "kill -9 at 5 s: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" ok
run_dmf -q --db "$db" -c 'runs'
assert_match "kill -9 at 5 s: the next session shows the run interrupted" "$OUT" "[[:space:]]interrupted[[:space:]]"
assert_eq "kill -9 at 5 s: and says why in the file" \
    "$(sqlite3 "$db" "SELECT status, message LIKE '%ended without finishing it%' FROM runs")" "interrupted|1"
done_testing
