#!/bin/sh
# The EXAMPLES of dymoflaps(1) must work as printed.  Every line of an .EX
# block in that section that starts with "$ " is run with sh from a scratch
# directory that has the source tree's data/ and scripts/ and dymoflaps on
# PATH; the "dymoflaps> " lines of a block are one prompt session, fed to
# dymoflaps on standard input.  Each must exit 0 and print nothing on
# standard error but warnings.  Runs that the examples store go to a
# throw-away database unless an example names its own.
. tests/lib.sh
DYMOFLAPS_DB=:memory:; export DYMOFLAPS_DB

PAGE=man/dymoflaps.1.in
mkdir -p "$TMPD/work/bin"
ln -s "$DMF" "$TMPD/work/bin/dymoflaps"
ln -s "$TOP/data" "$TMPD/work/data"
ln -s "$TOP/scripts" "$TMPD/work/scripts"

# Examples as "$ command" and "> line" (prompt) lines, roff escapes undone;
# a blank line ends each block.
awk '/^\.SH EXAMPLES/ { on = 1; next } /^\.SH / { on = 0 }
     on && /^\.EX/ { ex = 1; next } on && /^\.EE/ { ex = 0; print ""; next }
     on && ex { print }' "$PAGE" |
    sed -e 's/\\-/-/g' -e "s/\\\\(aq/'/g" -e 's/\\(dq/"/g' -e 's/\\e/\\/g' >"$TMPD/examples"

n_shell=$(grep -c '^\$ ' "$TMPD/examples")
n_prompt=$(grep -c '^dymoflaps> ' "$TMPD/examples")
assert_lt "the EXAMPLES section has shell examples ($n_shell)" 4 "$n_shell"
assert_lt "the EXAMPLES section has a prompt session ($n_prompt lines)" 2 "$n_prompt"

run_example() { # NAME: runs $TMPD/cmd (a shell script) in the scratch directory
    (cd "$TMPD/work" && PATH="$TMPD/work/bin:$PATH" sh "$TMPD/cmd") >"$TMPD/out" 2>"$TMPD/err" </dev/null
    RC=$?
    OUT=$(cat "$TMPD/out"); ERR=$(cat "$TMPD/err")
    assert_rc "example runs: $1" 0
    bad=$(grep -v '^warning: \|^stored run [0-9]*: ' "$TMPD/err")
    [ -z "$bad" ] && ok "example prints no error: $1" || not_ok "example prints no error: $1" "$bad"
}

session=""
while IFS= read -r line; do
    case "$line" in
    '$ '*)
        cmd=${line#'$ '}
        printf '%s\n' "$cmd" >"$TMPD/cmd"
        run_example "$(printf '%s' "$cmd" | tr -d '\\' | cut -c1-70)"
        case "$cmd" in
        *'compare linear'*) assert_match "... prints the compare table" "$OUT" '^  long +du ' ;;
        *'modes lat'*) assert_match "... prints the lateral modes" "$OUT" '^dutch-roll ' ;;
        *'print t x z'*) assert_match "... prints one line of numbers" "$OUT" '^[0-9.e+-]+	' ;;
        'cat phugoid.txt') assert_match "... the text plot has a frame" "$OUT" '\+-----' ;;
        sqlite3*) assert_match "... the query finds the runs" "$OUT" '^1\|' ;;
        *'modes full'*) assert_match "... prints the full model's modes" "$OUT" '^spiral ' ;;
        esac
        ;;
    'dymoflaps> '*) session="$session${line#'dymoflaps> '}
" ;;
    '')
        if [ -n "$session" ]; then
            printf '%s' "$session" >"$TMPD/session"
            printf 'dymoflaps <"%s"\n' "$TMPD/session" >"$TMPD/cmd"
            run_example "a prompt session of $(printf '%s' "$session" | grep -c '') lines"
            assert_match "... the session's compare linear prints eps_u" "$OUT" '^  long +du '
            session=""
        fi
        ;;
    esac
done <"$TMPD/examples"
[ -s "$TMPD/work/phugoid.png" ] && ok "the plot example wrote phugoid.png" || not_ok "the plot example wrote phugoid.png"
done_testing
