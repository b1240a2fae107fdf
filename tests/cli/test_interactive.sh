#!/bin/sh
# The interactive prompt, driven in tmux (scripts/deps.sh installs it):
# banner and prompt, tab completion, history across sessions, errors that
# keep the session and its definitions, Ctrl-C during a run and at the
# prompt, Ctrl-D, quit, -i and -q.
. tests/lib.sh
D=tests/cli/data
. tests/prompt.sh
EVERY=$("$DMF" -c 'help parameters' | awk '$1 ~ /^(record|store)\.every$/ { print $1; exit }')

# --- banner, prompt, completion --------------------------------------------------
start a "$TMPD/ha"
if wait_for a '^dymoflaps> $'; then ok "the prompt appears"; else not_ok "the prompt appears" "$(screen a)"; fi
assert_match "the banner names the program, its version and Tab" "$(screen a | head -1)" \
    "^dymoflaps [0-9]+\.[0-9]+\.[0-9]+: .*\`help\` lists the commands, Tab completes\.$"

seg_begin a; keys a -l 'veh'; keys a Tab; keys a -l 'list'; enter a; seg_end a
assert_match "Tab completes a command: veh -> vehicle" "$SEG" "^dymoflaps> vehicle list$"
assert_eq "Tab completes a command: it then runs" "$AT" "* default"
at a 'vehicle new comp1'
seg_begin a; keys a -l 'vehicle li'; keys a Tab; enter a; seg_end a
assert_match "Tab completes a sub-command: vehicle li -> list" "$SEG" "^dymoflaps> vehicle list $"
assert_eq "Tab completes a sub-command: it then runs" "$AT" "  default${NL}* comp1"
seg_begin a; keys a -l 'vehicle use def'; keys a Tab; enter a; seg_end a
assert_match "Tab completes a vehicle name" "$SEG" "^dymoflaps> vehicle use default $"
seg_begin a; keys a -l 'set init.u'; keys a Tab; keys a -l '7'; enter a; send a 'show init.uI'; seg_end a
assert_match "Tab completes a parameter: init.u -> init.uI" "$SEG" "^dymoflaps> set init.uI 7$"
assert_eq "Tab completes a parameter: it was set" "$AT" "init.uI = 7 m/s"
seg_begin a; keys a -l 'set stepper r'; keys a Tab; enter a; send a 'show stepper'; seg_end a
assert_match "Tab completes a choice: set stepper r -> rk4" "$SEG" "^dymoflaps> set stepper rk4 $"
assert_eq "Tab completes a choice: it was set" "$AT" "stepper = rk4"
seg_begin a; keys a -l 'set Zw a'; keys a Tab; enter a; send a 'show Zw'; seg_end a
assert_match "Tab completes auto for a dimensional derivative" "$SEG" "^dymoflaps> set Zw auto $"
seg_begin a; keys a -l 'print alp'; keys a Tab; enter a; seg_end a
assert_match "Tab completes a variable: print alp -> alpha" "$SEG" "^dymoflaps> print alpha $"
assert_match "Tab completes a variable: it prints" "$AT" "^-?[0-9]"
seg_begin a; keys a -l 'watch t ev'; keys a Tab; keys a -l '5'; enter a; seg_end a
assert_match "Tab completes watch's every" "$SEG" "^dymoflaps> watch t every 5$"
at a 'watch off'
completed a 'show deriv' 'show derivatives '
completed a 'help param' 'help parameters '
completed a 'help wat' 'help watch '
completed a 'case u' 'case use '
completed a 'modes f' 'modes full '
completed a 'compare li' 'compare linear '
completed a 'print vB alp' 'print vB alpha '
completed a 'set aero l' 'set aero linear '
# A model's own parameters, choice and output complete like the core's
# (the constant-force model: one file and one registry row).
completed a 'set aero co' 'set aero constant '
completed a 'set constant.Fz' 'set constant.Fz '
completed a 'print Fco' 'print Fconst '
seg_begin a; keys a -l 'modes l'; keys a Tab; keys a Tab; keys a C-u; seg_end a
assert_match "Tab Tab lists the choices: modes l -> lat long" "$AT" "^lat +long *$"
seg_begin a; keys a -l 'set init.'; keys a Tab; keys a Tab; keys a C-u; seg_end a
assert_match "Tab Tab lists the matching parameters" "$AT" "init\.theta .*init\.uI"
seg_begin a; keys a -l 'source data/jets'; keys a Tab; enter a; send a 'vehicle list'; seg_end a
assert_match "Tab completes a file name for source" "$SEG" "^dymoflaps> source data/jetstar\.dmf $"
assert_eq "Tab-completed source ran" "$AT" "  default${NL}  comp1${NL}* jetstar"
seg_begin a; keys a -l 'excite phu'; keys a Tab; enter a; send a 'print t'; seg_end a
assert_match "Tab completes a mode name: phu -> phugoid" "$SEG" "^dymoflaps> excite phugoid $"
assert_eq "Tab-completed excite ran" "$AT" "0"

