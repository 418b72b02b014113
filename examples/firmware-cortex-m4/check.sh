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
# The controller's flash per flight: the functions of that flight (out of
# line in main.rs) and the core's control and math functions they reach,
# which both flights share. A flight stack links one of the two.
flash_of() {
  local total=0
  while read -r _ sz _; do
    total=$((total + 16#$sz))
  done < <("$nm" -S --demangle "$elf" \
    | grep -E "$1|quadsmc_core::control::|quadsmc_core::math::|sqrt")
  echo "$total"
}
paper_flash=$(flash_of 'cortex_m4::(pc_step|pc_new)::')
x500_flash=$(flash_of 'cortex_m4::(pc_position_step|pc_attitude_step|x500_pc_new|allocate_x500)::')
echo "controller, paper flight (PC's step and constructor, the core's control/math/sqrt functions they call): $paper_flash bytes"
se3_flash=$(flash_of 'cortex_m4::(se3_position_step|se3_attitude_step|x500_se3_new|allocate_x500)::')
px4_flash=$(flash_of 'cortex_m4::(px4_position_step|px4_attitude_step|x500_px4_new|allocate_x500)::')
echo "controller, x500 flight (PC's two loops, its construction by the gain rule, the allocation, and what they call): $x500_flash bytes"
echo "controller, x500 SE3 flight (SE3's two loops, its construction, the allocation, and what they call): $se3_flash bytes"
echo "controller, x500 PX4 flight (PX4's two loops, its construction, the allocation, and what they call): $px4_flash bytes"
for flash in "$paper_flash" "$x500_flash" "$se3_flash" "$px4_flash"; do
  if (( flash >= 32 * 1024 )); then
    echo "FAIL: controller flash $flash >= 32 KiB" >&2
    exit 1
  fi
done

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
for kind in pc se3 px4; do
  for loop in position_step attitude_step; do
    mean=$(sed -n "s/^x500 $kind.$loop ([0-9]* Hz): mean \([0-9]*\) .*/\1/p" "$log")
    if [[ -z "$mean" ]] || (( mean > 2500 )); then
      echo "FAIL: x500 $kind $loop mean ${mean:-?} instructions > 2500" >&2
      exit 1
    fi
  done
done

echo "== firmware vs host f32"
cd "$root"
QUADSMC_FIRMWARE_LOG="$log" cargo test --release -q -p quadsmc-core --test firmware -- --nocapture 2>&1 \
  | grep -E '^(t =|firmware vs host|test result)|panicked'
echo "firmware: OK"
