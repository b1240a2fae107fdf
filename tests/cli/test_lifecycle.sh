#!/bin/sh
# A run belongs to one vehicle and one case: making another one current
# (new, use, copy, load, or a sourced script that defines them) starts the
# next `run` from the case's initial state as a new stored run, instead of
# continuing the old one (which printed a plausible state of the wrong
# vehicle).  Edits with `set` wait for `reset`: until then `run` and `step`
# refuse, and `run continue` / `step continue` go on without them.
. tests/lib.sh
D=data
runs_in() { sqlite3 "$1" "SELECT count(*) FROM runs"; }

run_dmf --db "$TMPD/s.db" -c "source $D/drone.dmf; run 1; source $D/jetstar.dmf; run 1; print t vT"
assert_rc "source drone, run, source jetstar, run: exit 0" 0
assert_close "the second run starts at t = 0: t = 1 s" "$(field 1 "$OUT")" 1 1e-12
assert_close "and flies the Jetstar (vT = its u0 = 136.33 m/s, level flight)" "$(field 2 "$OUT")" 136.33 0.05
assert_eq "two runs stored" "$(runs_in "$TMPD/s.db")" 2
assert_eq "each with its own vehicle and case" \
    "$(sqlite3 "$TMPD/s.db" "SELECT vehicle_name || '/' || case_name || '/' || steps FROM runs ORDER BY id" | tr '\n' ' ')" \
    "drone/drone-glide/1539 jetstar/jetstar-cruise/1000 "

# Each way of switching: the next run is new (t = 1 after `run 1`, not 2).
# (A new case falls from z = 0: stop.ground off, the point is the switch.)
i=0
for switch in 'vehicle new v2' 'vehicle copy default v3' 'vehicle use other' \
              'case new c2' 'case copy default c3' 'case use otherc' \
              'load vehicle saved' 'load case savedc'; do
    i=$((i + 1))
    db="$TMPD/w$i.db"
    run_dmf --db "$db" -c "vehicle new other; case new otherc; save vehicle saved; save case savedc
vehicle use default; case use default; set g 0; run 1; $switch; set stop.ground off; run 1; print t"
    assert_close "$switch: the next run starts afresh (t = 1 s)" "$(printf '%s\n' "$OUT" | tail -1)" 1 1e-12
    assert_eq "$switch: a second run is stored" "$(runs_in "$db")" 2
done

# Using the current vehicle again is no switch: the run goes on.
run_dmf --db "$TMPD/u.db" -c 'set g 0; run 1; vehicle use default; run 1; print t'
assert_close "vehicle use of the current one: the run goes on (t = 2 s)" "$OUT" 2 1e-12
assert_eq "one run stored" "$(runs_in "$TMPD/u.db")" 1

# An edit with `set` of the current vehicle or case (a value that differs
# from the one the run began with) while a run is in progress waits for
# `reset`: `run` and `step` refuse with one line naming what changed;
# `run continue` and `step continue` go on without the edits.  The Jetstar
# after `excite phugoid` is in motion, so m and g change the state.
STATE='t x y z uI vI wI p q r q1 q2 q3 q4'
J="$D/jetstar.dmf"
REFUSED="changed since this run started; \`reset\` starts again with the changes"
run_dmf -q --db "$TMPD/e.db" "$J" -c 'excite phugoid; run 1; set m 20000; set g 9.7; run 1; echo not-reached'
assert_rc "an edit during a run: run refuses, exit status 1" 1
assert_eq "run refuses with one line naming the vehicle, the case and the parameters" "$ERR" \
    "-c:5: run: vehicle 'jetstar' (m) and case 'jetstar-cruise' (g) $REFUSED, \`run continue\` goes on without them"
assert_eq "the script stops there" "$OUT" ""
run_dmf -q --db "$TMPD/e.db" "$J" -c 'excite phugoid; run 1; set g 9.7; step 3'
assert_eq "step refuses the same way" "$ERR" \
    "-c:4: step: case 'jetstar-cruise' (g) $REFUSED, \`step continue\` goes on without them"

run_dmf -q --db "$TMPD/plain.db" "$J" -c "excite phugoid; run 1; run 1; step 10; print $STATE"
plain=$OUT
run_dmf -q --db "$TMPD/c.db" "$J" -c "excite phugoid; run 1; set m 20000; set g 9.7; run continue 1; step continue 10; print $STATE"
assert_rc "run continue, step continue: exit 0" 0
assert_eq "run continue goes on bit for bit as a run that was never edited" "$OUT" "$plain"
assert_eq "the same stored run goes on (one run of 2010 steps)" \
    "$(sqlite3 "$TMPD/c.db" "SELECT count(*) || ' ' || max(steps) FROM runs")" "1 2010"
