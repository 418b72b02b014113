#!/usr/bin/env python3
"""Where the instructions of one call go, per function, under QEMU.

    tools/profile.py ELF ENTRY CALLER [REGEX] [-a PATTERN]...

Runs ELF under QEMU (mps2-an386, -icount shift=0) with the translation
and execution log (-d in_asm,exec,nochain) filtered (-dfilter) to the
functions whose symbol matches REGEX (default: the Rust code, the qs_*
entry points, the memory routines, and CALLER), then counts the
instructions executed between each entry to the function ENTRY and the
return to the function CALLER (CALLER "-": every instruction in the
filtered functions), per function, per call. ENTRY and CALLER are symbol
names (demangled, prefix match). Each `-a PATTERN` adds the instructions
per call whose inlining chain (addr2line -i, from the debug line tables)
has a function matching PATTERN, e.g. `-a euler_rates` for the
conversion of the gyro's body rates inlined into the C ABI's measurement.
Each `-l SYMBOL` prints the disassembly of that function (prefix match)
with the instructions executed per call at each address, e.g. `-l qs_step`.

For the C firmware: `tools/profile.py target/firmware-c/quadsmc-firmware-c.elf
qs_step timed_step`; for the Rust firmware's paper flight:
`tools/profile.py <its ELF> quadsmc_firmware_cortex_m4::pc_step - 'pc_step|f32_native|memcpy|memclr'`.
Needs arm-none-eabi-nm and qemu-system-arm; writes a log of a few hundred
MB to a temporary file (deleted).
"""
import bisect
import collections
import os
import re
import subprocess
import sys
import tempfile

QEMU = ['qemu-system-arm', '-machine', 'mps2-an386', '-cpu', 'cortex-m4', '-nographic',
        '-semihosting-config', 'enable=on,target=native', '-icount', 'shift=0']


def symbols(elf):
    out = subprocess.run(['arm-none-eabi-nm', '-S', '-C', elf], capture_output=True,
                         text=True, check=True).stdout
    syms = []
    for line in out.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2] in 'tTwW':
            syms.append((int(parts[0], 16) & ~1, int(parts[1], 16), parts[3]))
    syms.sort()
    return syms


def inlining(elf, addresses):
    """{address: [function, ...]} innermost first, by addr2line -i."""
    out = subprocess.run(['arm-none-eabi-addr2line', '-a', '-f', '-i', '-C', '-e', elf]
                         + [f'{a:#x}' for a in addresses], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    chains, current, i = {}, None, 0
    while i < len(out):
        line = out[i]
        if line.startswith('0x'):
            current = int(line, 16)
            chains[current] = []
            i += 1
            continue
        chains[current].append(line)
        i += 2  # function, then file:line
    return chains


def main():
    args, attribute, listings = [], [], []
    argv = sys.argv[1:]
    while argv:
        a = argv.pop(0)
        if a == '-a':
            attribute.append(argv.pop(0))
        elif a == '-l':
            listings.append(argv.pop(0))
        else:
            args.append(a)
    elf, entry, caller = args[:3]
    pattern = re.compile(args[3] if len(args) > 3 else
                         r'quadsmc|compiler_builtins|core::|nalgebra|libm|^qs_|memcpy|memset|memclr'
                         + ('' if caller == '-' else '|^' + re.escape(caller)))
    syms = symbols(elf)
    starts = [s[0] for s in syms]

    def name(pc):
        i = bisect.bisect_right(starts, pc) - 1
        if i >= 0 and pc < syms[i][0] + max(syms[i][1], 2):
            return syms[i][2]
        return hex(pc)

    def span(sym):
        for a, size, n in syms:
            if n == sym or n.startswith(sym):
                return a, a + size
        sys.exit(f'no symbol {sym}')

    ranges = []
    for a, size, n in syms:
        if size and pattern.search(n):
            if ranges and a <= ranges[-1][1] + 16:
                ranges[-1][1] = max(ranges[-1][1], a + size)
            else:
                ranges.append([a, a + size])
    e0, _ = span(entry)
    c0, c1 = span(caller) if caller != '-' else (0, 0)
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, 'qemu.log')
        dfilter = ','.join(f'{a:#x}+{b - a:#x}' for a, b in ranges)
        subprocess.run(QEMU + ['-d', 'in_asm,exec,nochain', '-dfilter', dfilter, '-D', log,
                               '-kernel', elf], check=True, stdout=subprocess.DEVNULL)
        blocks, counts = {}, collections.Counter()
        calls, inside, current = 0, caller == '-', None
        trace = re.compile(r'^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/')
        insn = re.compile(r'^0x([0-9a-f]+):\s')
        with open(log) as f:
            for line in f:
                m = trace.match(line)
                if m:
                    pc = int(m.group(1), 16)
                    if pc == e0:
                        inside = True
                        calls += 1
                    elif caller != '-' and inside and c0 <= pc < c1:
                        inside = False
                    if inside:
                        for ipc in blocks.get(pc, ()):
                            counts[ipc] += 1
                    current = None
                    continue
                m = insn.match(line)
                if m:
                    ipc = int(m.group(1), 16)
                    if current is None:
                        current = ipc
                        blocks[current] = []
                    blocks[current].append(ipc)
                else:
                    current = None
    per_fn = collections.Counter()
    for ipc, c in counts.items():
        per_fn[name(ipc)] += c
    total = sum(per_fn.values())
    calls = max(calls, 1)
    print(f'{calls} calls of {entry}: {total / calls:.1f} instructions per call')
    for n, c in per_fn.most_common(30):
        print(f'{c / calls:9.1f}  {n[:160]}')
    if attribute:
        chains = inlining(elf, sorted(counts))
        for pat in attribute:
            r = re.compile(pat)
            c = sum(n for a, n in counts.items() if any(r.search(f) for f in chains.get(a, ())))
            print(f'{c / calls:9.1f}  inlined or called as {pat}')
    for sym in listings:
        a, b = span(sym)
        dump = subprocess.run(['arm-none-eabi-objdump', '-d', '--no-show-raw-insn',
                               f'--start-address={a:#x}', f'--stop-address={b:#x}', elf],
                              capture_output=True, text=True, check=True).stdout
        print(f'== {sym}: instructions per call at each address')
        for line in dump.splitlines():
            m = re.match(r'^\s*([0-9a-f]+):\s', line)
            if m:
                c = counts.get(int(m.group(1), 16), 0)
                print(f'{c / calls:7.2f} {line}')


if __name__ == '__main__':
    main()