# --- errors at the prompt --------------------------------------------------------
at a 'vehicle new keep' 'set m 42' 'set m abc' 'frob' 'show m'
assert_eq "an error prints 'error: ...' and the session goes on" "$AT" \
    "error: m: 'abc' is not a number; allowed: 0 < value <= 1e+09 kg${NL}error: unknown command 'frob' (\`help\` lists the commands)${NL}m = 42 kg"
at a "source $D/inner_error.dmf" 'show m'
assert_eq "an error in a script sourced at the prompt names FILE:LINE; the prompt goes on" "$AT" \
    "inner-1${NL}$D/inner_error.dmf:3: m: -5 is out of range; allowed: 0 < value <= 1e+09 kg${NL}m = 42 kg"
at a 'set store.runs off' 'set aero none' 'set dt 0.1' 'step 2' 'set m 3' 'step 1' 'step continue 1' 'print t'
assert_eq "an edit during a run: step refuses with one error line, step continue goes on as it was" "$AT" \
    "error: step: vehicle 'keep' (m) changed since this run started; \`reset\` starts again with the changes, \`step continue\` goes on without them${NL}0.30000000000000004"
seg_begin a; keys a -l 'step cont'; keys a Tab; enter a; send a 'print t'; seg_end a
assert_match "Tab completes step cont -> step continue" "$SEG" "^dymoflaps> step continue $"
assert_eq "Tab-completed step continue ran" "$AT" "0.40000000000000002"
seg_begin a; keys a -l 'run '; keys a Tab; keys a Tab; keys a C-u; seg_end a
assert_match "Tab Tab after run lists continue, show and until" "$AT" "^continue +show +until *$"
assert_alive a "the session is still there"
send a 'quit'
if ended a; then ok "quit leaves the prompt"; else not_ok "quit leaves the prompt" "$(screen a | tail -5)"; fi
assert_eq "quit: exit status 0" "$(cat "$TMPD/a.rc" 2>/dev/null)" 0

# --- every bad input at the prompt: one error line each, nothing lost ---------------
start b "$TMPD/hb"
wait_for b '^dymoflaps> $'
at b 'vehicle new keep' 'set m 42' 'case new keepc' 'set dt 0.5' 'set init.z 3' 'show m dt'
assert_eq "bad inputs: the definitions are in place" "$AT" "m = 42 kg${NL}dt = 0.5 s"
nbad=0
send b "echo @b0"
while IFS="$TAB" read -r how cmd msg; do
    case "$how" in "="|"~") ;; *) continue ;; esac
    case "$cmd" in compare*) continue ;; esac # its message depends on earlier runs
    nbad=$((nbad + 1))
    send b "$cmd"
    # Keep the selection, so that a name accepted by mistake shows up once,
    # not in every later line; these print nothing when all is well.
    case "$cmd" in vehicle*|case*) send b "vehicle use keep"; send b "case use keepc" ;; esac
    send b "echo @b$nbad"
done <$D/bad_inputs.tsv
if wait_for b "^@b$nbad\$"; then ok "bad inputs: all $nbad typed"; else not_ok "bad inputs: all $nbad typed" "$(screen b | tail -5)"; fi
SCREEN=$(screen b)
k=0
while IFS="$TAB" read -r how cmd msg; do
    case "$how" in "="|"~") ;; *) continue ;; esac
    case "$cmd" in compare*) continue ;; esac
    k=$((k + 1))
    got=$(printf '%s\n' "$SCREEN" | awk -v a="@b$((k - 1))" -v b="@b$k" \
        '$0 == b { exit } on && !/^dymoflaps> / && $0 != "" { print } $0 == a { on = 1 }')
    name=$(printf '%.50s' "$cmd")
    if [ "$how" = "=" ]; then
        assert_eq "at the prompt, bad input '$name': one error line" "$got" "error: $msg"
    else
        assert_match "at the prompt, bad input '$name': one error line" "$got" \
            "^error: ($(printf '%s' "$msg" | sed 's/^\^//; s/|\^/|/g'))"
        assert_lines "at the prompt, bad input '$name': only one line" "$got" 1
    fi
done <$D/bad_inputs.tsv
awk 'BEGIN { printf "echo "; for (i = 0; i < 100000; i++) printf "y" }' >"$TMPD/long"
tmx load-buffer -b long "$TMPD/long"
seg_begin b; tmx paste-buffer -b long -t b; enter b; seg_end b
assert_eq "at the prompt, a 100 000-character line: one error line" "$AT" \
    "error: line of 100005 characters is too long (at most 4096)"
