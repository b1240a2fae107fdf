# tests/store/test_merge.sh - db merge: runs, samples, sweeps, vehicles and
# cases of other files copied with new ids; overlapping files, merging
# twice, an older schema, a newer one, a corrupt file and one that is gone;
# the parts of one sweep (as Slurm tasks write them) joined.
. tests/lib.sh
D=$TMPD
q() { sqlite3 "$1" "$2"; }
counts() { # FILE: runs, samples, metrics, params, states, sweeps, points, vehicles
    q "$1" "SELECT (SELECT count(*) FROM runs), (SELECT count(*) FROM sample_state), (SELECT count(*) FROM metrics),
        (SELECT count(*) FROM run_params), (SELECT count(*) FROM run_state), (SELECT count(*) FROM sweeps),
        (SELECT count(*) FROM sweep_points), (SELECT count(*) FROM vehicles)"
}

"$DMF" -q --db "$D/a.db" -c "source drone.dmf; save vehicle; run 5; sweep CDconst 0.01,0.02 run 5"
cp "$D/a.db" "$D/b.db"
"$DMF" -q --db "$D/b.db" -c "source drone.dmf; set CDconst 0.05; run 3"
run_dmf -q --db "$D/c.db" -c "source drone.dmf; run 1; db merge $D/a.db $D/b.db"
assert_rc "db merge of two overlapping files" 0
assert_eq "every run once: 1 own + 3 of a (b repeats them) + 1 of b" "$(q "$D/c.db" "SELECT count(*) FROM runs")" 5
assert_eq "no run twice (uuids)" "$(q "$D/c.db" "SELECT count(DISTINCT uuid) FROM runs")" 5
assert_eq "the copied runs' rows came with them" \
    "$(q "$D/c.db" "SELECT sum(n) FROM (SELECT count(*) n FROM sample_state WHERE run > 1)")" \
    "$(q "$D/b.db" "SELECT count(*) FROM sample_state")"
assert_eq "ids are remapped: the sweep's points name the copied runs, whose uuids are a's" \
    "$(q "$D/c.db" "SELECT group_concat(r.uuid) FROM sweep_points p JOIN runs r ON r.id = p.run ORDER BY p.point")" \
    "$(q "$D/a.db" "SELECT group_concat(r.uuid) FROM sweep_points p JOIN runs r ON r.id = p.run ORDER BY p.point")"
assert_eq "the saved vehicle came along with its parameters" \
    "$(q "$D/c.db" "SELECT count(*) FROM vehicle_params p JOIN vehicles v ON v.id = p.vehicle WHERE v.name = 'drone'")" \
    "$(q "$D/a.db" "SELECT count(*) FROM vehicle_params")"