assert_eq "the note that the edits wait comes once, naming them" "$ERR" \
    "note: vehicle 'jetstar' (m) and case 'jetstar-cruise' (g) changed since this run started: the edits wait for \`reset\` (until then \`run\` and \`step\` refuse; \`run continue\`, \`step continue\` go on without them)"

run_dmf -q --db "$TMPD/r.db" "$J" -c "excite phugoid; run 1; set m 20000; set g 9.7; reset; run 2; print $STATE"
reset_state=$OUT
run_dmf -q "$J" -c "excite phugoid; set m 20000; set g 9.7; run 2; print $STATE"
assert_eq "reset applies the edits: bit for bit a run that began with them" "$reset_state" "$OUT"
assert_no_match "and the edits change the state (the test can tell)" "$reset_state" "^$plain$"
assert_eq "reset: no note, a second stored run" "$ERR$(runs_in "$TMPD/r.db")" "2"

# What is no edit: session settings; a value equal to the current one; a
# value set back; an edit before the first step (the run is rebuilt).
run_dmf -q "$J" -c 'run 1; set store.every 7; set plot.logx on; set store.runs off; set plot.gnuplot gp; run 1; print t'
assert_eq "settings do not stop a run in progress, and need no note" "$OUT|$ERR" "2|"
run_dmf -q "$J" -c 'run 1; set m 17329 kg; set aero linear; set m 3; set g 1; set m 17329; set g 9.81; run 1; print t'
assert_eq "a value equal to the current one, or set back, is no edit" "$OUT|$ERR" "2|"
run_dmf -q "$J" -c "excite phugoid; print t; set m 20000; set g 9.7; run 2; print $STATE"
assert_eq "an edit before the first step applies at once, without a note" "$(printf '%s\n' "$OUT" | tail -1)|$ERR" "$reset_state|"

# Another vehicle or case, rerun and load run: a new run, nothing refused.
run_dmf -q --db "$TMPD/sw.db" "$J" -c 'run 1; set m 3; vehicle new v2; run 1; print t'
assert_eq "an edit then a switch: the next run is new (t = 1 s)" "$OUT|$ERR" "1|"
run_dmf -q --db "$TMPD/rl.db" "$J" -c 'run 1; set m 20000; rerun 1; run 1; print t; set m 17329; load run 1; run 1; print t'
assert_eq "rerun and load run are not refused, and what they run can go on" "$(echo $OUT)|$ERR" "2 run 1 (jetstar-cruise, jetstar) loaded at t = 1 s after 1000 steps 2|"

# Scripts: the refusal stops a script file, a sourced one and standard
# input with exit status 1; the note comes once per run on stderr.
printf 'source %s\nexcite phugoid\nrun 1\nset m 20000\nrun 1\necho not-reached\n' "$TOP/$J" >"$TMPD/edit.dmf"
run_dmf -q "$TMPD/edit.dmf"
assert_eq "a script file: exit status 1, FILE:LINE: the refusal" "$RC|$OUT|$ERR" \
    "1||$TMPD/edit.dmf:5: run: vehicle 'jetstar' (m) $REFUSED, \`run continue\` goes on without them"
run_dmf -q -c "source $TMPD/edit.dmf; echo not-reached"
assert_eq "a sourced script: exit status 1, its FILE:LINE" "$RC|$OUT|$ERR" \
    "1||$TMPD/edit.dmf:5: run: vehicle 'jetstar' (m) $REFUSED, \`run continue\` goes on without them"
STDIN=$(cat "$TMPD/edit.dmf") run_dmf -q
assert_eq "standard input: exit status 1, <stdin>:LINE" "$RC|$OUT|$ERR" \
    "1||<stdin>:5: run: vehicle 'jetstar' (m) $REFUSED, \`run continue\` goes on without them"
NOTE="^note: vehicle 'jetstar' \(m\) changed since this run started: the edits wait for \`reset\`"
for how in file stdin; do
    printf 'source %s\nrun 1\nset m 20000\nprint t\nrun continue 1\nset m 20001\nshow state\nstep continue\nreset\nrun 1\nset m 3\nprint t\n' \
        "$TOP/$J" >"$TMPD/note.dmf"
    if [ $how = file ]; then run_dmf -q "$TMPD/note.dmf"; else STDIN=$(cat "$TMPD/note.dmf") run_dmf -q; fi
    assert_eq "$how: the note comes once per run on stderr (two runs: twice)" \
        "$RC $(printf '%s\n' "$ERR" | grep -Ec "$NOTE") $(printf '%s\n' "$ERR" | grep -c '')" "0 2 2"
