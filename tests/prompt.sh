# tests/prompt.sh - driving the interactive prompt in a private tmux
# server (scripts/deps.sh installs tmux): start the binary, type keys, wait
# for prompts, read the screen.  Sourced after tests/lib.sh.
NL='
'
TAB=$(printf '\t')
CR=$(printf '\r')

. tests/tmux.sh # a private tmux server: tmx, screen

# start NAME HOMEDIR [ARGS]: the binary at the repo top in a 200x50 terminal;
# its exit status goes to $TMPD/NAME.rc when it ends.
start() {
    mkdir -p "$2"
    rm -f "$TMPD/$1.rc"
    tmx new-session -d -s "$1" -x 200 -y 50 -c "$TOP" \
        "HOME=$2 DYMOFLAPS_DB=$TMPD/interactive.db $EXTRA_ENV $DMF $3; echo \$? >$TMPD/$1.rc"
    tmx set-option -t "$1" history-limit 20000 >/dev/null
}
# wait_for NAME REGEX: poll the screen for up to 3 s.
wait_for() {
    _i=0
    while [ $_i -lt 30 ]; do
        screen "$1" | grep -Eq -- "$2" && return 0
        sleep 0.1
        _i=$((_i + 1))
    done
    return 1
}
# Lines typed while a command runs are echoed by the terminal, outside
# readline; so each line is typed only once the prompt is back.
prompts() { screen "$1" | grep -c '^dymoflaps> '; }
# ready NAME N: wait (up to 3 s) for more than N prompts, the last one empty.
ready() {
    _i=0
    while [ $_i -lt 100 ]; do
        _scr=$(screen "$1")
        _n=$(printf '%s\n' "$_scr" | grep -c '^dymoflaps> ')
        _last=$(printf '%s\n' "$_scr" | grep -v '^ *$' | tail -1)
        if [ "$_n" -gt "$2" ]; then case "$_last" in "dymoflaps>"|"dymoflaps> ") return 0 ;; esac; fi
        tmx has-session -t "$1" 2>/dev/null || return 1
        sleep 0.03
        _i=$((_i + 1))
    done
    return 1
}
# send NAME TEXT: type TEXT and Enter, and wait for the next prompt.
send() { _n=$(prompts "$1"); tmx send-keys -t "$1" -l -- "$2$CR"; ready "$1" "$_n"; }
keys() { _s=$1; shift; tmx send-keys -t "$_s" "$@"; }
# enter NAME: Enter after keys, and wait for the next prompt.
enter() { _n=$(prompts "$1"); keys "$1" Enter; ready "$1" "$_n"; }
# seg_begin NAME / seg_end NAME: what was typed in between lands in SEG (the
# whole screen part, prompts included) and AT (the output only).
seq_no=0
seg_begin() { seq_no=$((seq_no + 1)); _mark=@m$seq_no; send "$1" "echo $_mark"; }
seg_end() {
    send "$1" "echo $_mark/"
    if wait_for "$1" "^$_mark/\$"; then
        SEG=$(screen "$1" | awk -v a="$_mark" -v b="$_mark/" '$0 == b { exit } on { print } $0 == a { on = 1 }')
        AT=$(printf '%s\n' "$SEG" | grep -v '^dymoflaps> ' | grep -v '^$')
        return 0
    fi
    SEG="(timed out; screen:)$NL$(screen "$1" | tail -15)"
    AT=$SEG
    return 1
}
# at NAME COMMAND...: type the commands; their output in AT.
at() { _s=$1; shift; seg_begin "$_s"; for _c in "$@"; do send "$_s" "$_c"; done; seg_end "$_s"; }
# ended NAME: the program has left (its tmux session closed) within 3 s.
ended() {
    _i=0
    while [ $_i -lt 30 ]; do
        tmx has-session -t "$1" 2>/dev/null || return 0
        sleep 0.1
        _i=$((_i + 1))
    done
    return 1
}
assert_alive() {
    if tmx has-session -t "$1" 2>/dev/null; then ok "$2"
    else not_ok "$2" "the session ended with status $(cat "$TMPD/$1.rc" 2>/dev/null)"; fi
}
# completed NAME TYPED EXPECTED: type, Tab, wait for the completed line, clear it.
completed() {
    keys "$1" -l "$2"; keys "$1" Tab
    if wait_for "$1" "^dymoflaps> $3\$"; then ok "Tab completes '$2' -> '$3'"
    else not_ok "Tab completes '$2' -> '$3'" "$(screen "$1" | grep '^dymoflaps> ' | tail -1)"; fi
    keys "$1" C-u
    at "$1"
}
