#!/usr/bin/env bash
# The Python package's figures (bench/python_env.py; docs/performance.md, "The core from
# Python"): installs ./python into a throwaway venv (scripts/lib/bindings.sh) and runs it.
source "$(dirname "$0")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"
venv="$(mktemp -d)/venv"
trap 'rm -rf "$(dirname "$venv")"' EXIT
scripts/lib/bindings.sh python "$venv"
"$venv/bin/python" bench/python_env.py "$@"
