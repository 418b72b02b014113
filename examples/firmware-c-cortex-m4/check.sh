#!/usr/bin/env bash
# The C firmware on the emulated Cortex-M4F (QEMU mps2-an386, -icount
# shift=0): builds the C ABI (crates/quadsmc-ffi) as a staticlib for
# thumbv7em-none-eabihf, builds the C firmware with arm-none-eabi-gcc
# against it, checks that the ELF holds no double-precision code, prints
# flash and RAM, runs it, and compares its position errors and its
# instructions per PC step with the Rust firmware's
# (examples/firmware-cortex-m4) run under the same QEMU in the same call.
# Called by `make firmware` after the Rust firmware's check. Exit status
# non-zero on any failed check.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"

target=thumbv7em-none-eabihf
out=target/firmware-c
elf="$out/quadsmc-firmware-c.elf"
rust_dir=examples/firmware-cortex-m4
rust_elf="$rust_dir/target/$target/release/quadsmc-firmware-cortex-m4"
qemu=(qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic
  -semihosting-config enable=on,target=native -icount shift=0 -kernel)
# Budgets of the step through the C ABI: the Rust firmware's (PC step
# <= 2500 instructions mean), and what the ABI may add to the Rust
# firmware's `from_body_rates` and `pc.step` of the same run, in
# instructions: measured +110 (the pointer tests, the copies in and out,
# the dispatch, the torques and flag bits; README.md), guarded with a
# margin. Issue 19 asks for 5 %, which is not met: printed, not enforced.
max_mean=2500
max_overhead="${QUADSMC_C_ABI_MAX_OVERHEAD:-200}"

# The staticlib in the `firmware` profile: release with fat LTO (the
# Rust side of the archive optimised as one unit, as the Rust firmware is;
# gcc cannot inline across the language boundary) and panic=abort,
# defined here so that the workspace's release profile stays what the
# host builds use.
profile=firmware
profile_config=(
  --config "profile.$profile.inherits=\"release\""
  --config "profile.$profile.lto=\"fat\""
  --config "profile.$profile.codegen-units=1"
  --config "profile.$profile.panic=\"abort\""
)
lib="target/$target/$profile/libquadsmc_ffi.a"

for tool in arm-none-eabi-gcc qemu-system-arm; do
  if ! command -v "$tool" >/dev/null; then
    echo "FAIL: $tool missing (make firmware installs gcc-arm-none-eabi, libnewlib-arm-none-eabi, qemu-system-arm)" >&2
    exit 1
  fi
done

echo "== build: the C ABI for $target (profile $profile: release + fat LTO, panic=abort)"
# `cargo rustc --crate-type staticlib`: cargo applies no LTO to a crate
# that is also an rlib (quadsmc-ffi's crate types), so the staticlib alone.
cargo rustc -q -p quadsmc-ffi --lib --crate-type staticlib --target "$target" \
  --profile "$profile" "${profile_config[@]}"
test -f "$lib"

echo "== build: the C firmware (arm-none-eabi-gcc $(arm-none-eabi-gcc -dumpversion))"
mkdir -p "$out"
arch=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
# f32 only: no double arithmetic may reach the single-precision FPU
# (-Wdouble-promotion, unsuffixed constants float); no contraction into
# fused multiply-adds (Rust does none, so the plant computes as on the
# host); sqrtf as the FPU's vsqrt.f32 (-fno-math-errno).
cflags=("${arch[@]}" -std=c11 -O2 -g -Wall -Wextra -Werror -pedantic -Wdouble-promotion
  -fsingle-precision-constant -ffp-contract=off -fno-math-errno
  -ffunction-sections -fdata-sections -Iinclude -Itests/c)
objs=()
for src in "$here/startup.c" "$here/semihosting.c" "$here/main.c" tests/c/paper_plant.c; do
  obj="$out/$(basename "$src" .c).o"
  arm-none-eabi-gcc "${cflags[@]}" -c "$src" -o "$obj"
  objs+=("$obj")
