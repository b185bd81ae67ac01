#!/usr/bin/env bash
# An experiment, not the shipped build: how much faster is our wasm step when libm's sqrt
# is wasm's own f32.sqrt/f64.sqrt instead of libm's software square root?
#
# Why: with rapier's enhanced-determinism, glam, parry and simba take their maths from
# libm. On x86_64 libm answers sqrtf with the SSE instruction; on wasm32 it uses the
# instruction only with its nightly-only `unstable-intrinsics` feature, so a stable build
# runs a bit-by-bit software square root (7.7 % of the wasm tick at n = 500 in Node's
# profiler, nothing natively). A square root is correctly rounded by IEEE 754 on every
# target, so the instruction gives the same bits and the replays stay identical; the
# hashes below check that.
#
# What it does (nothing in the checkout changes): copies libm 0.2.16 from the cargo
# registry into target/bench-physics/libm-hw-sqrt and makes sqrt/sqrtf use the
# instruction on wasm32 (std's f32::sqrt, which is f32.sqrt), copies the workspace's
# shared/ and client/ into target/bench-physics/hw-sqrt-workspace with a [patch] for that
# libm, builds the +simd128 wasm from it into target/bench-physics/pkg-hwsqrt and runs
# ours:simd, ours:hwsqrt and native interleaved. Run bench/physics.sh first (it builds the
# rest and exports the scenes).
#   bench/physics/hw-sqrt-experiment.sh [ROUNDS]
source "$(dirname "$0")/../../scripts/lib/toolchain.sh"
cd "$REPO_ROOT"
OUT=target/bench-physics
ROUNDS="${1:-3}"

version="$(sed -n '/^name = "libm"$/{n;s/^version = "\(.*\)"$/\1/p}' Cargo.lock)"
registry_copy="$(ls -d "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/"libm-$version" | head -1)"
[ -d "$registry_copy" ] || { echo "libm $version is not in the cargo registry; build once first" >&2; exit 1; }

say "libm $version with wasm32's sqrt instruction: $OUT/libm-hw-sqrt"
rm -rf "$OUT/libm-hw-sqrt"
cp -r "$registry_copy" "$OUT/libm-hw-sqrt"
python3 - "$OUT/libm-hw-sqrt" <<'EOF'
import pathlib, sys
root = pathlib.Path(sys.argv[1])
def edit(rel, old, new, count=1):
    p = root / rel
    s = p.read_text()
    assert s.count(old) >= count, f"{rel}: {old!r} not found (another libm version?)"
    p.write_text(s.replace(old, new))
# std's float sqrt on wasm32 (the crate is no_std; std exists for wasm32-unknown-unknown).
edit("src/lib.rs", "mod libm_helper;\n",
     "#[cfg(target_arch = \"wasm32\")]\nextern crate std;\n"
     "#[cfg(target_arch = \"wasm32\")]\nmod std_sqrt {\n"
     "    pub fn sqrtf(x: f32) -> f32 { x.sqrt() }\n"
     "    pub fn sqrt(x: f64) -> f64 { x.sqrt() }\n}\nmod libm_helper;\n")
edit("src/math/arch/mod.rs", "    } else if #[cfg(target_feature = \"sse2\")] {",
     "    } else if #[cfg(target_arch = \"wasm32\")] {\n"
     "        pub fn sqrtf(x: f32) -> f32 { crate::std_sqrt::sqrtf(x) }\n"
     "        pub fn sqrt(x: f64) -> f64 { crate::std_sqrt::sqrt(x) }\n"
     "    } else if #[cfg(target_feature = \"sse2\")] {")
edit("src/math/sqrt.rs", "all(target_arch = \"wasm32\", intrinsics_enabled),", "target_arch = \"wasm32\",", 2)
EOF

say "The workspace's core and client with that libm: $OUT/hw-sqrt-workspace"
ws="$OUT/hw-sqrt-workspace"
rm -rf "$ws"
mkdir -p "$ws"
cp -r Cargo.toml Cargo.lock .cargo shared client "$ws/"
sed -i 's/^members = .*/members = ["shared", "client"]/' "$ws/Cargo.toml"
printf '\n[patch.crates-io]\nlibm = { path = "%s" }\n' "$REPO_ROOT/$OUT/libm-hw-sqrt" >> "$ws/Cargo.toml"
(cd "$ws" && CARGO_TARGET_DIR="$REPO_ROOT/$OUT/cargo-hwsqrt" RUSTFLAGS="-C target-feature=+simd128" \
  cargo build -q -p swarm-client --release --target wasm32-unknown-unknown)
rm -rf "$OUT/pkg-hwsqrt"
wasm-bindgen --target nodejs --out-dir "$OUT/pkg-hwsqrt" "$OUT/cargo-hwsqrt/wasm32-unknown-unknown/release/swarm_client.wasm"

say "Interleaved: ours:simd (as shipped), ours:hwsqrt, native; $ROUNDS rounds"
node bench/physics/run.mjs --scenes "$OUT/scenes" --out "$OUT/hw-sqrt.json" --n 100,500,2000 \
  --rounds "$ROUNDS" --ticks 2000=1000 --engines ours:simd,ours:hwsqrt,native
