# tests/cli/test_sweep.sh - parameter sweeps on this machine: the points,
# their runs and values in the database, failing points, Ctrl-C and
# resume, a killed worker, bit-identity with single runs, threads per
# worker, the tables, plot, compare and rerun of a sweep.
. tests/lib.sh
DB="$TMPD/sweep.db"
# a busy timeout: the sweep's workers write while the test reads (a bare sqlite3 says "database is locked")
q() { sqlite3 -cmd ".timeout 10000" "$DB" "$1"; }

# ---- the issue's case: drag against the glide angle of the option-1 drone ----
run_dmf -q --db "$DB" -c "source drone.dmf; sweep CDconst 0.01,0.02,0.03,0.04 jobs 2"
assert_rc "sweep CDconst 0.01,...,0.04 jobs 2 runs" 0
assert_eq "4 complete runs, one per point" \
    "$(q "SELECT count(*) FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.sweep = 1 AND r.status = 'complete' AND r.t_end >= 200")" 4
gammas=$(q "SELECT final_gamma FROM sweep_table WHERE sweep = 1 ORDER BY value")
falls=$(printf '%s\n' "$gammas" | awk 'NR > 1 && !($1 < prev) { bad = 1 } { prev = $1 } END { print bad ? "no" : "yes" }')
assert_eq "the final flight-path angle falls as the drag grows (sweep_table by value)" "$falls" yes
assert_lt "and it is a glide (final gamma < 0)" "$(printf '%s\n' "$gammas" | head -1)" 0
assert_eq "sweep_values: the point's value by name, in the parameter's unit" \
    "$(q "SELECT group_concat(value, ' ') FROM (SELECT value FROM sweep_values WHERE sweep = 1 AND name = 'CDconst' ORDER BY point)")" \
    "0.01 0.02 0.03 0.04"
assert_eq "the sweep is complete, its command recorded" \
    "$(q "SELECT status, points, command FROM sweeps WHERE id = 1")" \
    "complete|4|sweep CDconst 0.01,0.02,0.03,0.04 jobs 2"
cores=$(nproc)
per=$((cores / 2)); [ "$per" -ge 1 ] || per=1
assert_eq "no oversubscription: each of 2 workers ran with cores / 2 = $per threads" \
    "$(q "SELECT DISTINCT CAST(value AS INTEGER) FROM run_params WHERE scope = 'session' AND name = 'threads' AND run IN (SELECT run FROM sweep_points WHERE sweep = 1)")" "$per"

run_dmf -q --db "$DB" -c "sweep show 1 final_gamma final_vT"
assert_rc "sweep show ID METRIC..." 0
assert_lines "sweep show: a header and one line per point" "$OUT" 5
assert_match "sweep show: the header names the swept parameter and the metrics" "$OUT" \
    "^# point	CDconst	status	run	final_gamma	final_vT	message$"
g3=$(q "SELECT final_gamma FROM sweep_table WHERE sweep = 1 AND point = 3")
assert_match "sweep show: point 3's value, status and final_gamma" "$OUT" "^  3	0.03	complete	[0-9]+	$g3	"
run_dmf -q --db "$DB" -c "sweeps"
assert_match "sweeps lists the sweep with its counts" "$OUT" "^  1	-	4	4	0	0	complete	drone	drone-glide	"
run_dmf -q --db "$DB" -c "plot runs final_gamma vs CDconst sweep 1 to $TMPD/gamma.txt"
assert_rc "plot runs final_gamma vs CDconst sweep 1" 0
assert_match "the plot has the curve of the sweep" "$(cat "$TMPD/gamma.txt")" "final_gamma"
assert_match "and CDconst on its x axis" "$(cat "$TMPD/gamma.txt")" "CDconst"

