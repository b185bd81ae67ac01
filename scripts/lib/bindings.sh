#!/usr/bin/env bash
# Builds the core's libraries for other languages (docs/python.md): `bindings.sh node
# [PROFILE]` binds the wasm build of node/ into node/pkg (wasm-bindgen --target nodejs);
# `bindings.sh python VENV` makes a throwaway virtual environment at VENV and installs
# ./python into it with its test tools, from PyPI, as a user would (`pip install ./python`).
# Both build in the `python` profile (Cargo.toml): release optimisation without the
# bundle's fat LTO. scripts/test builds the Node package in the `dev` profile instead,
# which reuses what the wasm32 tests compiled (20 s instead of 3 min 26 s from nothing):
# the same bits, as the fixtures' hashes show, the test as fast.
source "$(dirname "$0")/toolchain.sh"
cd "$REPO_ROOT"

case "${1:-}" in
  node)
    ensure_wasm_target
    ensure_wasm_bindgen
    profile="${2:-python}"
    cargo build -p swarmcontrol-node --profile "$profile" --target wasm32-unknown-unknown
    # Cargo's dev profile writes to debug/.
    dir="$profile"
    [ "$profile" = dev ] && dir=debug
    rm -rf node/pkg
    wasm-bindgen --target nodejs --no-typescript --out-dir node/pkg \
      "${CARGO_TARGET_DIR:-$REPO_ROOT/target}/wasm32-unknown-unknown/$dir/swarmcontrol_node.wasm"
    ;;
  python)
    venv="${2:?usage: bindings.sh python VENV}"
    rm -rf "$venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip
    "$venv/bin/pip" install -q "./python[all]" pytest
    ;;
  *)
    echo "usage: scripts/lib/bindings.sh node [PROFILE] | python VENV" >&2
    exit 2
    ;;
esac
