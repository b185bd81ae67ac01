#!/usr/bin/env bash
# Issue 34: each crate's share of the play bundle (static/pkg: the client without `watch`)
# and of /watch's (static/watch-pkg: the whole client), by twiggy
# (https://rustwasm.github.io/twiggy/, installed from crates.io into target/tools if
# missing). cargo-bloat does not read wasm.
#
# The bundles as build_wasm_bundle builds them (release, fat LTO), each module taken
# before wasm-bindgen strips its name section, so every function still has its name; the
# table attributes each function's own size (twiggy's "shallow" size) to the crate its
# demangled name starts with (`<T as Trait>::f` to T's crate; generic code instantiated
# for our types counts to the crate that defines the function), data segments and the
# rest to groups of their own, and leaves out what wasm-bindgen strips (its custom section,
# the function names, its describe functions and their exports). What wasm-bindgen adds and removes
# besides changes the total by a few KB against the module as served.
#   bench/bundle-profile.sh            # both bundles, a markdown table per bundle
#   TOP=40 bench/bundle-profile.sh     # and the 40 largest functions of each
#   REUSE=1 bench/bundle-profile.sh    # the tables from the last run's twiggy output
source "$(dirname "$0")/../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"

TOOLS="${TOOLS:-$REPO_ROOT/target/tools}"
OUT=target/bundle-profile
TOP="${TOP:-0}"
mkdir -p "$OUT"
ensure_wasm_target
if [ ! -x "$TOOLS/bin/twiggy" ]; then
  say "Installing twiggy into $TOOLS"
  cargo install --locked --quiet --root "$TOOLS" twiggy
fi

target_dir="${CARGO_TARGET_DIR:-$REPO_ROOT/target}"
# REUSE=1: the tables again from the last run's twiggy output, without building.
for bundle in pkg watch-pkg; do
  [ -n "${REUSE:-}" ] && [ -s "$OUT/$bundle.csv" ] && continue
  flags=$([ "$bundle" = pkg ] && echo --no-default-features || true)
  say "Building the $bundle bundle's module"
  # shellcheck disable=SC2086 # the flags are words
  cargo build -q -p swarm-client --release --target wasm32-unknown-unknown $flags
  cp "$target_dir/wasm32-unknown-unknown/release/swarm_client.wasm" "$OUT/$bundle.wasm"
  "$TOOLS/bin/twiggy" top -n 1000000 --format csv "$OUT/$bundle.wasm" > "$OUT/$bundle.csv"
done

python3 - "$OUT" "$TOP" <<'PY'
import csv, re, sys, pathlib
from collections import Counter
out, top = pathlib.Path(sys.argv[1]), int(sys.argv[2])

def crate(name):
    # `<rapier2d::x::Y as core::ops::Drop>::drop` → rapier2d, `core[c593…]::fmt::write` →
    # core; data segments and the rest in groups of their own.
    if name.startswith('data segment'):
        return '(data segments: constants, strings)'
    n = name.strip()
    while n[:1] in '<&*' or n.startswith(('mut ', 'dyn ', 'const ')):
        n = n[1:] if n[:1] in '<&*' else n.split(' ', 1)[1]
    m = re.match(r'([A-Za-z_][A-Za-z0-9_]*)(\[[0-9a-f]+\])?::', n)
    return m.group(1) if m else '(other: tables, types, imports, exports, unnamed)'

for bundle in ['pkg', 'watch-pkg']:
    rows = list(csv.DictReader(open(out / f'{bundle}.csv')))
    sizes, total, dropped = Counter(), 0, 0
    for r in rows:
        size, name = int(r['ShallowSize']), r['Name']
        if name.startswith(('... and ', 'Σ')):
            continue  # twiggy's summary rows repeat the items' sizes
        # What wasm-bindgen removes: the custom sections (its own, the function names) and
        # its describe functions and their exports. Not in the bundle as served.
        if name.startswith('custom section') or 'subsection' in name or '__wbindgen_describe' in name:
            dropped += size
            continue
        sizes[crate(name)] += size
        total += size
    served = pathlib.Path('static') / bundle / 'swarm_client_bg.wasm'
    served_kb = f'{served.stat().st_size / 1000:.1f} KB' if served.exists() else 'not built'
    print(f'\n{bundle}: {total / 1000:.1f} KB of code and data (what wasm-bindgen drops, '
          f'{dropped / 1000:.1f} KB, left out; static/{bundle}/swarm_client_bg.wasm as served: {served_kb})\n')
    print('| crate | KB | share |')
    print('|---|---:|---:|')
    shown, small = 0, 0
    for name, size in sizes.most_common():
        if size / total < 0.005:
            small += 1
            continue
        shown += size
        print(f'| {name} | {size / 1000:.1f} | {100 * size / total:.1f} % |')
    print(f'| {small} other crates (each under 0.5 %) | {(total - shown) / 1000:.1f} | {100 * (total - shown) / total:.1f} % |')
    if top:
        print(f'\nThe {top} largest items:\n')
        for r in rows[:top]:
            print(f"  {int(r['ShallowSize']):>8}  {r['Name'][:150]}")
PY