# ---- bit-identical to the same case run alone ------------------------------------
run_dmf -q --db "$DB" -c "source drone.dmf; set CDconst 0.03; run"
alone=$(q "SELECT max(id) FROM runs")
point=$(q "SELECT run FROM sweep_points WHERE sweep = 1 AND point = 3")
same() { # RUN RUN: samples and final state equal bit for bit (SQL compares REALs exactly)
    q "SELECT (SELECT count(*) FROM sample_state WHERE run = $1) = (SELECT count(*) FROM sample_state WHERE run = $2)
       AND (SELECT count(*) FROM sample_state WHERE run = $1) > 0
       AND NOT EXISTS (SELECT 1 FROM sample_state a JOIN sample_state b ON a.step = b.step
           WHERE a.run = $1 AND b.run = $2 AND NOT (a.t IS b.t AND a.x IS b.x AND a.z IS b.z AND a.uI IS b.uI
           AND a.wI IS b.wI AND a.q IS b.q AND a.q1 IS b.q1 AND a.q2 IS b.q2 AND a.q3 IS b.q3 AND a.q4 IS b.q4
           AND a.FxI IS b.FxI AND a.FzI IS b.FzI AND a.M IS b.M))
       AND NOT EXISTS (SELECT 1 FROM run_state a JOIN run_state b ON a.i = b.i
           WHERE a.run = $1 AND b.run = $2 AND a.value <> b.value)"
}
assert_eq "point 3 (CDconst 0.03) is bit-identical to \`set CDconst 0.03; run\`" "$(same "$point" "$alone")" 1
# Option 2: 1 kernel thread in each of 2 workers against the session's default, alone.
run_dmf -q --db "$DB" -c "source drone.dmf; set aero uvlm; sweep wing.nx 2,3 run 0.02 jobs 2"
assert_rc "an option-2 sweep (wing.nx 2,3)" 0
run_dmf -q --db "$DB" -c "source drone.dmf; set aero uvlm; set threads 0; set wing.nx 3; run 0.02"
alone=$(q "SELECT max(id) FROM runs")
point=$(q "SELECT run FROM sweep_points WHERE sweep = 2 AND point = 2")
assert_eq "option 2: the point is bit-identical to the run alone (threads do not change results)" \
    "$(same "$point" "$alone")" 1

# ---- lists: ranges, log, units, choices; a point that fails --------------------
run_dmf -q --db "$DB" -c "source drone.dmf; sweep CDconst 0.01:0.04:4 dt 0.001:0.1:3 log run 1 name grid"
assert_rc "A:B:N and A:B:N log, two parameters" 0
assert_eq "the cartesian product: 4 x 3 points" "$(q "SELECT points FROM sweeps WHERE name = 'grid'")" 12
assert_eq "A:B:N gives N values from A to B inclusive" \
    "$(q "SELECT group_concat(text, ' ') FROM (SELECT DISTINCT text FROM sweep_values WHERE sweep = 3 AND name = 'CDconst' ORDER BY point)")" \
    "0.01 0.02 0.03 0.04"
assert_eq "A:B:N log: evenly spaced in log" \
    "$(q "SELECT group_concat(text, ' ') FROM (SELECT text FROM sweep_values WHERE sweep = 3 AND name = 'dt' AND point <= 3 ORDER BY point)")" \
    "0.001 0.01 0.1"
assert_eq "the first parameter varies slowest" \
    "$(q "SELECT group_concat(text, ' ') FROM (SELECT text FROM sweep_values WHERE sweep = 3 AND name = 'CDconst' AND point <= 4 ORDER BY point)")" \
    "0.01 0.01 0.01 0.02"
assert_eq "each point ran for TIME (run 1): t_end" "$(q "SELECT DISTINCT round(t_end, 6) FROM runs WHERE id IN (SELECT run FROM sweep_points WHERE sweep = 3)")" "1.0"
run_dmf -q --db "$DB" -c "plot runs final_gamma vs CDconst sweep 3 script $TMPD/grid.gp"
assert_rc "plot runs ... sweep ID of two swept parameters" 0
assert_eq "one curve per value of the second swept parameter" \
    "$(grep -o "title 'final_gamma, dt = [0-9.]*'" "$TMPD/grid.gp" | sort | tr '\n' ' ')" \
    "title 'final_gamma, dt = 0.001' title 'final_gamma, dt = 0.01' title 'final_gamma, dt = 0.1' "
run_dmf -q --db "$DB" -c "source drone.dmf; sweep init.uI -40,-30 kt run 1"
assert_eq "a unit after the list applies to each value (kt converted to m/s)" \
    "$(q "SELECT group_concat(round(value, 4), ' ') FROM (SELECT value FROM sweep_values WHERE sweep = 4 ORDER BY point)")" \
    "-20.5778 -15.4333"
assert_eq "the run starts with the converted value" \
    "$(q "SELECT round(si, 4) FROM run_params WHERE name = 'init.uI' AND run = (SELECT run FROM sweep_points WHERE sweep = 4 AND point = 1)")" \
    "-20.5778"
