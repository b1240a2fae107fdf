#!/bin/sh
# Install dymoflaps' build and test dependencies from Debian 12 packages.
# Idempotent and quiet when everything is there already.  slurm-wlm and munge:
# tests/cli/test_slurm.sh starts a private Slurm cluster of them (as root).
set -e
PACKAGES="make gcc libc6-dev libreadline-dev liblapack-dev liblapacke-dev libblas-dev \
libcmocka-dev libgsl-dev libsqlite3-dev sqlite3 libudunits2-dev gnuplot-nox groff-base tmux \
slurm-wlm munge"
missing=""
for p in $PACKAGES; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' ||
        missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "deps.sh: installing:$missing" >&2
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
