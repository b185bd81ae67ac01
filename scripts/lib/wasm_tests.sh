# The wasm32 test programs under Node, two at a time: each runs on one core
# (wasm-bindgen-test-runner runs a program's tests one after another), so `cargo test`,
# which runs one program after another, left the second core idle for about four minutes.
# Sourced, not run; needs toolchain.sh (REPO_ROOT, say).

# Builds the wasm32 tests of swarm-tests and runs every program, the largest first (more
# tests, longer: the two lanes then end together), each from tests/ as cargo runs them;
# a program's output is printed whole when it ends. Fails if any program fails.
run_wasm_tests() {
  local programs
  mapfile -t programs < <(cd "$REPO_ROOT" && cargo test -p swarm-tests --target wasm32-unknown-unknown --no-run \
    --message-format=json | python3 scripts/lib/test_programs.py tests | xargs -r ls -S)
  [ "${#programs[@]}" -gt 5 ] || { echo "found only ${#programs[@]} wasm32 test programs" >&2; return 1; }
  local lock
  lock="$(mktemp)"
  local status=0
  printf '%s\0' "${programs[@]}" | LOCK="$lock" xargs -0 -n 1 -P 2 bash -c '
    out="$(mktemp)"
    started=$SECONDS
    (cd tests && wasm-bindgen-test-runner "$1") >"$out" 2>&1
    status=$?
    { printf "     Ran %s (%d s, exit %d)\n" "${1##*/}" $((SECONDS - started)) "$status"; cat "$out"; } | flock "$LOCK" cat
    rm -f "$out"
    exit "$status"' _ || status=$?
  rm -f "$lock"
  return "$status"
}
