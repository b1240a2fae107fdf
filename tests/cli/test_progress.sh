#!/bin/sh
# Progress on the terminal and Ctrl-C, under tmux (tests/tmux.sh): watched
# lines never share a line with the progress bar; a long set-up of the aero
# model (64 x 64 panels: two 4096 x 4096 matrices built and LU-factored)
# shows its progress and Ctrl-C cancels it, at the prompt (the prompt comes
# back, the session and its stored runs are kept) and in a script (it
# stops with one line and exit status 130; SIGTERM: 143).
# Each wait is for something visible (a line on the screen, the memory of
# the set-up), not a fixed time: a loaded machine only makes it slower.
. tests/lib.sh
BIG='set aero uvlm; set wing.nx 64; set wing.ny 64'
CR=$(printf '\r')
. tests/tmux.sh

# start NAME: the binary at the repo top in a 150x50 terminal.
start() {
    tmx new-session -d -s "$1" -x 150 -y 50 -c "$TOP" \
        "HOME=$TMPD DYMOFLAPS_DB=$TMPD/$1.db $DMF; sleep 600"
    tmx set-option -t "$1" history-limit 20000 >/dev/null
}
# wait_for NAME REGEX [SECONDS]: poll the screen (default: up to 120 s).
wait_for() {
    _i=0
    while [ $_i -lt $((${3:-120} * 10)) ]; do
        screen "$1" | grep -Eq -- "$2" && return 0
        sleep 0.1
        _i=$((_i + 1))
    done
    return 1
}
type_line() { tmx send-keys -t "$1" -l -- "$2$CR"; }
# ask NAME MARK COMMAND: type COMMAND, then `echo MARK`, and wait for MARK.
ask() { type_line "$1" "$3; echo $2"; wait_for "$1" "^$2\$"; }

# --- watched lines and the progress bar ----------------------------------------------
# 1e7 option-1 steps (about 20 s, more on a loaded machine): the bar comes
# after a second; a watched line every 1e5 steps.
start w
wait_for w '^dymoflaps> $' 30
type_line w "source jetstar.dmf; set store.dt 100; watch t every 100000; run 1e5"
if wait_for w '\] +[0-9]+%  t = [0-9.e+]+ s  eta [0-9]+ s$'; then ok "a long run shows its bar"
else not_ok "a long run shows its bar" "$(screen w | tail -5)"; fi
# Two more watched lines once the bar is there: they came while it was drawn.
watched() { screen w | grep -c '[0-9]$'; }
n0=$(watched)
_i=0; while [ $_i -lt 600 ] && [ "$(watched)" -lt $((n0 + 2)) ]; do sleep 0.1; _i=$((_i + 1)); done
tmx send-keys -t w C-c
wait_for w 'interrupted at t = ' 60
assert_match "watched lines came" "$(screen w | grep -Ec '^ *[0-9.e+]+$')" '^([3-9]|[1-9][0-9]+)$'
# Sharing, the bar would stay in front of a watched line: "[###  ] 3%  t = 3e+04 s  eta 20 s40000".
assert_no_match "no watched line shares a line with the bar, none is left after the run" "$(screen w)" '%  t = '

# Slow steps (40 x 60 panels: some 15 ms each) show the bar a second
# into the run too, long before step 1024 (t = 0.666 s at dt = 0.00065 s).
# (32 x 40 panels became fast enough to reach t = 0.65 s in that second.)
start u
wait_for u '^dymoflaps> $' 30
type_line u "source drone.dmf; set aero uvlm; set wing.nx 40; set wing.ny 60; run 10"
wait_for u '\] +[0-9]+%  t = [0-9.e+-]+ s  eta [0-9]+ s$'
t_bar=$(screen u | sed -n 's/.*%  t = \([0-9.e+-]*\) s  eta.*/\1/p' | tail -1)
tmx send-keys -t u C-c
assert_close "slow steps: the bar comes a second into the run, with its ETA (t = ${t_bar:-none} s)" \
    "${t_bar:-1}" 0.3 0.35

# --- Ctrl-C during a long set-up, at the prompt ---------------------------------------
start a
wait_for a '^dymoflaps> $' 30
ask a @stored "source drone.dmf; run 0.01"
type_line a "$BIG; reset" # the run in progress goes, and the new one is set up
if wait_for a '^aero model set-up: [^%]+ +[0-9]+%  \(Ctrl-C cancels\)'; then
    ok "a set-up longer than a second shows its progress on the terminal"
