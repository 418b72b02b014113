/* Arm semihosting under QEMU (-semihosting-config enable=on,target=native):
 * the two calls the firmware needs, SYS_WRITE0 and SYS_EXIT, each a
 * `bkpt 0xab` trap, and a line buffer to print integers without printf
 * (so without newlib's stdio, and without any double). */
#ifndef FIRMWARE_C_SEMIHOSTING_H
#define FIRMWARE_C_SEMIHOSTING_H

#include <stdint.h>

/* Writes the NUL-terminated string to the host's stdout (SYS_WRITE0). */
void sh_write0(const char *s);

/* Ends the emulation: QEMU exits with status 0 when `success`, 1
 * otherwise (SYS_EXIT with ADP_Stopped_ApplicationExit or
 * ADP_Stopped_RunTimeErrorUnknown, as cortex-m-semihosting's
 * debug::exit). */
void sh_exit(int success) __attribute__((noreturn));

/* A line being built; sh_line_end() appends "\n" and writes it. */
void sh_str(const char *s);
void sh_u64(uint64_t v);
void sh_hex32(uint32_t v);
/* `x >= 0` as <whole>.<6 digits>, rounded to the millionth, as the Rust
 * firmware's `split` prints it: (x * 1e6 + 0.5) in f32, then integers. */
void sh_micro(float x);
void sh_line_end(void);

#endif