done

# SIGTERM and SIGHUP stop a run as Ctrl-C does: state kept and stored,
# marked interrupted; then the program exits with 128 + the signal.
# kill -9 cannot be caught: the run stays with what was stored before
# (here its row, 0 steps), and `rerun` of it is an error, not a 0-step run.
long_run() { # DB: a drone glide of 1e5 s (about 20 s of wall time) in the background
    "$DMF" --db "$1" -q "$D/drone.dmf" -c 'set stop.ground off; set store.every 1000; run 100000' \
        >"$TMPD/long.out" 2>"$TMPD/long.err" &
    PID=$!
    _i=0 # until its run row is there, then a little more
    while [ $_i -lt 100 ] && [ "$(sqlite3 "$1" 'SELECT count(*) FROM runs' 2>/dev/null)" != 1 ]; do
        sleep 0.05; _i=$((_i + 1))
    done
    sleep 0.5
}
for sig in TERM HUP; do
    db="$TMPD/sig$sig.db"
    long_run "$db"
    kill -$sig $PID
    wait $PID
    RC=$?
    case $sig in TERM) code=143 ;; HUP) code=129 ;; esac
    assert_eq "SIG$sig: exit status 128 + the signal ($code)" "$RC" "$code"
    assert_match "SIG$sig: one line saying so" "$(cat "$TMPD/long.err")" \
        "^(terminated \(SIGTERM\)|hung up \(SIGHUP\)) at t = [0-9.e+]+ s after [0-9]+ steps; the run is stored as interrupted; exiting$"
    row=$(sqlite3 "$db" "SELECT status, steps > 0, (SELECT count(*) FROM samples WHERE run = 1) > 0, message FROM runs WHERE id = 1")
    assert_match "SIG$sig: the run is stored, interrupted, with its steps and samples" "$row" \
        "^interrupted\|1\|1\|(terminated \(SIGTERM\)|hung up \(SIGHUP\))$"
    assert_eq "SIG$sig: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"
done
# kill -9 loses at most the last chunk: the run is written every half
# second of wall time while it goes on.
db="$TMPD/kill9.db"
long_run "$db"
sleep 1.5
kill -9 $PID
{ wait $PID; } 2>/dev/null
row=$(sqlite3 "$db" "SELECT steps > 0, wall_time >= 1, (SELECT count(*) FROM samples WHERE run = 1) > 0,
    abs(t_end - (SELECT max(t) FROM samples WHERE run = 1)) <= 0.00065 * 1000 FROM runs WHERE id = 1")
assert_eq "kill -9: the chunks written are kept (steps, >= 1 s of wall time, samples up to t_end)" "$row" "1|1|1|1"
assert_eq "kill -9: integrity ok" "$(sqlite3 "$db" 'PRAGMA integrity_check')" "ok"
run_dmf -q --db "$db" -c 'rerun 1; print t'
assert_close "kill -9: what was stored reruns (to its t_end)" "$OUT" "$(sqlite3 "$db" 'SELECT t_end FROM runs WHERE id = 1')" 1e-9
# A writer killed before its first chunk leaves a row with 0 steps: `rerun`
# of it is an error, not a 0-step run.
sqlite3 "$db" "UPDATE runs SET steps = 0, status = 'running' WHERE id = 1"
run_dmf --db "$db" -c 'rerun 1'
assert_rc "rerun of a run that stopped before its first stored step: an error" 1
assert_match "and says why" "$ERR" "^-c:1: run 1 has no steps to run again \(status interrupted: it stopped before its first step was stored\)$"

# Another session deletes this session's run: its id is never given out
# again, and the next update says the run is gone instead of writing into
# a row that is not its own.
db="$TMPD/gone.db"
( printf 'run 1\n'; sleep 1; sqlite3 "$db" 'DELETE FROM runs'; printf 'run 1\nprint t\n' ) |
    "$DMF" --db "$db" "$D/jetstar.dmf" -i >"$TMPD/gone.out" 2>"$TMPD/gone.err"
assert_close "a run whose row was deleted goes on (t = 2 s)" "$(cat "$TMPD/gone.out")" 2 1e-12
assert_match "and says it is no longer stored" "$(cat "$TMPD/gone.err")" \
    "^warning: run 1 not brought up to date: database .*gone.db: run 1 is no longer there \(deleted by another session\?\): this run is no longer stored$"
# (the sqlite3 shell deletes without foreign keys: the first run's samples stay)
assert_eq "nothing more was written for the deleted run" "$(sqlite3 "$db" "SELECT max(step) FROM samples")" 1000
done_testing