run_dmf -q --db "$DB" -c "source drone.dmf; sweep stepper ab2,rk4 run 1"
assert_eq "a choice is swept: each run has its stepper" \
    "$(q "SELECT group_concat(r.stepper, ' ') FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.sweep = 5 ORDER BY p.point")" "ab2 rk4"
run_dmf -q --db "$DB" -c "source drone.dmf; sweep CDconst 0.02,-1 dt 0.00065,5 run 100"
assert_rc "a sweep with failing points still ends well" 0
assert_eq "the refused value is stored as an error with why, the diverging point as diverged, the others complete" \
    "$(q "SELECT group_concat(status, ' ') FROM (SELECT status FROM sweep_points WHERE sweep = 6 ORDER BY point)")" \
    "complete diverged error error"
assert_match "the refused point's message names the parameter and its range" \
    "$(q "SELECT message FROM sweep_points WHERE sweep = 6 AND point = 3")" "CDconst"
assert_match "the diverged point has its run, stored as diverged" \
    "$(q "SELECT r.status || ' ' || p.message FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.sweep = 6 AND p.point = 2")" \
    "^diverged diverged at t = "
run_dmf -q --db "$DB" -c "sweeps"
assert_match "sweeps counts failed points" "$OUT" "^  6	-	4	1	3	0	complete	"

# ---- compare and rerun on the runs of a sweep -------------------------------------
run_dmf -q --db "$DB" -c "compare sweep 1"
assert_rc "compare sweep ID" 0
assert_match "compare sweep: the swept parameter differs across its runs" "$OUT" "CDconst.*0.01.*0.02.*0.03.*0.04"
run_dmf -q --db "$DB" -c "source drone.dmf; sweep CDconst 0.01:0.02:17 run 0.01; compare sweep $(( $(q "SELECT max(id) FROM sweeps") + 1 ))"
assert_match "compare sweep of more runs than compare takes: one line" "$ERR" "it has 17 runs; compare takes 2 to 16"
before=$(q "SELECT max(id) FROM runs")
run_dmf -q --db "$DB" -c "rerun sweep 1"
assert_rc "rerun sweep ID" 0
assert_eq "rerun sweep: one new run per run of the sweep" "$(q "SELECT max(id) - $before FROM runs")" 4
assert_eq "rerun sweep: the new runs are bit-identical to the points'" \
    "$(same "$((before + 1))" "$(q "SELECT run FROM sweep_points WHERE sweep = 1 AND point = 1")")" 1

# ---- sweep ... trim: each point trimmed, then run ------------------------------------
run_dmf -q --db "$DB" -c "source drone.dmf; sweep CDconst 0.01,0.03 aero linear,none trim run 1 jobs 2"
assert_rc "sweep CDconst ... aero linear,none trim run 1" 0
tid=$(q "SELECT max(id) FROM sweeps")
assert_eq "the sweep records that its points start from their trim" "$(q "SELECT start FROM sweeps WHERE id = $tid")" trim
assert_eq "the linear points complete, the aero-none points fail" \
    "$(q "SELECT group_concat(status, ' ') FROM (SELECT status FROM sweep_points WHERE sweep = $tid ORDER BY point)")" \
    "complete error complete error"
assert_match "a point whose trim fails keeps trim's reason" \
    "$(q "SELECT message FROM sweep_points WHERE sweep = $tid AND point = 2")" "^trim: aero none makes no aerodynamic force"
run_dmf -q --db "$DB" -c "source drone.dmf; set CDconst 0.03; trim; run 1"
trimmed=$(q "SELECT max(id) FROM runs")
tpoint=$(q "SELECT run FROM sweep_points WHERE sweep = $tid AND point = 3")
assert_eq "point 3 (CDconst 0.03, trim) is bit-identical to \`set CDconst 0.03; trim; run 1\`" "$(same "$tpoint" "$trimmed")" 1
# A trimmed glide stays trimmed: gamma at the end of the run is gamma at its start (to 1e-6 deg, the trim test's bound).
drift=$(q "SELECT max(abs((SELECT value FROM metrics WHERE run = p.run AND name = 'final_gamma')
                      - (SELECT gamma FROM samples WHERE run = p.run AND step = 0)))
           FROM sweep_points p WHERE p.sweep = $tid AND p.status = 'complete'")
