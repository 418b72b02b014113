#!/usr/bin/env bash
# Builds the Cortex-M4F firmware, checks its budgets and runs it under QEMU
# (mps2-an386, -icount shift=0), then compares its printed position errors
# with the host's f32 run (crates/quadsmc-core/tests/firmware.rs).
# Called by `make firmware`. Exit status non-zero on any failed check.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$here"

target=thumbv7em-none-eabihf
elf="target/$target/release/quadsmc-firmware-cortex-m4"
bin="$(rustc --print sysroot)/lib/rustlib/x86_64-unknown-linux-gnu/bin"
if [[ ! -x "$bin/llvm-nm" ]]; then
  rustup component add llvm-tools
fi
nm="$bin/llvm-nm"
size="$bin/llvm-size"

cargo build --release

echo "== budget: no double-precision code (__aeabi_d*)"
if "$nm" "$elf" | grep -E '__aeabi_d|__(add|sub|mul|div)df3|__extendsfdf2|__truncdfsf2'; then
  echo "FAIL: f64 soft-float symbols in the firmware" >&2
  exit 1
fi
echo "none"

echo "== flash"
read -r text rodata < <("$size" -A "$elf" | awk '$1==".text"{t=$2} $1==".rodata"{r=$2} END{print t, r}')
echo ".text + .rodata = $text + $rodata = $((text + rodata)) bytes (whole firmware: runner, plant, PC, fmt, semihosting)"
controller=0
while read -r _ sz _; do
  controller=$((controller + 16#$sz))
done < <("$nm" -S --demangle "$elf" \
  | grep -E 'pc_step|pc_new|quadsmc_core::control::|quadsmc_core::math::|sqrt')
echo "controller (pc_step + pc_new + the PC/math/sqrt functions they call): $controller bytes"
if (( controller >= 32 * 1024 )); then
  echo "FAIL: controller flash $controller >= 32 KiB" >&2
  exit 1
fi

echo "== run under QEMU"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
timeout 600 cargo run --release > "$log" 2>&1 || status=$?
grep -v '^\s*\(Finished\|Running\|Compiling\)' "$log" || true
if (( status != 0 )); then
  echo "FAIL: firmware exited with status $status" >&2
  exit 1
fi
mean=$(sed -n 's/^pc.step: mean \([0-9]*\) .*/\1/p' "$log")
if [[ -z "$mean" ]] || (( mean > 2500 )); then
  echo "FAIL: PC step mean ${mean:-?} instructions > 2500" >&2
  exit 1
fi

echo "== firmware vs host f32"
cd "$root"
QUADSMC_FIRMWARE_LOG="$log" cargo test --release -q -p quadsmc-core --test firmware -- --nocapture 2>&1 \
  | grep -E '^(t =|firmware vs host|test result)|panicked'
echo "firmware: OK"