same_samples() { # DB RUN DB RUN: the samples bit for bit
    a=$(q "$1" "SELECT count(*) FROM sample_state WHERE run = $2")
    b=$(sqlite3 "$3" "ATTACH '$1' AS o; SELECT count(*) FROM sample_state s JOIN o.sample_state t ON t.step = s.step
        WHERE s.run = $4 AND t.run = $2 AND s.t IS t.t AND s.x IS t.x AND s.z IS t.z AND s.uI IS t.uI AND s.wI IS t.wI
        AND s.q1 IS t.q1 AND s.q2 IS t.q2 AND s.FxI IS t.FxI AND s.FzI IS t.FzI AND s.M IS t.M")
    [ "$a" -gt 0 ] && [ "$a" = "$b" ] && echo same || echo "differ ($a vs $b)"
}
assert_eq "a copied run's samples are bit-identical to the original" \
    "$(same_samples "$D/a.db" 1 "$D/c.db" 2)" same
assert_eq "the merged file is sound (integrity, foreign keys)" \
    "$(q "$D/c.db" "PRAGMA integrity_check; PRAGMA foreign_key_check")" ok
before=$(sqlite3 "$D/c.db" .dump | cksum)
run_dmf -q --db "$D/c.db" -c "db merge $D/a.db $D/b.db"
assert_rc "merging the same files again" 0
assert_eq "merging the same files again changes nothing" "$(sqlite3 "$D/c.db" .dump | cksum)" "$before"
run_dmf --db "$D/c.db" -c "db merge $D/b.db"
assert_match "db merge says what it did" "$ERR" "^merged 1 file into .*c.db: 0 new runs, 0 new sweeps$"

# An older schema is migrated; a newer one, a corrupt and a missing file refuse the whole merge.
sqlite3 "$D/v4.db" < tests/store/schema_v4.sql && sqlite3 "$D/v4.db" "PRAGMA user_version = 4;
    INSERT INTO runs (id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, status, version)
    VALUES (1, 'old', 'old', 'ab2', 'none', 0.1, 1, 10, 1, 'complete', '0.1.0');
    INSERT INTO sample_state (run, step, t, x) VALUES (1, 10, 1.0, -3.5);"
run_dmf -q --db "$D/c.db" -c "db merge $D/v4.db"
assert_rc "a file of schema 4 merges" 0
assert_eq "its run and sample are there" "$(q "$D/c.db" "SELECT r.case_name, s.x FROM runs r JOIN sample_state s ON s.run = r.id WHERE r.case_name = 'old'")" "old|-3.5"
cp "$D/c.db" "$D/keep.db"
before=$(counts "$D/c.db")
sqlite3 "$D/new.db" "CREATE TABLE future(x); PRAGMA user_version = $((SCHEMA_VERSION + 1))"
head -c 20000 /dev/urandom > "$D/junk.db"
cp "$D/a.db" "$D/trunc.db" && truncate -s 40000 "$D/trunc.db"
"$DMF" -q --db "$D/d.db" -c "source drone.dmf; run 2"
for bad in "new.db:newer than this dymoflaps knows" "junk.db:(not a database|file is encrypted)" \
           "gone.db:No such file or directory" "trunc.db:(malformed|not a database|disk image)"; do
    f=${bad%%:*} why=${bad#*:}
    run_dmf -q --db "$D/c.db" -c "db merge $D/d.db $D/$f"
    assert_rc "db merge with $f: an error" 1
    assert_match "db merge with $f: one line naming it" "$ERR" "$f.*$why"
    assert_eq "db merge with $f: all or nothing (d.db, named first, not merged either)" "$(counts "$D/c.db")" "$before"
done
run_dmf -q --db "$D/c.db" -c "db merge $D/c.db"
assert_match "the current database itself is refused" "$ERR" "c.db is the current database itself"
run_dmf -q --db "$D/c.db" -c "db merge"
assert_match "db merge without a file" "$ERR" "usage: db merge FILE..."

# The parts of one sweep (the same uuid, each with some points run) join
# into one complete sweep, bit-identical to the sweep run at once.
U=0123456789abcdef0123456789abcdef
"$DMF" -q --db "$D/p1.db" -c "source drone.dmf; sweep CDconst 0.01,0.02,0.03 run 5 uuid $U points 1-2"
"$DMF" -q --db "$D/p2.db" -c "source drone.dmf; sweep CDconst 0.01,0.02,0.03 run 5 uuid $U points 3"
assert_eq "a part holds its points, the others pending" \
    "$(q "$D/p2.db" "SELECT group_concat(status, ' ') FROM (SELECT status FROM sweep_points ORDER BY point)")" \
    "pending pending complete"
run_dmf -q --db "$D/whole.db" -c "db merge $D/p1.db $D/p2.db; sweeps"
assert_match "the parts make one sweep, complete" "$OUT" "^  1	-	3	3	0	0	complete	"
"$DMF" -q --db "$D/local.db" -c "source drone.dmf; sweep CDconst 0.01,0.02,0.03 run 5"
for k in 1 2 3; do
    assert_eq "merged point $k is bit-identical to the local sweep's" \
        "$(same_samples "$D/local.db" "$(q "$D/local.db" "SELECT run FROM sweep_points WHERE point = $k")" \
            "$D/whole.db" "$(q "$D/whole.db" "SELECT run FROM sweep_points WHERE point = $k")")" same
done
done_testing
