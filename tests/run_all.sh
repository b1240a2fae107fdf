#!/bin/sh
# Run tests and end with one line "N passed, N failed" (", N skipped" when a
# test said "ok - ... # SKIP why": it could not run here, e.g. not as root).
#
#   tests/run_all.sh [TEST...]             each TEST in turn (default: every test), then the sum
#   tests/run_all.sh --one TEST LOG        one TEST; its output to LOG, one progress line
#   tests/run_all.sh --summary LOGDIR TEST...
#                                          the failures and the sum of LOGDIR/TEST.log
#
# `make check` runs `--one` for every test as its own make target (so that
# `make -j2 check` runs them in parallel), then `--summary`.  A TEST is
#   a unit test        a cmocka binary, $BUILD/tests/test_* (TAP: "ok N - name")
#   a shell test       tests/cli/*.sh, tests/validation/*.sh, tests/store/*.sh,
#                      tests/plot/*.sh, tests/fuzz/*.sh, scripts/check-layers.sh (TAP: "ok - name";
#                      tests/lib.sh), each with a temporary directory of its own
#   man/dymoflaps.1    groff lint and the generated tables being up to date
# A test that exits nonzero without a failing line counts as one failure.
cd "$(dirname "$0")/.." || exit 1
BUILD=${BUILD:-build}
export BUILD
# `make -j2 check` runs two tests at a time: OpenMP threads that spin while
# they wait for each other would take the other test's core.  Waiting
# passively changes no result (the kernel's sums have a fixed order).
OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
export OMP_WAIT_POLICY

is_unit() { case "$1" in *.sh | man/*) return 1 ;; *) return 0 ;; esac; }

# The man page: silent under groff's warnings, and its tables match the program's.
check_man() {
    w=$(groff -man -ww -z "$1" 2>&1)
    if [ -z "$w" ]; then echo "ok - groff: no warnings"; else echo "not ok - groff warnings:"; echo "$w" | head; fi
    if scripts/genman.sh "$BUILD/dymoflaps" man/dymoflaps.1.in | cmp -s - "$1"; then
        echo "ok - $1 is up to date"
    else
        echo "not ok - $1 is stale: run make man"
    fi
}

# counts LOG TEST: sets p, f and s, the passed, failed and skipped lines of
# TEST's log (plus one failure for a nonzero exit without a failing line, or
# no log).
counts() {
    s=0
    if [ ! -f "$1" ]; then p=0; f=1; rc=none; return; fi
    if is_unit "$2"; then ok='^ok '; nok='^not ok '; else ok='^ok - '; nok='^not ok - '; fi
    s=$(grep "$ok" "$1" | grep -c '# SKIP')
    p=$(($(grep -c "$ok" "$1") - s))
    f=$(grep -c "$nok" "$1")
    rc=$(sed -n 's/^# run_all: exit \([0-9]*\).*/\1/p' "$1")
    [ "${rc:-1}" -ne 0 ] && [ "$f" -eq 0 ] && f=1
}

run_one() { # TEST LOG
    mkdir -p "$(dirname "$2")"
    start=$(date +%s)
    case "$1" in
        man/*) check_man "$1" ;;
        *.sh) sh "$1" ;;
        *) CMOCKA_MESSAGE_OUTPUT=TAP "$1" ;;
    esac >"$2" 2>&1 </dev/null
    echo "# run_all: exit $?, $(($(date +%s) - start)) s" >>"$2"
    counts "$2" "$1"
    case "$1" in man/*) kind=man ;; *.sh) kind=cli ;; *) kind=unit ;; esac
    printf '%-5s %s: %s passed, %s failed%s\n' "$kind" "$1" "$p" "$f" "$(skipped "$s")"
}

skipped() { [ "$1" -gt 0 ] && echo ", $1 skipped"; }

summary() { # LOGDIR TEST...
    dir=$1
    shift
    pass=0 fail=0 skip=0 failed_names=""
    for t in "$@"; do
        log="$dir/$t.log"
        counts "$log" "$t"
        pass=$((pass + p))
        fail=$((fail + f))
        skip=$((skip + s))
        [ "$f" -gt 0 ] || continue
        failed_names="$failed_names $t"
        echo "--- $t (exit $rc):"
        if [ "$rc" = none ]; then echo "not ok - $t: no log (did not run)"; continue; fi
        if is_unit "$t"; then grep -v "$ok" "$log"; else grep "$nok"'\|^#' "$log"; fi |
            grep -v '^# run_all: ' | head -40
        [ "$rc" -ne 0 ] && ! grep -q "$nok" "$log" && echo "not ok - $t exited $rc" &&
            grep -v '^# run_all: ' "$log" | tail -20
    done
    [ -n "$failed_names" ] && echo "failing:$failed_names"
    echo "$pass passed, $fail failed$(skipped "$skip")"
    [ "$fail" -eq 0 ]
}

case "$1" in
    --one) run_one "$2" "$3"; exit 0 ;;
    --summary) shift; summary "$@"; exit ;;
esac

[ $# -gt 0 ] || set -- $(ls "$BUILD"/tests/test_* | grep -v '\.d$') tests/cli/*.sh tests/validation/*.sh \
    tests/store/*.sh tests/plot/*.sh tests/fuzz/*.sh scripts/check-layers.sh man/dymoflaps.1
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
for t in "$@"; do [ -e "$t" ] && run_one "$t" "$logs/$t.log"; done
summary "$logs" "$@"
