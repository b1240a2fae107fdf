# tests/lib.sh - helpers for command-line tests that run the real binary.
# Each test file sources this, calls the assertions, and ends with `done_testing`.
# Output is TAP-like: "ok - NAME" or "not ok - NAME" plus "#" detail lines;
# tests/run_all.sh counts them.
DMF=${DMF:-${BUILD:-build}/dymoflaps}
case "$DMF" in /*) ;; *) DMF="$(pwd)/$DMF" ;; esac
TOP=$(pwd)
# The schema version this build writes (include/dmf/store.h), for the migration tests.
SCHEMA_VERSION=$(sed -n 's/^#define DMF_SCHEMA_VERSION \([0-9]*\).*/\1/p' include/dmf/store.h)
TMPD=$(mktemp -d)
trap 'rm -rf "$TMPD"' EXIT
DYMOFLAPS_DB=${DYMOFLAPS_DB:-$TMPD/test.db}; export DYMOFLAPS_DB  # runs are stored here
HOME=$TMPD; export HOME           # no history file of the user's is touched
_failed=0

ok() { echo "ok - $1"; }
not_ok() { echo "not ok - $1"; shift; for l in "$@"; do echo "#   $l"; done; _failed=1; }

# run_dmf ARGS...: runs the binary; sets OUT, ERR, RC.  Standard input is
# empty unless STDIN is set.
run_dmf() {
    if [ -n "${STDIN+x}" ]; then
        printf '%s' "$STDIN" | "$DMF" "$@" >"$TMPD/out" 2>"$TMPD/err"
    else
        "$DMF" "$@" </dev/null >"$TMPD/out" 2>"$TMPD/err"
    fi
    RC=$?
    OUT=$(cat "$TMPD/out")
    ERR=$(cat "$TMPD/err")
}

# assert_rc NAME EXPECTED
assert_rc() { [ "$RC" = "$2" ] && ok "$1" || not_ok "$1" "exit status $RC, expected $2" "stderr: $ERR"; }

# assert_match NAME TEXT REGEX (extended regex, grep -E)
assert_match() {
    if printf '%s\n' "$2" | grep -Eq -- "$3"; then ok "$1"
    else not_ok "$1" "no line matches /$3/ in:" "$(printf '%s' "$2" | head -c 600)"; fi
}
assert_no_match() {
    if printf '%s\n' "$2" | grep -Eq -- "$3"; then not_ok "$1" "unexpected /$3/ in:" "$(printf '%s' "$2" | head -c 600)"
    else ok "$1"; fi
}

# assert_lines NAME TEXT N: exactly N lines
assert_lines() {
    n=$(printf '%s\n' "$2" | grep -c '')
    [ -z "$2" ] && n=0
    [ "$n" = "$3" ] && ok "$1" || not_ok "$1" "$n lines, expected $3:" "$2"
}

# assert_close NAME VALUE EXPECTED TOL: |VALUE - EXPECTED| <= TOL
assert_close() {
    if awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a == a + 0 && d <= t) }'
    then ok "$1"; else not_ok "$1" "value '$2', expected $3 +- $4"; fi
}

# assert_rel NAME VALUE EXPECTED RELTOL: |VALUE/EXPECTED - 1| <= RELTOL
assert_rel() {
    if awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; exit !(d <= t) }'
    then ok "$1"; else not_ok "$1" "value '$2', expected $3 within $4 relative"; fi
}

# assert_lt NAME VALUE LIMIT
assert_lt() {
    if awk -v a="$2" -v b="$3" 'BEGIN { exit !(a + 0 < b + 0 && a == a + 0) }'
    then ok "$1"; else not_ok "$1" "value '$2' is not below $3"; fi
}

# field N TEXT: the N-th whitespace-separated field of the first line
field() { printf '%s\n' "$2" | awk -v n="$1" 'NR == 1 { print $n }'; }

done_testing() { exit $_failed; }

# assert_eq NAME ACTUAL EXPECTED: the two strings are identical
assert_eq() {
    if [ "$2" = "$3" ]; then ok "$1"
    else not_ok "$1" "got:      $(printf '%s' "$2" | head -c 600)" "expected: $(printf '%s' "$3" | head -c 600)"; fi
}