at b 'vehicle list' 'case list' 'show m dt init.z'
assert_eq "after every bad input: vehicles, cases and parameters are intact" "$AT" \
    "  default${NL}* keep${NL}  default${NL}* keepc${NL}m = 42 kg${NL}dt = 0.5 s${NL}init.z = 3 m"
# (tmux shows a tab as blanks)
at b 'set store.runs off' 'print t z' 'step 1' 'print t z'
assert_eq "after every bad input: the run had not moved, and steps" "$(printf '%s\n' "$AT" | awk '{ $1 = $1; print }')" \
    "0 3${NL}0.5 3"
assert_alive b "after every bad input the session is still there"

# --- divergence: stops with a message, the state stays finite ------------------------
at b 'source data/jetstar.dmf' 'set stop.ground off' 'set init.q 1' 'set dt 1' 'reset' 'run 100'
assert_match "divergence at the prompt: error with time, step and advice" "$AT" \
    "^error: diverged at t = [0-9.e+]+ s \(step [0-9]+\): the state became (unbounded|non-finite); try a smaller time step \(dt = 1 s\), or see .modes. for an unstable vehicle$"
tdiv=$(printf '%s\n' "$AT" | sed -n 's/.*diverged at t = \([0-9.e+]*\) s.*/\1/p')
at b 'print t x z uI wI q theta vT'
assert_close "after divergence: t is the last good step, one dt before" "$(field 1 "$AT")" "$(awk -v t="$tdiv" 'BEGIN { print t - 1 }')" 1e-9
assert_eq "after divergence: every printed value is finite" \
    "$(printf '%s\n' "$AT" | awk '{ n = 0; for (i = 1; i <= NF; i++) if ($i == $i + 0 && $i !~ /nan|inf/) n++; print n }')" 8
at b 'run 1'
assert_eq "after divergence: run asks for reset" "$AT" "error: this run diverged at t = $(awk -v t="$tdiv" 'BEGIN { printf "%.6g", t - 1 }') s; \`reset\` to start again"
at b 'reset' 'print t'
assert_eq "after divergence: reset starts again" "$AT" "0"

# --- Ctrl-C: during a long run, at the prompt ---------------------------------------
at b 'source data/drone.dmf' "set $EVERY 0" 'set stop.ground off' 'reset'
tmx send-keys -t b -l -- "run 100000$CR" # no wait: it takes 20 s unless stopped
if wait_for b '\[#* *\] +[0-9]+%  t = [0-9.e+]+ s  eta [0-9]+ s'; then
    ok "a long run shows a progress bar"
else
    not_ok "a long run shows a progress bar" "$(screen b | tail -5)"
fi
keys b C-c
if wait_for b '^(\^C)?interrupted at t = [0-9.e+]+ s after [0-9]+ steps; the state is kept *$'; then
    ok "Ctrl-C during run: 'interrupted at t = ...'"
else
    not_ok "Ctrl-C during run: 'interrupted at t = ...'" "$(screen b | tail -5)"
fi
ready b 0
tint=$(screen b | sed -n 's/.*interrupted at t = \([0-9.e+]*\) s after.*/\1/p' | tail -1)
at b 'print t'
assert_lt "Ctrl-C during run: print t shows a time > 0" 0 "$AT"
assert_close "Ctrl-C during run: the time kept is the one reported" "$AT" "${tint:-0}" "$(awk -v t="${tint:-0}" 'BEGIN { print t * 1e-5 }')"
tkept=$AT
at b 'step 1' 'print t'
assert_close "Ctrl-C during run: the run goes on from there" "$AT" "$(awk -v t="$tkept" 'BEGIN { printf "%.17g", t + 0.00065 }')" 1e-6
_n=$(prompts b); keys b C-c; ready b "$_n"
at b 'echo alive-1'
assert_eq "Ctrl-C at an empty prompt does not quit" "$AT" "alive-1"
seg_begin b; keys b -l 'frob'; wait_for b '^dymoflaps> frob$'; _n=$(prompts b); keys b C-c; ready b "$_n"; send b 'echo alive-2'; seg_end b
assert_eq "Ctrl-C drops the line being typed" "$AT" "alive-2"
assert_alive b "after Ctrl-C the session is still there"
keys b C-d
if ended b; then ok "Ctrl-D at an empty prompt quits"; else not_ok "Ctrl-D at an empty prompt quits" "$(screen b | tail -5)"; fi
assert_eq "Ctrl-D: exit status 0" "$(cat "$TMPD/b.rc" 2>/dev/null)" 0

