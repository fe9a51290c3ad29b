#!/usr/bin/env bash
# Checks that every crate shared by `cargo test --workspace`, `cargo test -p dualtrack-sim` and
# the Python module's build (maturin builds the package `dualtrack-python` alone, with
# `pyo3/extension-module`) resolves to the same features.
# Cargo compiles a crate once per feature set: one difference below the repository's crates
# (say `either` without `use_std`) changes the unit of every crate above it, and `.ci/run`
# then builds the Python module on a second copy of almost everything instead of on what the
# Rust tests compiled. The features are lined up in crates/sim/Cargo.toml and
# python/Cargo.toml; this prints what differs and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
resolve() {
    # One line a package and build kind: `name version [features]`.
    cargo tree --locked "$@" -f '{p} [{f}]' --prefix none 2>/dev/null |
        sed 's/ (\*)$//; s/ (proc-macro)//; s/ (\/[^)]*)//' | sort -u
}
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
resolve --workspace >"$tmp/workspace"
resolve -p dualtrack-sim >"$tmp/sim"
# pyo3's own crates differ by `extension-module`: only the Python build compiles them.
resolve -p dualtrack-python --features pyo3/extension-module | grep -v '^pyo3' >"$tmp/python"
status=0
for other in sim python; do
    # Packages (name and version) present in both resolutions, with different feature sets.
    diff=$(join -j1 -t'|' \
        <(sed 's/^\([^ ]* [^ ]*\) /\1|/' "$tmp/workspace" | sort -t'|' -k1,1) \
        <(sed 's/^\([^ ]* [^ ]*\) /\1|/' "$tmp/$other" | sort -t'|' -k1,1) |
        awk -F'|' '$2 != $3 { print "  " $1 ": workspace " $2 ", '"$other"' " $3 }')
    if [ -n "$diff" ]; then
        echo "features differ between cargo test --workspace and the $other build:" >&2
        echo "$diff" >&2
        status=1
    fi
done
exit $status
