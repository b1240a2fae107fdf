#!/bin/sh
# Errors: where they are reported (FILE:LINE, nested source, -c:N, <stdin>),
# that the first one stops a script with exit status 1, and one line per
# bad input naming the offending token and what is allowed.
. tests/lib.sh
D=tests/cli/data
NL='
'
TAB=$(printf '\t')

# --- scripts ---------------------------------------------------------------------
run_dmf $D/error_at_4.dmf $D/one.dmf -c 'echo from-c'
assert_rc "error in a script: exit status 1" 1
assert_eq "error in a script: FILE:LINE: message on stderr" "$ERR" \
    "$D/error_at_4.dmf:4: unknown command 'frob' (\`help\` lists the commands)"
assert_eq "error in a script: later lines, scripts and -c do not run" "$OUT" ""
run_dmf -c "source $D/error_at_4.dmf; echo after"
assert_eq "error in a sourced script: its file and line, not the -c line" "$ERR" \
    "$D/error_at_4.dmf:4: unknown command 'frob' (\`help\` lists the commands)"
assert_eq "error in a sourced script: the caller stops too" "$OUT" ""
run_dmf $D/outer.dmf
assert_rc "nested source: exit status 1" 1
assert_eq "nested source: the inner file and line, reported once" "$ERR" \
    "$D/inner_error.dmf:3: m: -5 is out of range; allowed: 0 < value <= 1e+09 kg"
assert_eq "nested source: lines before ran, lines after (inner and outer) did not" "$OUT" "outer-1${NL}inner-1"
run_dmf $D/top.dmf
assert_eq "two levels of source: still the innermost file and line, once" "$ERR" \
    "$D/inner_error.dmf:3: m: -5 is out of range; allowed: 0 < value <= 1e+09 kg"
assert_eq "two levels of source: output up to the error" "$OUT" "top-1${NL}outer-1${NL}inner-1"
run_dmf $D/self.dmf
assert_rc "a script sourcing itself: exit status 1" 1
assert_eq "a script sourcing itself: stops at 16 levels, one line" "$ERR" \
    "$D/self.dmf:1: source: nested too deep at '$D/self.dmf' (at most 16 levels)"
run_dmf nofile.dmf -c 'echo never'
assert_rc "a missing FILE: exit status 1" 1
assert_match "a missing FILE: message naming where it was looked for" "$ERR" \
    "^dymoflaps: cannot open 'nofile.dmf': not in the working directory, nor in .*/share/dymoflaps or .*/data$"
# Not a script: a directory, an endless line, a NUL byte.
mkdir -p "$TMPD/adir"
run_dmf "$TMPD/adir" -c 'echo never'
assert_eq "a directory as a script: an error" "$RC$ERR" "1dymoflaps: '$TMPD/adir' is a directory, not a script"
run_dmf -c "source $TMPD/adir"
assert_eq "source of a directory: an error" "$RC$ERR" "1-c:1: '$TMPD/adir' is a directory, not a script"
run_dmf -c 'source /dev/zero; echo never'
assert_eq "source /dev/zero: stops at the first line, memory bounded" "$RC$ERR$OUT" \
    "1/dev/zero:1: line of more than 1048576 characters (is this a script?)"
printf 'set m 5\000junk\nshow m\n' >"$TMPD/nul.dmf"
run_dmf "$TMPD/nul.dmf"
assert_eq "a NUL byte in a line: an error, not a cut line" "$RC$ERR$OUT" "1$TMPD/nul.dmf:1: the line holds a NUL byte (is this a script?)"
assert_eq "a missing FILE: nothing else runs" "$OUT" ""
run_dmf $D/one.dmf nofile.dmf $D/two.dmf
assert_eq "a missing second FILE: the first ran, the third did not" "$OUT" "one"

# --- -c ------------------------------------------------------------------------------
run_dmf -c 'echo a; echo b; frob; echo c'
assert_rc "-c error: exit status 1" 1
assert_eq "-c error: -c:N: with N the command's place" "$ERR" \
    "-c:3: unknown command 'frob' (\`help\` lists the commands)"