# --- -q, -i, exit --------------------------------------------------------------------
start c "$TMPD/hc" "-q -c 'vehicle new pre; set m 9' -i"
wait_for c '^dymoflaps> $'
assert_no_match "-q: no banner" "$(screen c)" "^dymoflaps [0-9]"
at c 'vehicle list' 'show m'
assert_eq "-i: the prompt comes after -c, with its definitions" "$AT" "  default${NL}* pre${NL}m = 9 kg"
send c 'exit'
if ended c; then ok "exit leaves the prompt"; else not_ok "exit leaves the prompt" "$(screen c | tail -5)"; fi
assert_eq "exit: exit status 0" "$(cat "$TMPD/c.rc" 2>/dev/null)" 0

# --- history ---------------------------------------------------------------------
# A fresh HOME: the history file must be created.
start h1 "$TMPD/h1"
wait_for h1 '^dymoflaps> $'
at h1 'echo hist-fresh'
send h1 'quit'
ended h1
if [ -f "$TMPD/h1/.dymoflaps_history" ]; then ok "history: \$HOME/.dymoflaps_history is created in a fresh HOME"
else not_ok "history: \$HOME/.dymoflaps_history is created in a fresh HOME" "no file after a session; ls: $(ls -A "$TMPD/h1")"; fi
assert_match "history: the fresh file holds the commands" "$(cat "$TMPD/h1/.dymoflaps_history" 2>/dev/null)" "^echo hist-fresh$"

# An existing history file: lines persist to the next session.
mkdir -p "$TMPD/h2"
: >"$TMPD/h2/.dymoflaps_history"
start h2 "$TMPD/h2"
wait_for h2 '^dymoflaps> $'
at h2 'echo hist-one' 'echo hist-two'
keys h2 C-d
ended h2
assert_eq "history: the lines are appended to the file" "$(cat "$TMPD/h2/.dymoflaps_history")" \
    "echo @m$((seq_no))${NL}echo hist-one${NL}echo hist-two${NL}echo @m$((seq_no))/"
start h2b "$TMPD/h2"
wait_for h2b '^dymoflaps> $'
# The file ends with: echo hist-one, echo hist-two, echo @mN/.
keys h2b Up Up
if wait_for h2b '^dymoflaps> echo hist-two$'; then ok "history: Up in the next session brings back the last session's lines"
else not_ok "history: Up in the next session brings back the last session's lines" "$(screen h2b | tail -3)"; fi
keys h2b Up
wait_for h2b '^dymoflaps> echo hist-one$'
enter h2b
if wait_for h2b '^hist-one$'; then ok "history: a recalled line runs"; else not_ok "history: a recalled line runs" "$(screen h2b | tail -3)"; fi
send h2b 'quit'
ended h2b

# DYMOFLAPS_HISTORY names the file instead.
mkdir -p "$TMPD/h3"
: >"$TMPD/h3/custom"
EXTRA_ENV="DYMOFLAPS_HISTORY=$TMPD/h3/custom"
start h3 "$TMPD/h3"
EXTRA_ENV=
wait_for h3 '^dymoflaps> $'
at h3 'echo hist-env'
send h3 'quit'
ended h3
assert_match "DYMOFLAPS_HISTORY: the lines go to that file" "$(cat "$TMPD/h3/custom")" "^echo hist-env$"
if [ -e "$TMPD/h3/.dymoflaps_history" ]; then not_ok "DYMOFLAPS_HISTORY: no \$HOME/.dymoflaps_history" "it exists"
else ok "DYMOFLAPS_HISTORY: no \$HOME/.dymoflaps_history"; fi

# --- ';' and pasted blocks --------------------------------------------------------
start p "$TMPD/hp"
wait_for p '^dymoflaps> $'
at p 'set m 7; show m;  show dt # a comment; show c'
assert_eq "';' separates commands at the prompt (a comment ends the line)" "$AT" "m = 7 kg${NL}dt = 0.001 s"
at p 'echo "a;b"; frob; show m'
assert_eq "';' inside quotes is text; the first error stops the rest of the line" "$AT" \
    "a;b${NL}error: unknown command 'frob' (\`help\` lists the commands)"
# A block of lines pasted at once (bracketed paste, as a terminal sends it).
printf 'set m 8\nshow m\nfrob\nshow dt\n' >"$TMPD/block"
tmx load-buffer -b block "$TMPD/block"
seg_begin p; tmx paste-buffer -p -b block -t p; enter p; seg_end p
assert_eq "a pasted block runs line by line; the first error stops it, naming its line" \
    "$(printf '%s\n' "$AT" | grep -v '^set m 8$\|^show m$\|^frob$\|^show dt$')" \
    "m = 8 kg${NL}error: line 3 of the pasted block: unknown command 'frob' (\`help\` lists the commands) (the lines after it were not run)"
send p 'quit'
ended p
assert_eq "a pasted block: each line that ran goes into the history, one entry each" \
    "$(grep -A3 '^set m 8$' "$TMPD/hp/.dymoflaps_history")" "set m 8${NL}show m${NL}frob${NL}echo @m$seq_no/"

done_testing
