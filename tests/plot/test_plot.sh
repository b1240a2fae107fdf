# tests/plot/test_plot.sh - plots through the real binary and the real gnuplot.
. tests/lib.sh
command -v gnuplot >/dev/null || { not_ok "gnuplot installed (scripts/deps.sh installs gnuplot-nox)"; done_testing; }
cd "$TMPD" || exit 1
J="$TOP/data/jetstar.dmf"
unset DISPLAY
# This test's gnuplot processes: they inherit HOME=$TMPD (tests/lib.sh), so
# tests running at the same time (make -j2 check) do not count.
npids() {
    n=0
    for p in $(pgrep -x gnuplot); do
        tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "HOME=$TMPD" && n=$((n + 1))
    done
    echo $n
}
before=$(npids)

# PNG: signature and the requested size.
run_dmf --db "$TMPD/p.db" "$J" -c 'excite phugoid 0.01; set store.every 10; run 100; set plot.width 640; set plot.height 480; plot uB, wB to a.png'
assert_rc "plot to a.png" 0
sig=$(od -An -tx1 -N8 a.png | tr -d ' \n')
assert_match "PNG signature" "$sig" "^89504e470d0a1a0a$"
w=$(od -An -tu1 -j16 -N4 a.png | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
h=$(od -An -tu1 -j20 -N4 a.png | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
assert_close "PNG width is plot.width" "$w" 640 0
assert_close "PNG height is plot.height" "$h" 480 0

# SVG: one plot group per series, titled with variable and case.
run_dmf --db "$TMPD/p.db" "$J" -c 'excite phugoid 0.01; run 50; plot uB,wB,theta to b.svg'
n=$(grep -c '<g id="gnuplot_plot_[0-9]*"' b.svg)
assert_close "SVG: one group per plotted series" "$n" 3 0
assert_match "SVG: series titled with variable and case" "$(cat b.svg)" ">wB, jetstar-cruise<"
assert_match "SVG: y label carries units" "$(cat b.svg)" "uB \[m/s\], wB \[m/s\], theta \[deg\]"

# The dumb terminal: text with the axis label and the curve.
run_dmf --db "$TMPD/p.db" "$J" -c 'excite phugoid 0.01; run 100; set plot.term dumb; plot uB'
assert_rc "dumb plot" 0
assert_match "dumb: x label with unit" "$OUT" "t \[s\]"
assert_match "dumb: legend" "$OUT" "uB, jetstar-cruise"
assert_match "dumb: the curve is drawn" "$OUT" '\*\*\*'
run_dmf --db "$TMPD/p.db" "$J" -c 'run 1; plot uB to c.txt'
assert_match "to .txt: a text plot in the file" "$(cat c.txt)" "t \[s\]"

# Two stored runs overlaid: both named in the legend.
run_dmf --db "$TMPD/o.db" "$J" -c 'excite phugoid 0.01; run 100; case copy jetstar-cruise other; excite short-period 0.01; run 100; plot CZI run 1 run 2 to o.svg'
assert_rc "overlay of stored runs" 0
assert_match "overlay: run 1 in the legend" "$(cat o.svg)" ">CZI, run 1 \(jetstar-cruise, dt = 0.001 s\)<"
assert_match "overlay: run 2 in the legend" "$(cat o.svg)" ">CZI, run 2 \(other, dt = 0.001 s\)<"

# Trajectory with equal axes; vs; log axes; replot; script.
run_dmf --db "$TMPD/p.db" "$TOP/data/drone.dmf" -c 'set store.every 100; run 60; plot traj to t.svg; plot wB vs uB to v.svg; replot'
assert_match "traj: inertial x-z labels" "$(cat t.svg)" "x \[m\] \(inertial\)"
assert_match "vs: x axis is the named variable" "$(cat v.svg)" "uB \[m/s\]"
run_dmf --db "$TMPD/p.db" "$J" -c 'run 10; plot vT script s.gp'
assert_rc "plot script" 0
assert_match "script: standalone, with its data" "$(cat s.gp)" '^\$d0 << EOD$'
( gnuplot -e 'set terminal dumb' s.gp > s.out 2>&1 ) && ok "the written script runs in gnuplot alone" || not_ok "the written script runs in gnuplot alone" "$(cat s.out)"
run_dmf --db "$TMPD/p.db" "$J" -c 'run 10; set plot.logx on; set plot.logy on; plot vT vs t to log.svg'
assert_rc "log axes" 0

# Errors: one line, no gnuplot left behind, no file left behind.
run_dmf --db "$TMPD/p.db" "$J" -c 'run 1; plot nosuch'
assert_match "unknown variable: one line" "$ERR" "^-c:2: plot: unknown variable 'nosuch' \(\`help variables\` lists them\)$"
run_dmf --db "$TMPD/p.db" -c 'plot uB'
assert_match "empty run: a clear error" "$ERR" "^-c:1: plot: the current run has no recorded samples"
run_dmf --db "$TMPD/p.db" -c 'plot uB run 999'
assert_match "run not in the database" "$ERR" "has no run 999"
run_dmf --db "$TMPD/p.db" "$J" -c 'run 1; plot uB to x.jpg'
assert_match "unknown extension" "$ERR" "must end in .png, .svg, .pdf or .txt"
run_dmf --db "$TMPD/p.db" "$J" -c 'run 10; set plot.logy on; plot uB to neg.png'
assert_match "gnuplot's own message is shown" "$ERR" "^-c:3: gnuplot: line [0-9]+: all points y value undefined!$"
[ ! -e neg.png ] && ok "no empty file left behind" || not_ok "no empty file left behind"
run_dmf --db "$TMPD/p.db" "$J" -c 'run 1; set plot.gnuplot /no/such/gnuplot; plot uB; set plot.gnuplot gnuplot; plot uB to later.png'
assert_match "missing gnuplot: install hint" "$ERR" "gnuplot not found as '/no/such/gnuplot': install it \(apt-get install gnuplot-nox\) or \`set plot.gnuplot PATH\`"
assert_rc "missing gnuplot: a script stops" 1
# at_prompt NAME PREFIX COMMANDS KEYS...: a session at the prompt under tmux
# (PREFIX before the binary: variables, timeout; COMMANDS its -c), the keys
# typed, then `echo done-here`; sets screen to what it showed.
at_prompt() {
    sock="$TMPD/$1.sock"; prefix=$2; commands=$3; shift 3
    tmux -S "$sock" new-session -d -x 150 -y 40 "cd '$TMPD' && $prefix '$DMF' --db '$TMPD/p.db' -q '$J' -i -c '$commands'; sleep 5"
    tmux -S "$sock" send-keys "$@" 'echo done-here' Enter
    i=0; while [ $i -lt 100 ] && ! tmux -S "$sock" capture-pane -p | grep -q '^done-here'; do sleep 0.1; i=$((i + 1)); done
    screen=$(tmux -S "$sock" capture-pane -p)
    tmux -S "$sock" send-keys 'quit' Enter
    tmux -S "$sock" kill-server 2>/dev/null
}
# At the prompt the session goes on, and a later plot works once gnuplot is there.
if command -v tmux >/dev/null; then
    at_prompt tmux "" "run 1" 'set plot.gnuplot /no/such/gnuplot' Enter 'plot uB to first.png' Enter \
        'set plot.gnuplot gnuplot' Enter 'plot uB to later.png' Enter
    assert_match "prompt: missing gnuplot is one error line" "$screen" "^error: gnuplot not found as '/no/such/gnuplot'"
    [ -f later.png ] && [ ! -e first.png ] && ok "a later plot works once gnuplot is there" || not_ok "a later plot works once gnuplot is there" "$screen"
else
    not_ok "tmux installed (scripts/deps.sh)"
fi
# A "gnuplot" that dies at once, and one that prints garbage errors.
printf '#!/bin/sh\nexit 3\n' > dies.sh && chmod +x dies.sh
run_dmf -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot $TMPD/dies.sh; plot uB to d.png"
assert_match "gnuplot crashing: one line saying so" "$ERR" "^-c:3: (gnuplot exited unexpectedly; the next plot starts it again|gnuplot is not running .*)$"
assert_lines "gnuplot crashing: exactly one line" "$ERR" 1
# gnuplot killed between two plots: the next plot starts a new one.
if command -v tmux >/dev/null; then
    sock="$TMPD/tmux2.sock"
    tmux -S "$sock" new-session -d -x 150 -y 40 "cd '$TMPD' && '$DMF' --db '$TMPD/p.db' -q '$J' -i -c 'run 1'; sleep 5"
    tmux -S "$sock" send-keys 'plot uB to k1.png' Enter 'echo one-done' Enter
    i=0; while [ $i -lt 50 ] && ! tmux -S "$sock" capture-pane -p | grep -q '^one-done'; do sleep 0.1; i=$((i + 1)); done
    # This session's dymoflaps: the child of the pane's shell (other tests
    # may run dymoflaps at the same time).
    dpid=$(pgrep -P "$(tmux -S "$sock" display-message -p '#{pane_pid}')" -x dymoflaps)
    gpid=$(pgrep -P "$dpid" -x gnuplot)
    [ -n "$gpid" ] && kill -9 "$gpid"
    tmux -S "$sock" send-keys 'plot uB to k2.png' Enter 'echo two-done' Enter
    i=0; while [ $i -lt 50 ] && ! tmux -S "$sock" capture-pane -p | grep -q '^two-done'; do sleep 0.1; i=$((i + 1)); done
    screen=$(tmux -S "$sock" capture-pane -p)
    tmux -S "$sock" send-keys 'quit' Enter
    tmux -S "$sock" kill-server 2>/dev/null
    [ -n "$gpid" ] && ok "the session's gnuplot was found and killed" || not_ok "the session's gnuplot was found and killed" "$screen"
    [ -f k2.png ] && ok "after gnuplot died, the next plot works" || not_ok "after gnuplot died, the next plot works" "$screen"
fi
run_dmf --db "$TMPD/p.db" "$J" -c 'run 1; set plot.term qt; plot uB'
assert_match "a terminal gnuplot lacks: gnuplot's message" "$ERR" "gnuplot: line 0: unknown or ambiguous terminal type"
# Live plot on the dumb terminal: redrawn while running, throttled.
run_dmf --db "$TMPD/p.db" "$TOP/data/drone.dmf" -c 'set store.every 10; set plot.term dumb; plot live uB every 1000; run 20'
assert_rc "plot live" 0
frames=$(printf '%s\n' "$OUT" | grep -c 't \[s\]')
assert_lt "live: at least the final frame, and throttled (fewer than 10 frames in a short run)" "$frames" 10
assert_match "live: drawn" "$OUT" "uB, drone-glide"
# A misbehaving gnuplot must never hang a plot.  bounded: run_dmf under
# `timeout 15` (the old reader spun for 60 s, the old writer forever); SECS
# is how long it took, CPU the user and system time it used.
printf '#!/bin/sh\nexec timeout 15 "%s" "$@"\n' "$DMF" > "$TMPD/bounded" && chmod +x "$TMPD/bounded"
cpu_total() { times > "$TMPD/times"; awk 'NR == 2 { gsub(/[ms]/, " "); print $1 * 60 + $2 + $3 * 60 + $4 }' "$TMPD/times"; }
bounded() {
    dmf=$DMF; DMF=$TMPD/bounded
    t0=$(date +%s.%N); c0=$(cpu_total)
    run_dmf "$@"
    SECS=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
    CPU=$(awk -v a="$c0" -v b="$(cpu_total)" 'BEGIN { print b - a }')
    DMF=$dmf
}
# A missing directory: said at once, naming the file and why.
bounded -q --db "$TMPD/p.db" "$J" -c 'run 1; plot z to nodir/f.png'
assert_eq "to a missing directory: one line naming the file and why" "$ERR" \
    "-c:2: plot: cannot open 'nodir/f.png': No such file or directory"
assert_lt "to a missing directory: at once" "$SECS" 3
# gnuplot itself failing to open the file (here: it runs elsewhere) writes
# the PNG, NUL bytes and all, to its standard output before the sync mark.
mkdir sub elsewhere
printf '#!/bin/sh\ncd "%s/elsewhere" && exec gnuplot\n' "$TMPD" > away.sh && chmod +x away.sh
bounded -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot $TMPD/away.sh; plot z to sub/f.png"
assert_eq "gnuplot cannot open the file: its message, with why" "$ERR" \
    "-c:3: gnuplot: line 0: cannot open file; output not changed (No such file or directory)"
assert_lt "gnuplot cannot open the file: binary output does not hide the sync mark" "$SECS" 3
# A gnuplot whose stdout stays open but silent, and whose stderr has more
# after its mark (the second mark, late): the reader waits for the deadline
# asleep in poll, not spinning on the finished channel (a spinning process
# is always runnable: state R).
cat > mute.sh <<'EOS'
#!/bin/sh
exec 3>&1
sed -u 's/^set print "-"$/pause 0.3\n&/' | gnuplot 1>&2
EOS
chmod +x mute.sh
export DYMOFLAPS_PLOT_TIMEOUT=2
"$DMF" -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot $TMPD/mute.sh; plot z to m.svg" </dev/null >/dev/null 2>mute.err &
mpid=$!
# From its gnuplot's start and past the pause: the plot's wait.
i=0; while [ $i -lt 100 ] && ! pgrep -P $mpid >/dev/null; do sleep 0.05; i=$((i + 1)); done
sleep 0.4
running=0
for i in 1 2 3 4 5 6 7 8 9 10; do
    [ "$(awk '{ print $3 }' "/proc/$mpid/stat" 2>/dev/null)" = R ] && running=$((running + 1))
    sleep 0.1
done
i=0; while [ $i -lt 100 ] && kill -0 $mpid 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
kill $mpid 2>/dev/null
wait $mpid
assert_lt "silent stdout: no busy wait (samples running, of 10)" "$running" 3
assert_eq "silent stdout: the deadline's message" "$(cat mute.err)" \
    "-c:3: gnuplot did not answer within 2 s; stopped it: the next plot starts a fresh one"
# A gnuplot that does not read: the data (400 KB) overflow the pipe; the
# write times out too, the stuck process is stopped.
printf '#!/bin/sh\necho $$ > "%s/deaf.pid"\nexec sleep 30\n' "$TMPD" > deaf.sh && chmod +x deaf.sh
bounded -q --db "$TMPD/p.db" "$J" -c "run 100; set plot.gnuplot $TMPD/deaf.sh; plot uB,wB,theta to deaf.png"
assert_eq "gnuplot not reading: one line, at the deadline" "$ERR" \
    "-c:3: gnuplot did not read the plot within 2 s; stopped it: the next plot starts a fresh one"
assert_lt "gnuplot not reading: the write timed out" "$SECS" 6
kill -0 "$(cat deaf.pid)" 2>/dev/null && not_ok "the stuck gnuplot was stopped" || ok "the stuck gnuplot was stopped"
[ ! -e deaf.png ] && ok "gnuplot not reading: no empty file left behind" || not_ok "gnuplot not reading: no empty file left behind"
if command -v tmux >/dev/null; then
    at_prompt tmux3 "DYMOFLAPS_PLOT_TIMEOUT=2 timeout --foreground 30" "run 100" "set plot.gnuplot $TMPD/deaf.sh" Enter \
        'plot uB,wB,theta to deaf.png' Enter 'set plot.gnuplot gnuplot' Enter 'plot uB to fresh.png' Enter
    assert_match "prompt: gnuplot not reading is one error line" "$screen" "^error: gnuplot did not read the plot within 2 s"
    [ -f fresh.png ] && ok "after a stuck gnuplot the next plot starts a fresh one" || not_ok "after a stuck gnuplot the next plot starts a fresh one" "$screen"
fi
unset DYMOFLAPS_PLOT_TIMEOUT
# plot.gnuplot that is no program: say what it is.
bounded -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot $TMPD/sub; plot uB to d.png"
assert_eq "plot.gnuplot a directory: said so" "$ERR" "-c:3: plot.gnuplot '$TMPD/sub' is a directory, not a program"
printf 'set terminal dumb\n' > notexec.sh
bounded -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot $TMPD/notexec.sh; plot uB to d.png"
assert_eq "plot.gnuplot not executable: said so" "$ERR" \
    "-c:3: plot.gnuplot '$TMPD/notexec.sh' is not executable (chmod +x, or another PATH)"
bounded -q --db "$TMPD/p.db" "$J" -c "run 1; set plot.gnuplot nosuch-gnuplot; plot uB to d.png"
assert_match "plot.gnuplot not on PATH: said so" "$ERR" "^-c:3: gnuplot not found as 'nosuch-gnuplot' on PATH: install it"
# A display but a gnuplot without window terminals (gnuplot-nox): text on
# our standard output, and a note once.
if gnuplot -e 'exit status ((strstrt(GPVAL_TERMINALS, " qt ") || strstrt(GPVAL_TERMINALS, " wxt ") || strstrt(GPVAL_TERMINALS, " x11 ")) ? 1 : 0)' 2>/dev/null; then
    export DISPLAY=:99
    bounded --db "$TMPD/p.db" "$J" -c 'excite phugoid 0.01; run 100; plot uB; plot wB'
    unset DISPLAY
    assert_match "DISPLAY, no window terminal: the plot as text" "$OUT" '\*\*\*'
    assert_match "DISPLAY, no window terminal: both plots" "$OUT" "wB, jetstar-cruise"
    n=$(printf '%s\n' "$ERR" | grep -c "^note: DISPLAY is set but this gnuplot has no window terminal")
    assert_close "DISPLAY, no window terminal: said once" "$n" 1 0
else
    ok "# skip: this gnuplot has a window terminal"
fi
# The thesis figures: nine PNG files.
mkdir figs && ( cd figs && "$DMF" -q "$TOP/scripts/thesis-figures.dmf" >/dev/null 2>"$TMPD/figs.err" ); rc=$?
assert_close "thesis-figures.dmf runs" "$rc" 0 0
n=0
for k in 1 2 3 4 5 6 7 8 9; do
    [ "$(od -An -tx1 -N4 "figs/fig3_$k.png" 2>/dev/null | tr -d ' \n')" = 89504e47 ] && n=$((n + 1))
done
assert_close "thesis-figures.dmf writes figures 3.1-3.9 as PNG" "$n" 9 0
i=0; while [ $i -lt 30 ] && [ "$(npids)" != "$before" ]; do sleep 0.1; i=$((i + 1)); done
after=$(npids)
assert_close "no gnuplot process left behind" "$after" "$before" 0
done_testing
