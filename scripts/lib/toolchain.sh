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
    say "Installing wasm-bindgen-cli $want (takes about 3 minutes, once)"
    # Not --locked: that fails for this crate on crates.io.
    cargo install wasm-bindgen-cli --version "$want"
  fi
}

# Builds the browser bundle into static/pkg (served at /static/pkg/).
build_wasm_bundle() {
  say "Building the wasm bundle"
  (cd "$REPO_ROOT" && cargo build -p swarm-client --release --target wasm32-unknown-unknown)
  local target_dir="${CARGO_TARGET_DIR:-$REPO_ROOT/target}"
  rm -rf "$REPO_ROOT/static/pkg"
  wasm-bindgen --target web --no-typescript --out-dir "$REPO_ROOT/static/pkg" \
    "$target_dir/wasm32-unknown-unknown/release/swarm_client.wasm"
  say "Bundle: $(du -h "$REPO_ROOT/static/pkg/swarm_client_bg.wasm" | cut -f1) of wasm in static/pkg"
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