assert_lt "each trimmed point flies its steady glide (final gamma - initial gamma < 1e-6 deg)" "$drift" 1e-6
g1=$(q "SELECT final_gamma FROM sweep_table WHERE sweep = $tid AND point = 1 AND name = 'CDconst'")
g3=$(q "SELECT final_gamma FROM sweep_table WHERE sweep = $tid AND point = 3 AND name = 'CDconst'")
assert_lt "and the trimmed glide steepens with the drag" "$g3" "$g1"
run_dmf -q --db "$TMPD/merged.db" -c "db merge $DB"
assert_eq "db merge keeps the sweep's start" \
    "$(sqlite3 "$TMPD/merged.db" "SELECT start FROM sweeps WHERE uuid = '$(q "SELECT uuid FROM sweeps WHERE id = $tid")'")" trim

# ---- Ctrl-C, resume, a killed worker ---------------------------------------------
# Points of ~1 s of CPU each, one worker: interrupted while the second runs.
wait_for() { # SQL: until it answers 1 (at most 60 s)
    i=0
    while [ "$(q "$1" 2>/dev/null)" != 1 ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
}
"$DMF" -q --db "$DB" -c "source drone.dmf; set stop.ground off; sweep CDconst 0.01,0.02,0.03 run 2500 jobs 1 name slow" \
    >"$TMPD/int.out" 2>"$TMPD/int.err" &
pid=$!
wait_for "SELECT count(*) >= 1 FROM sweep_points p JOIN sweeps s ON s.id = p.sweep WHERE s.name = 'slow' AND p.status = 'complete'
          AND EXISTS (SELECT 1 FROM runs WHERE status = 'running')"
kill -INT $pid
wait $pid
rc=$?
sid=$(q "SELECT id FROM sweeps WHERE name = 'slow'")
assert_eq "Ctrl-C: the sweep command ends normally" "$rc" 0
assert_match "Ctrl-C: it says so and how to go on" "$(cat "$TMPD/int.err")" "interrupted; \`sweep resume $sid\` runs the [0-9]+ missing"
assert_eq "Ctrl-C: the sweep is marked interrupted" "$(q "SELECT status FROM sweeps WHERE id = $sid")" interrupted
assert_eq "Ctrl-C: the finished point is kept" "$(q "SELECT status FROM sweep_points WHERE sweep = $sid AND point = 1")" complete
assert_eq "Ctrl-C: the point that ran is stored as interrupted, its run too" \
    "$(q "SELECT p.status, r.status FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.sweep = $sid AND p.point = 2")" \
    "interrupted|interrupted"
assert_eq "Ctrl-C: no worker is left running" "$(ps -o pid= --ppid $pid 2>/dev/null | wc -l)" 0
run_dmf -q --db "$DB" -c "sweep resume $sid"
assert_rc "sweep resume ID" 0
assert_eq "resume runs the missing points: all complete now" \
    "$(q "SELECT group_concat(status, ' ') FROM (SELECT status FROM sweep_points WHERE sweep = $sid ORDER BY point)")" \
    "complete complete complete"
assert_eq "resume: the sweep is complete" "$(q "SELECT status FROM sweeps WHERE id = $sid")" complete
assert_eq "resume: the first point kept its run" "$(q "SELECT count(*) FROM sweep_points WHERE sweep = $sid AND run IS NOT NULL")" 3
run_dmf -q --db "$DB" -c "sweep resume $sid"
assert_match "resume of a complete sweep says there is nothing to do" "$OUT" "has no missing points"

"$DMF" -q --db "$DB" -c "source drone.dmf; set stop.ground off; sweep CDconst 0.01,0.02 run 2500 jobs 2 name victim" \
    >"$TMPD/kill.out" 2>"$TMPD/kill.err" &
pid=$!
wait_for "SELECT count(*) = 2 FROM runs WHERE status = 'running'"
worker=$(q "SELECT writer_pid FROM runs WHERE status = 'running' ORDER BY id LIMIT 1")
kill -KILL "$worker"
wait $pid
sid=$(q "SELECT id FROM sweeps WHERE name = 'victim'")
assert_match "a killed worker is seen: its point is killed, with the signal" \
    "$(q "SELECT status || ': ' || message FROM sweep_points WHERE sweep = $sid AND status = 'killed'")" \
    "^killed: its worker \(pid $worker\) was killed by signal 9"
assert_eq "the killed point keeps its (partial) run" \
    "$(q "SELECT r.writer_pid FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.sweep = $sid AND p.status = 'killed'")" "$worker"
assert_eq "the other point completes" "$(q "SELECT count(*) FROM sweep_points WHERE sweep = $sid AND status = 'complete'")" 1
assert_match "the killed worker is reported on stderr as it happens" "$(cat "$TMPD/kill.err")" \
    "^warning: sweep $sid: point [12]: its worker \(pid $worker\) was killed by signal 9"
assert_eq "a sweep with a killed point is not complete (resume runs it)" "$(q "SELECT status FROM sweeps WHERE id = $sid")" interrupted

# The sweep's own process killed: its worker finishes its point, the sweep reads as interrupted.
last=$(q "SELECT max(id) FROM runs")
"$DMF" -q --db "$DB" -c "source drone.dmf; set stop.ground off; sweep CDconst 0.01,0.02 run 2500 jobs 1 name orphan" \
    >/dev/null 2>&1 &
pid=$!
wait_for "SELECT count(*) = 1 FROM runs WHERE id > $last AND status = 'running'"
kill -KILL $pid
wait $pid
wait_for "SELECT count(*) = 0 FROM runs WHERE id > $last AND status = 'running'"
sid=$(q "SELECT id FROM sweeps WHERE name = 'orphan'")
run_dmf -q --db "$DB" -c "sweeps"
assert_match "a sweep whose process was killed reads as interrupted" "$OUT" "^  $sid	orphan	2	1	0	1	interrupted	"
assert_eq "its worker, in a process group of its own, finished and stored its point" \
    "$(q "SELECT status FROM sweep_points WHERE sweep = $sid AND point = 1")" complete
run_dmf -q --db "$DB" -c "sweep resume $sid jobs 2"
assert_eq "and resume completes it" "$(q "SELECT status FROM sweeps WHERE id = $sid")" complete

# ---- the progress line (a terminal) ------------------------------------------------
script -qec "$DMF --db $DB -c 'source drone.dmf; set stop.ground off; sweep CDconst 0.01,0.02 run 400 jobs 1'" /dev/null >"$TMPD/tty.out" 2>&1
assert_match "on a terminal: a progress line with done, failed and eta" "$(tr '\r' '\n' <"$TMPD/tty.out")" \
    "sweep [0-9]+: 1/2 done, 0 failed, eta [0-9]+ s"
assert_match "and the last line says it is done" "$(tr '\r' '\n' <"$TMPD/tty.out")" "sweep [0-9]+: 2/2 done, 0 failed, "

# ---- Ctrl-C at the prompt (tmux) ---------------------------------------------------
if command -v tmux >/dev/null 2>&1; then
    unset TMUX
    SOCK=dmf-sweep-$$
    tmx() { tmux -L "$SOCK" "$@"; }
    trap 'tmx kill-server >/dev/null 2>&1; rm -rf "$TMPD"' EXIT
    tmx new-session -d -s p -x 200 -y 50 -c "$TOP" "HOME=$TMPD $DMF --db $DB; echo \$? >$TMPD/p.rc"
    screen() { tmx capture-pane -p -J -t p -S -2000 2>/dev/null; }
    until_screen() { i=0; while ! screen | grep -Eq -- "$1" && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done; }
    until_screen '^dymoflaps> $'
    tmx send-keys -t p "source drone.dmf" Enter "set stop.ground off" Enter "sweep CDconst 0.01,0.02,0.03 run 2500 jobs 1 name tty" Enter
    until_screen 'sweep [0-9]+: 1/3 done, 0 failed, eta [0-9]+ s'
    assert_match "at the prompt: the progress line while the sweep runs" "$(screen)" "sweep [0-9]+: 1/3 done, 0 failed, eta"
    tmx send-keys -t p C-c
    until_screen 'interrupted; `sweep resume'
    sid=$(q "SELECT id FROM sweeps WHERE name = 'tty'")
    assert_match "Ctrl-C at the prompt stops the sweep and says so" "$(screen)" \
        "^sweep $sid: 1/3 done, 0 failed.*; interrupted; \`sweep resume $sid\` runs the 2 missing"
    tmx send-keys -t p "sweeps" Enter
    until_screen "^ +$sid +tty +3 +1 +0 +2 +interrupted" # tmux shows tabs as blanks
    assert_match "the session goes on: sweeps shows it interrupted" "$(screen)" "^ +$sid +tty +3 +1 +0 +2 +interrupted"
    tmx send-keys -t p "quit" Enter
    i=0; while [ ! -s "$TMPD/p.rc" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
    assert_eq "and quits normally" "$(cat "$TMPD/p.rc" 2>/dev/null)" 0
else
    not_ok "tmux is installed (scripts/deps.sh installs it)"
fi

# ---- errors: one line each ---------------------------------------------------------
err() { # NAME COMMANDS REGEX
    run_dmf -q --db "$DB" -c "$2"
    assert_match "$1" "$ERR" "$3"
}
err "an unknown parameter" "sweep CDfoo 1,2" "sweep: unknown parameter 'CDfoo' \(\`help parameters\` lists them\)"
err "a parameter without a list" "sweep CDconst jobs 2" "sweep: CDconst needs a LIST \(v1,v2,... or A:B:N \[log\]\)"
err "a bad range" "sweep CDconst 0.01:x:3" "'0.01:x:3' is not A:B:N"
err "a range of 0 values" "sweep CDconst 0.01:0.02:0" "N is a count of values from 1 to 10000"
err "log needs a range" "sweep CDconst 0.01,0.02 log" "log goes with A:B:N"
err "log needs positive bounds" "sweep init.z -1:10:3 log" "log: A and B must be > 0"
err "a choice as a range" "sweep stepper 1:2:2" "stepper is a choice: list its values"
err "an empty value" "sweep CDconst 0.01,,0.02" "has an empty value"
err "threads is not swept" "sweep threads 1,2" "threads is not swept"
err "a parameter swept twice" "sweep CDconst 1,2 CDconst 3" "CDconst is swept twice"
err "bad jobs" "sweep CDconst 0.01 jobs 0" "jobs '0' is not a whole number from 1 to 1024"
err "bad run time" "sweep CDconst 0.01 run -3" "run -3: a time > 0 s is expected"
err "too many points" "sweep CDconst 0:1:200 dt 0.001:0.01:200" "more than 10000 points in all"
err "no parameter" "sweep jobs 2" "sweep: no parameter to sweep"
err "an in-memory database" "db open :memory:; sweep CDconst 0.01" "the database is in memory: the workers need a file"
err "sweep show of an unknown sweep" "sweep show 99" "has no sweep 99 \(\`sweeps\` lists them\)"
err "sweep show of an unknown metric" "sweep show 1 final_nothing" "no run of sweep 1 has a metric 'final_nothing'"
err "a bad sweep id" "sweep resume x" "'x' is not a sweep id"
err "plot runs of an unknown sweep" "plot runs final_gamma vs CDconst sweep 99 to $TMPD/x.txt" "has no sweep 99"

# ---- a point whose run stopped: the point says what its run says ----------------
# The drone glides down: from init.z 0 its run reaches the ground at once
# (stop.ground), from 100 m it flies the 1 s.
GDB="$TMPD/ground.db"
run_dmf -q --db "$GDB" -c "source drone.dmf; sweep init.z 0,100 run 1 jobs 2"
assert_rc "sweep init.z 0,100: ran" 0
assert_eq "the point whose run reached the ground is ground, the other complete; each its run's status" \
    "$(sqlite3 "$GDB" "SELECT group_concat(p.point || ' ' || p.status || ' ' || r.status, ', ') FROM
        (SELECT * FROM sweep_points ORDER BY point) p JOIN runs r ON r.id = p.run")" "1 ground ground, 2 complete complete"
assert_eq "the ground point has its run's message" \
    "$(sqlite3 "$GDB" "SELECT p.message = r.message AND p.message LIKE 'reached the ground at t = %' FROM sweep_points p JOIN runs r ON r.id = p.run WHERE p.point = 1")" 1
run_dmf -q --db "$GDB" -c "sweep show 1; sweeps; sweep resume 1"
assert_match "sweep show: the point's status ground" "$OUT" "^  1	0	ground	[0-9]+	reached the ground at t = "
assert_match "sweeps: a ground point is neither failed nor missing (2 complete, 0, 0)" "$OUT" "^  1	-	2	2	0	0	complete	"
assert_match "sweep resume: nothing to run again" "$OUT" "has no missing points \(2 complete, 0 failed\)"
done_testing