assert_eq "-c error: the commands before ran, those after did not" "$OUT" "a${NL}b"
run_dmf -c "echo a${NL}echo b; frob"
assert_eq "-c error: newlines and ';' both count" "$ERR" \
    "-c:3: unknown command 'frob' (\`help\` lists the commands)"
run_dmf -c 'echo a' -c 'echo b; frob' -c 'echo c'
assert_eq "-c error in a second -c: counted within it; later -c do not run" "$ERR$NL$OUT" \
    "-c:2: unknown command 'frob' (\`help\` lists the commands)${NL}a${NL}b"
STDIN="echo s1${NL}${NL}frob${NL}echo s4${NL}" run_dmf
unset STDIN
assert_rc "stdin error: exit status 1" 1
assert_eq "stdin error: <stdin>:LINE:" "$ERR" "<stdin>:3: unknown command 'frob' (\`help\` lists the commands)"
assert_eq "stdin error: later lines do not run" "$OUT" "s1"

# --- bad inputs: one line each, exit status 1, nothing lost ----------------------
# Each runs in a script after some definitions; the script shows them first
# (so they are in the output before the error) and echoes a marker after.
nbad=0
while IFS="$TAB" read -r how cmd msg; do
    case "$how" in "="|"~") ;; *) continue ;; esac
    nbad=$((nbad + 1))
    f=$TMPD/bad$nbad.dmf
    printf 'vehicle new keep\nset m 42\ncase new keepc\nset dt 0.5\nshow m dt\n%s\necho not-reached\n' "$cmd" >"$f"
    run_dmf "$f"
    name=$(printf '%.50s' "$cmd")
    got=$(printf '%s\n' "$ERR" | sed "s|^$f:6: ||")
    nl=$(printf '%s\n' "$ERR" | grep -c '')
    [ -n "$ERR" ] || nl=0
    if [ "$how" = "=" ]; then [ "$got" = "$msg" ]; else printf '%s\n' "$got" | grep -Eq -- "$msg"; fi
    good=$?
    if [ "$RC" = 1 ] && [ "$nl" = 1 ] && [ $good = 0 ] && [ "$ERR" != "$got" ]; then
        ok "bad input '$name': exit status 1 and one line at FILE:6"
    else
        not_ok "bad input '$name': exit status 1 and one line at FILE:6" "exit status $RC, $nl line(s):" \
            "$ERR" "expected $how $msg"
    fi
    assert_eq "bad input '$name': earlier definitions shown, later lines not run" "$OUT" "m = 42 kg${NL}dt = 0.5 s"
done <$D/bad_inputs.tsv
assert_lt "bad inputs: the table was read (more than 60 rows)" 60 "$nbad"

# Inputs the table cannot hold.
long=$(awk 'BEGIN { for (i = 0; i < 100000; i++) printf "x" }')
printf 'vehicle new keep\nshow m\necho %s\necho not-reached\n' "$long" >"$TMPD/long.dmf"
run_dmf "$TMPD/long.dmf"
assert_rc "a 100 000-character line: exit status 1" 1
assert_eq "a 100 000-character line: one line giving its length and the limit" "$ERR" \
    "$TMPD/long.dmf:3: line of 100005 characters is too long (at most 4096)"
assert_eq "a 100 000-character line: earlier lines ran, later did not" "$OUT" "m = 1 kg"
run_dmf -c "echo $long"
assert_eq "a 100 000-character -c command" "$ERR" "-c:1: line of 100005 characters is too long (at most 4096)"
STDIN="echo $long${NL}echo not-reached${NL}" run_dmf
unset STDIN
assert_eq "a 100 000-character line on stdin" "$ERR$OUT" "<stdin>:1: line of 100005 characters is too long (at most 4096)"
line4096=$(awk 'BEGIN { printf "echo "; for (i = 0; i < 4091; i++) printf "y" }')
run_dmf -c "$line4096"
assert_rc "a line of exactly 4096 characters is accepted" 0
assert_eq "a line of 4096 characters: echoed whole" "$(printf '%s' "$OUT" | wc -c | tr -d ' ')" 4091
words65="echo$(awk 'BEGIN { for (i = 1; i <= 64; i++) printf " w%d", i }')"
run_dmf -c "$words65"
assert_rc "65 words: exit status 1" 1
assert_eq "65 words: too many" "$ERR" "-c:1: too many words (at most 64)"
run_dmf -c "echo$(awk 'BEGIN { for (i = 1; i <= 63; i++) printf " w%d", i }')"
assert_rc "64 words are accepted" 0
name64=$(awk 'BEGIN { for (i = 0; i < 64; i++) printf "v" }')
run_dmf -c "vehicle new keep; vehicle copy keep $name64"
assert_eq "a 64-character vehicle name (copy)" "$ERR" \
    "-c:2: vehicle name 'vvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvv...' must have 1 to 63 characters"
