# tests/tmux.sh - for prompt tests under tmux, after tests/lib.sh: a private
# tmux server (nothing of the user's is touched, and it goes at exit), tmx
# to drive it and screen NAME for what a session shows.  Without tmux the
# test fails once and ends (scripts/deps.sh installs it).
if ! command -v tmux >/dev/null 2>&1; then
    not_ok "tmux is installed (scripts/deps.sh installs it; \`make deps\`)" "tmux not found in PATH=$PATH"
    done_testing
fi
unset TMUX
TMUX_SOCKET=dmf-test-$$
tmx() { tmux -L "$TMUX_SOCKET" "$@"; }
trap 'tmx kill-server >/dev/null 2>&1; rm -rf "$TMPD"' EXIT
screen() { tmx capture-pane -p -J -t "$1" -S -20000 2>/dev/null; }
