# Shared steps of scripts/serve and scripts/test: make sure the tools the build needs are
# present (installing them on a fresh machine), and build the wasm bundle. Sourced, not run.

set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

say() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

# The wasm-bindgen CLI must be exactly the version the workspace pins (`=X` in Cargo.toml),
# or the generated JS and the wasm disagree at load time.
pinned_wasm_bindgen_version() {
  sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' "$REPO_ROOT/Cargo.toml"
}

ensure_wasm_target() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    say "Installing the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
}

ensure_wasm_bindgen() {
  local want
  want="$(pinned_wasm_bindgen_version)"
  if [ -z "$want" ]; then
    echo "could not read the pinned wasm-bindgen version from Cargo.toml" >&2
    exit 1
  fi
  if ! wasm-bindgen --version 2>/dev/null | grep -qx "wasm-bindgen $want"; then
    say "Installing wasm-bindgen-cli $want (takes about 2 minutes, once)"
    # Not --locked: that fails for this crate on crates.io. --debug: a third less to
    # compile (2:03 against 3:06 here), and the same output (the bundle is byte for byte
    # what the optimised CLI writes; it takes 1.1 s instead of 0.6 s to write it).
    cargo install wasm-bindgen-cli --version "$want" --debug
  fi
}

# Builds the browser's two bundles, each with a .br and a .gz beside each file, which the
# server sends to browsers that accept them (docs/performance.md, "Page weight and first
# frame"): static/pkg (served at /static/pkg/) for the play, sandbox and landing pages, the
# client without its `watch` feature, so without the automatic controller and the lab; and
# static/watch-pkg for /watch, the whole client. The name section goes: it only names
# functions in stack traces, and is a tenth of the module. The benchmarks' entry points are
# in neither (build_bench_bundle).
build_wasm_bundle() {
  say "Building the wasm bundles"
  _build_bundle --no-default-features "$REPO_ROOT/static/pkg"
  _build_bundle "" "$REPO_ROOT/static/watch-pkg"
  local dir
  for dir in pkg watch-pkg; do
    say "Bundle: $(du -h "$REPO_ROOT/static/$dir/swarm_client_bg.wasm" | cut -f1) of wasm in static/$dir$(bundle_compressed_note "$REPO_ROOT/static/$dir/swarm_client_bg.wasm")"
  done
}

# The benchmarks' bundle: the site's client with the `bench` feature (the frame benchmark's
# FrameBench, the physics benchmark's PhysicsBench), in static/bench/pkg (served at
# /static/bench/pkg/, which static/bench/frames.html loads), built in a target directory of
# its own so the site's bundle is never rebuilt with it.
build_bench_bundle() {
  say "Building the benchmarks' wasm bundle (--features bench)"
  CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$REPO_ROOT/target}/bench-bundle" _build_bundle "--features bench" "$REPO_ROOT/static/bench/pkg"
}

# _build_bundle "CARGO_FLAGS" OUT_DIR: the client for wasm32 in release with those feature
# flags, bound into OUT_DIR.
_build_bundle() {
  local flags="$1" out="$2"
  local target_dir="${CARGO_TARGET_DIR:-$REPO_ROOT/target}"
  # shellcheck disable=SC2086 # the flags are words
  (cd "$REPO_ROOT" && cargo build -p swarm-client --release --target wasm32-unknown-unknown $flags)
  rm -rf "$out"
  wasm-bindgen --target web --no-typescript --remove-name-section --remove-producers-section \
    --out-dir "$out" "$target_dir/wasm32-unknown-unknown/release/swarm_client.wasm"
  compress_bundle "$out"
}

# Writes FILE.gz (gzip -9) and, where Debian's brotli is or can be installed, FILE.br
# (brotli -q 11) beside every .wasm and .js under DIR. Without brotli the server sends gzip.
compress_bundle() {
  local dir="$1" have_brotli=1 file
  ensure_brotli || have_brotli=0
  while IFS= read -r -d '' file; do
    gzip -9 -n -k -f "$file"
    if [ "$have_brotli" = 1 ]; then
      brotli -q 11 -k -f "$file"
    fi
  done < <(find "$dir" -type f \( -name '*.wasm' -o -name '*.js' \) -print0)
}

bundle_compressed_note() {
  local wasm="$1" sizes=""
  if [ -f "$wasm.br" ]; then sizes="$(( $(stat -c %s "$wasm.br") / 1000 )) KB brotli"; fi
  if [ -f "$wasm.gz" ]; then sizes="$sizes, $(( $(stat -c %s "$wasm.gz") / 1000 )) KB gzip"; fi
  if [ -n "$sizes" ]; then printf ' (%s)' "${sizes#, }"; fi
}

# Debian's brotli, for the bundle's .br files. Optional: returns non-zero, with a message,
# where it cannot be installed (the bundle is then sent gzipped).
ensure_brotli() {
  command -v brotli >/dev/null 2>&1 && return 0
  say "Installing brotli from Debian (to precompress the wasm bundle)"
  if ! (apt_install brotli) || ! command -v brotli >/dev/null 2>&1; then
    say "brotli is not available: the bundle gets .gz files only"
    return 1
  fi
}

# Debian's binaryen (wasm-opt), for bench/page-weight.mjs --wasm-opt. Optional like brotli.
# The bundle itself does not go through wasm-opt: binaryen 108 makes the module 3 % smaller
# raw but its brotli no smaller (docs/performance.md).
ensure_binaryen() {
  command -v wasm-opt >/dev/null 2>&1 && return 0
  say "Installing binaryen from Debian (wasm-opt)"
  if ! (apt_install binaryen) || ! command -v wasm-opt >/dev/null 2>&1; then
    say "wasm-opt is not available"
    return 1
  fi
}

# Installs Debian packages (as root, or through sudo where there is one).
apt_install() {
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "missing: $*; install them as root (apt-get install $*)" >&2
      exit 1
    fi
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@"
}

# Debian's Chromium, which the browser tests drive (playwright-core downloads no browser).
ensure_chromium() {
  if [ ! -x /usr/bin/chromium ]; then
    say "Installing Chromium from Debian (for the browser tests)"
    apt_install chromium
  fi
}

# The browser tests' npm packages (tests/e2e): installed from the lock file when missing,
# or when the lock file has changed since they were installed.
ensure_e2e_node_modules() {
  local dir="$REPO_ROOT/tests/e2e"
  if [ ! -d "$dir/node_modules/playwright-core" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    say "Installing the browser tests' npm packages (npm ci in tests/e2e)"
    (cd "$dir" && npm ci --no-audit --no-fund)
  fi
}