run_dmf -c "vehicle new $(printf 'a\001b')"
assert_rc "a control character in a name: exit status 1" 1
assert_match "a control character in a name: refused" "$ERR" "^-c:1: vehicle name"
run_dmf -c 'source data/jetstar.dmf; excite foo'
assert_eq "excite of an unknown mode lists the vehicle's modes" "$ERR" \
    "-c:2: excite: no mode named 'foo'; this vehicle has: short-period phugoid dutch-roll roll-subsidence spiral"
run_dmf -q -c 'source data/jetstar.dmf; excite phugoid; run 1; compare linear full'
assert_eq "compare linear full" "$ERR" "-c:4: compare linear: takes long or lat"
run_dmf --db "$TMPD/loaded.db" -c "source data/jetstar.dmf; excite phugoid; run 1; load run 1; run 1; compare linear"
assert_rc "compare linear of a loaded run: exit status 1" 1
assert_match "compare linear of a loaded run: says why and what to do" "$ERR" \
    "^-c:6: no recorded run from t = 0 \\(a loaded run's record starts where it was stored\\): \`reset\`, then \`run\`$"
run_dmf -c 'vehicle new a; vehicle use default; vehicle delete a; vehicle use a'
assert_eq "a deleted vehicle is gone" "$ERR" "-c:4: no vehicle named 'a' (\`vehicle list\` shows them)"

# `run` without TIME has the same step limit as `run TIME` (it started 1e17
# steps, and dt 1e-300 reached a float-to-long overflow).
run_dmf --db :memory: -c 'set dt 1e-9; set tend 1e8; run'
assert_eq "run to tend: the step limit applies" "$RC$ERR" \
    "1-c:3: run: tend = 1e+08 s is 1e+17 steps of 1e-09 s: too many (at most 1e+11; a larger dt or a shorter time)"
run_dmf --db :memory: -c 'set dt 1e-300; run'
assert_eq "run with dt 1e-300: refused before any conversion" "$RC$ERR" \
    "1-c:2: run: tend = 10 s is 1e+301 steps of 1e-300 s: too many (at most 1e+11; a larger dt or a shorter time)"
# Standard output that cannot be written is an error (it exited 0).
"$DMF" --db :memory: -c 'print t' >/dev/full 2>"$TMPD/err"; RC=$?
assert_eq "print to a full standard output: exit 1, one line saying so" "$RC$(cat "$TMPD/err")" \
    "1dymoflaps: cannot write the standard output: No space left on device"
# A run too long to keep in memory: the advice fits the setting that rules
# and stays within its range.
run_dmf --db :memory: -q -c 'set store.every 1; set dt 1e-6; run 100'
assert_eq "too many samples with store.every: advise a store.every in range, or store.dt" "$RC$ERR" \
    "1-c:3: 100000000 steps would keep 1e+08 samples in memory, more than the 1e+07 a run may: \`set store.every 20\` or more, or \`set store.every 0\` and a store.dt of 2e-05 s or more"
run_dmf --db :memory: -q -c 'set store.dt 1e-6; set dt 1e-6; run 100'
assert_eq "too many samples with store.dt: advise a store.dt" "$RC$ERR" \
    "1-c:3: 100000000 steps would keep 1e+08 samples in memory, more than the 1e+07 a run may: \`set store.dt 2e-05\` or more (s between samples)"
done_testing