else
    not_ok "a set-up longer than a second shows its progress on the terminal" "$(screen a | tail -5)"
fi
tmx send-keys -t a C-c
if wait_for a '^error: interrupted by the user during the set-up of aero uvlm$' 60; then
    ok "Ctrl-C cancels the set-up, in one line"
else
    not_ok "Ctrl-C cancels the set-up, in one line" "$(screen a | tail -5)"
fi
assert_no_match "the set-up's line is gone" "$(screen a)" 'aero model set-up: '
ask a @after "show wing.nx; runs"
assert_match "the session goes on: its settings are kept" "$(screen a)" '^wing\.nx = 64$'
assert_match "the session goes on: the stored run is kept" "$(screen a)" '^ *1[[:space:]]+drone-glide[[:space:]].*complete'
ask a @small "set wing.nx 4; set wing.ny 4; step; print t"
assert_close "and a set-up that follows works" "$(screen a | grep -B1 '^@small$' | head -1)" 0.00065 1e-12

# --- SIGINT and SIGTERM during a long set-up, in a script -----------------------------
# The sign of the set-up: its matrices are in memory (256 MB).
set_up_started() {
    _i=0
    while [ $_i -lt 1200 ]; do
        _rss=$(awk '/^VmRSS/ { print $2 }' "/proc/$1/status" 2>/dev/null)
        [ -n "$_rss" ] && [ "$_rss" -gt 200000 ] && return 0
        kill -0 "$1" 2>/dev/null || return 1
        sleep 0.1
        _i=$((_i + 1))
    done
    return 1
}
printf 'source drone.dmf\n%s\nstep\nprint t\n' "$(echo "$BIG" | tr ';' '\n' | sed 's/^ //')" > "$TMPD/big.dmf"
for sig in INT TERM; do
    "$DMF" -q --db :memory: "$TMPD/big.dmf" >"$TMPD/out" 2>"$TMPD/err" &
    pid=$!
    if set_up_started $pid; then kill -$sig $pid; fi
    wait $pid
    RC=$?
    ERR=$(cat "$TMPD/err")
    case $sig in
    INT)
        assert_eq "SIGINT during a script's set-up: exit status 130" "$RC" 130
        assert_eq "SIGINT during a script's set-up: one line naming where, the script stops" \
            "$ERR|$(cat "$TMPD/out")" "$TMPD/big.dmf:5: interrupted by the user during the set-up of aero uvlm|" ;;
    TERM)
        assert_eq "SIGTERM during a script's set-up: exit status 143" "$RC" 143
        assert_eq "SIGTERM during a script's set-up: one line, exiting" "$ERR" \
            "terminated (SIGTERM) during the set-up of aero uvlm; exiting" ;;
    esac
done

# Ctrl-C during a script's run: the run stops with its state kept and stored,
# and so does the script (it went on to its next line before).
printf 'source drone.dmf\nset store.dt 100\nset stop.ground off\necho started\nrun 100000\necho not-reached\n' > "$TMPD/long.dmf"
"$DMF" -q --db "$TMPD/long.db" "$TMPD/long.dmf" >"$TMPD/out" 2>"$TMPD/err" &
pid=$!
# (stdout to a file is buffered: the run's row in the database says it began)
_i=0; while [ $_i -lt 600 ] && [ "$(sqlite3 "$TMPD/long.db" "SELECT count(*) FROM runs WHERE status = 'running'" 2>/dev/null)" != 1 ]; do sleep 0.1; _i=$((_i + 1)); done
kill -INT $pid
wait $pid
RC=$?
assert_eq "SIGINT during a script's run: exit status 130, the lines after it not run" "$RC|$(cat "$TMPD/out")" "130|started"
assert_match "SIGINT during a script's run: one line naming where" "$(cat "$TMPD/err")" \
    "^$TMPD/long.dmf:5: interrupted at t = [0-9.e+]+ s after [0-9]+ steps \(Ctrl-C\); the state is kept, the script stops$"
assert_eq "SIGINT during a script's run: the run is stored as interrupted" \
    "$(sqlite3 "$TMPD/long.db" 'SELECT status FROM runs')" "interrupted"

done_testing
