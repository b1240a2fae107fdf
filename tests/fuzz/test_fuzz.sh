#!/bin/sh
# A short round of the fuzzer (tests/fuzz/fuzz.py, `make fuzz`): generated
# command scripts against the sanitizer build, which this test builds
# (`make san-bin`: build-san/, a few seconds when it is up to date) unless
# the test already runs under it (`make sanitize`).  Also checks that the
# fuzzer tells a crash, a sanitizer report and a hang from a clean exit,
# with stand-in programs that answer the table queries with the real one.
# FUZZ_SEED picks the scripts (default: check); FUZZ_N how many (500).
. tests/lib.sh
SEED=${FUZZ_SEED:-check}
N=${FUZZ_N:-500}

case "$DMF" in
    */build-san/dymoflaps) SAN=$DMF ;;
    *)
        if make --no-print-directory -s san-bin >"$TMPD/make.log" 2>&1; then
            SAN=$TOP/build-san/dymoflaps
        else
            SAN=$DMF
            echo "# the sanitizer build failed; fuzzing $DMF instead:"
            sed 's/^/#   /' "$TMPD/make.log" | tail -5
        fi ;;
esac
[ -x "$SAN" ] && ok "the program to fuzz: ${SAN#"$TOP"/}" || not_ok "no program to fuzz: $SAN"

# --- the fuzzer finds what it should --------------------------------------------
# fake KIND BODY: a program that answers the table queries with the real one
# and runs BODY for anything else.
fake() {
    cat >"$TMPD/$1" <<EOF
#!/bin/sh
case "\$*" in *--man-table*|*"help parameters"*|*"help variables"*) exec "$DMF" "\$@" ;; esac
$2
EOF
    chmod +x "$TMPD/$1"
}
fake clean 'exit 1'
fake segv 'kill -SEGV $$'
fake asan 'echo "==1==ERROR: AddressSanitizer: heap-buffer-overflow" >&2; exit 86'
fake hang 'exec /bin/sleep 30'
for k in clean segv asan hang; do
    out=$(python3 tests/fuzz/fuzz.py "$TMPD/$k" -n 3 --seed "$SEED" --timeout 1 \
        --failures "$TMPD/fail-$k" 2>&1)
    eval "rc_$k=\$?"
    eval "out_$k=\$out"
done
assert_match "fuzz: a clean exit 1 is no failure" "$out_clean" \
    '^fuzz: 3 executions, 0 failures \(sanitizer reports: 0, hangs: 0\)$'
assert_eq "fuzz: exit status 0 without failures" "$rc_clean" 0
assert_match "fuzz: a crash is a failure" "$out_segv" \
    '^fuzz: 3 executions, 3 failures \(sanitizer reports: 0, hangs: 0\)'
assert_match "fuzz: a crash is named by its exit status" "$out_segv" 'script 0 of seed .*: exit 139'
assert_eq "fuzz: exit status 1 with failures" "$rc_segv" 1
assert_match "fuzz: a sanitizer report is a failure" "$out_asan" \
    '^fuzz: 3 executions, 3 failures \(sanitizer reports: 3, hangs: 0\)'
assert_match "fuzz: a hang is a failure" "$out_hang" \
    '^fuzz: 3 executions, 3 failures \(sanitizer reports: 0, hangs: 3\)'
if [ -s "$TMPD/fail-asan/$SEED-0/script.dmf" ] && grep -q 'AddressSanitizer' "$TMPD/fail-asan/$SEED-0/stderr.txt" &&
    grep -q -- "--seed $SEED --only 0" "$TMPD/fail-asan/$SEED-0/how.txt"; then
    ok "fuzz: a failing script is kept with its stderr and how to make it again"
else
    not_ok "fuzz: a failing script is kept with its stderr and how to make it again" \
        "$(ls -R "$TMPD/fail-asan" 2>&1 | head)"
fi
a=$(python3 tests/fuzz/fuzz.py "$DMF" --seed "$SEED" --only 7 --print)
b=$(python3 tests/fuzz/fuzz.py "$DMF" --seed "$SEED" -n 8 --print | sed -n '/^# script 7 /,$p')
assert_eq "fuzz: script 7 of a seed is the same alone and in a round" "$a" "$b"
assert_match "fuzz: the scripts use the program's own tables" \
    "$(python3 tests/fuzz/fuzz.py "$DMF" --seed "$SEED" -n 200 --print)" '^set (uvlm|flap|wing)\.'

# --- a short round ----------------------------------------------------------------
start=$(date +%s)
# One at a time: `make -j2 check` runs another test beside this one, and
# some of those measure wall time.
out=$(python3 tests/fuzz/fuzz.py "$SAN" -n "$N" --seed "$SEED" --jobs 1 --failures "$TMPD/failures" 2>&1)
rc=$?
if [ "$rc" = 0 ]; then
    ok "fuzz: $N scripts of seed $SEED, no failure ($(($(date +%s) - start)) s)"
else
    not_ok "fuzz: $N scripts of seed $SEED" "$(printf '%s' "$out" | tail -20)" \
        "$(for f in "$TMPD"/failures/*/; do echo "== $f"; cat "$f/how.txt" "$f/script.dmf"; head -20 "$f/stderr.txt"; done 2>/dev/null | head -80)"
fi
assert_match "fuzz: the summary line" "$out" \
    "^fuzz: $N executions, [0-9]+ failures \(sanitizer reports: [0-9]+, hangs: [0-9]+\)"
done_testing