done
# newlib's libm comes before the staticlib: the plant's sinf/cosf are then
# newlib's single-precision ones, not compiler_builtins' (which reduce in
# f64). The staticlib's memcpy/memset (compiler_builtins) serve both sides,
# as in the Rust firmware. -nostartfiles: startup.c is the start-up.
arm-none-eabi-gcc "${arch[@]}" -nostartfiles --specs=nano.specs -T "$here/mps2-an386.ld" \
  -Wl,--gc-sections -Wl,-z,noexecstack -Wl,-Map="$out/quadsmc-firmware-c.map" \
  "${objs[@]}" -lm "$lib" -lm -lc -lgcc -o "$elf"
echo "$elf"

echo "== budget: no double-precision code (__aeabi_d*, __*df3, __extendsfdf2, __truncdfsf2)"
if arm-none-eabi-nm "$elf" | grep -E '__aeabi_d|__(add|sub|mul|div)df3|__extendsfdf2|__truncdfsf2'; then
  echo "FAIL: f64 soft-float symbols in the C firmware" >&2
  exit 1
fi
echo "none"

echo "== flash"
read -r vectors text rodata data bss < <(arm-none-eabi-size -A "$elf" | awk '
  $1==".vectors"{v=$2} $1==".text"{t=$2} $1==".rodata"{r=$2} $1==".data"{d=$2} $1==".bss"{b=$2}
  END{print v+0, t+0, r+0, d+0, b+0}')
flash=$((vectors + text + rodata))
echo ".text + .rodata = $text + $rodata = $((text + rodata)) bytes (+ $vectors of vector table)"
# What each input brought into .vectors/.text/.rodata, from the link map.
awk -v total="$flash" '
  function hex(s,   i, c, v) { v = 0; s = tolower(substr(s, 3))
    for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }
    return v }
  function add(file, size,   who) {
    if (file ~ /libquadsmc_ffi\.a\(compiler_builtins/) who = "ffi: compiler_builtins (memcpy, integer and float helpers)"
    else if (file ~ /libquadsmc_ffi\.a/) who = "ffi: the C ABI, the core, nalgebra, libm and core (Rust, one LTO unit)"
    else if (file ~ /paper_plant\.o/) who = "plant (tests/c/paper_plant.c)"
    else if (file ~ /(main|startup|semihosting)\.o/) who = "firmware (main.c, startup.c, semihosting.c)"
    else if (file ~ /libm/) who = "newlib libm (the plant: sinf, cosf)"
    else if (file ~ /libc/) who = "newlib libc"
    else if (file ~ /libgcc/) who = "libgcc"
    else who = "other"
    sum[who] += size }
  /^Linker script and memory map/ { map = 1; next }
  !map { next }
  /^\.[A-Za-z_]/ { sect = $1; pending = 0; if (NF >= 3 && $2 ~ /^0x/) next }
  sect != ".vectors" && sect != ".text" && sect != ".rodata" { next }
  /^ \*fill\*/ { sum["alignment fill"] += hex($3); next }
  pending && NF >= 3 && $1 ~ /^0x/ && $2 ~ /^0x/ { add($3, hex($2)); pending = 0; next }
  /^ \.[^ ]/ { if (NF == 1) { pending = 1 } else if (NF >= 4 && $2 ~ /^0x/ && $3 ~ /^0x/) { add($4, hex($3)) } ; next }
  END { for (w in sum) printf "  %7d B  %5.1f %%  %s\n", sum[w], 100 * sum[w] / total, w }
' "$out/quadsmc-firmware-c.map" | sort -rn
quadsmc=$(arm-none-eabi-nm -S "$elf" | awk '
  function hex(s,   i, c, v) { v = 0; s = tolower(s)
    for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }
    return v }
  NF == 4 && $3 ~ /^[tTrR]$/ && ($4 ~ /quadsmc/ || $4 ~ /^qs_/) { s += hex($2) }
  END { print s + 0 }')
echo "controller: the quadsmc symbols (qs_* and quadsmc_ffi/quadsmc_core functions, everything the core's"
echo "  generics inlined into them; every controller kind, the ABI dispatches on the kind): $quadsmc bytes," \
  "$(awk -v a="$quadsmc" -v b="$flash" 'BEGIN{printf "%.1f", 100 * a / b}') % of the flash"
echo "== RAM"
echo ".data + .bss = $data + $bss bytes (the qs_controller, 1024 B, is in .bss); stack: below"

echo "== run under QEMU (C firmware)"
log="$out/c.log"
status=0
timeout 300 "${qemu[@]}" "$elf" > "$log" 2>&1 || status=$?
cat "$log"
if (( status != 0 )); then
  echo "FAIL: the C firmware exited with status $status" >&2
  exit 1
fi
grep -q '^result: converged$' "$log"

echo "== run under QEMU (Rust firmware, for the comparison)"
(cd "$rust_dir" && cargo build -q --release)
rust_log="$out/rust.log"
timeout 300 "${qemu[@]}" "$rust_elf" > "$rust_log" 2>&1
grep -E '^(e_pos|pc\.step)' "$rust_log"

echo "== C firmware vs Rust firmware: e_pos (tolerance 1e-4 m + 1e-3 |e|)"
awk '
  FNR == NR && /^e_pos t=/ { rust[$2] = $3; next }
  /^e_pos t=/ { n++; r = rust[$2]; d = $3 - r; if (d < 0) d = -d
    bad = (r == "" || d > 1e-4 + 1e-3 * r); fails += bad; if (d > worst) worst = d
    printf "%-6s C %s  Rust %s  |diff| %.1e m%s\n", $2, $3, r, d, bad ? "  DISAGREES" : "" }
  END { printf "max |diff| %.1e m over %d times\n", worst, n; exit (n == 5 && fails == 0) ? 0 : 1 }
' "$rust_log" "$log"

echo "== C firmware vs Rust firmware: instructions per PC step"
# Like with like: qs_step takes the gyro's body rates and turns them into
# the Euler-angle rates the laws use; the Rust firmware does the same
# conversion (Measurement::from_body_rates) before pc.step, timed apart.
c_mean=$(sed -n 's/^qs_step: mean \([0-9]*\) instructions\/call, max \([0-9]*\) .*/\1 \2/p' "$log")
rust_mean=$(sed -n 's/^pc\.step: mean \([0-9]*\) instructions\/call, max \([0-9]*\) .*/\1 \2/p' "$rust_log")
conversion=$(sed -n 's/^from_body_rates: mean \([0-9]*\) instructions\/call.*/\1/p' "$rust_log")
read -r c_mean c_max <<< "$c_mean"
read -r rust_mean rust_max <<< "$rust_mean"
if [[ -z "$c_mean" || -z "$rust_mean" || -z "$conversion" ]]; then
  echo "FAIL: no 'qs_step: mean', 'pc.step: mean' or 'from_body_rates: mean' line" >&2
  exit 1
fi
rust_total=$((rust_mean + conversion))
ratio=$(awk -v c="$c_mean" -v r="$rust_total" 'BEGIN{printf "%.3f", c / r}')
overhead=$((c_mean - rust_total))
echo "qs_step through the C ABI: mean $c_mean, max $c_max instructions; Rust firmware:" \
  "from_body_rates mean $conversion + pc.step mean $rust_mean (max $rust_max) = $rust_total;" \
  "ratio $ratio ($overhead instructions a step)"
if (( c_mean * 100 <= rust_total * 105 )); then
  echo "issue 19's target (within 5 % of the Rust firmware's): met"
else
  echo "issue 19's target (within 5 % of the Rust firmware's, <= $((rust_total * 105 / 100))): NOT MET (see README.md)"
fi
if (( c_mean > max_mean )); then
  echo "FAIL: qs_step mean $c_mean instructions > $max_mean" >&2
  exit 1
fi
if (( overhead > max_overhead )); then
  echo "FAIL: the C ABI adds $overhead instructions a step > $max_overhead (a regression)" >&2
  exit 1
fi
echo "firmware-c: OK"
