/* Semihosting for the C firmware: see semihosting.h. */
#include "semihosting.h"

enum {
    SYS_WRITE0 = 0x04,
    SYS_EXIT = 0x18,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026,
    ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN = 0x20023,
};

static uint32_t semihosting_call(uint32_t op, uint32_t arg) {
    register uint32_t r0 __asm__("r0") = op;
    register uint32_t r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void sh_write0(const char *s) { semihosting_call(SYS_WRITE0, (uint32_t)(uintptr_t)s); }

void sh_exit(int success) {
    for (;;) {
        semihosting_call(SYS_EXIT, success ? ADP_STOPPED_APPLICATION_EXIT
                                           : ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN);
    }
}

static char line[256];
static unsigned len;

static void put(char c) {
    if (len < sizeof line - 2) line[len++] = c;
}

void sh_str(const char *s) {
    while (*s) put(*s++);
}

void sh_u64(uint64_t v) {
    char digits[20];
    int n = 0;
    do {
        digits[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0u);
    while (n > 0) put(digits[--n]);
}

void sh_hex32(uint32_t v) {
    sh_str("0x");
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xFu]);
}

void sh_micro(float x) {
    const uint64_t micro = (uint64_t)(x * 1.0e6f + 0.5f);
    const uint64_t frac = micro % 1000000u;
    sh_u64(micro / 1000000u);
    put('.');
    for (uint64_t d = 100000u; d > 0u; d /= 10u) put((char)('0' + (int)(frac / d % 10u)));
}

void sh_line_end(void) {
    line[len++] = '\n';
    line[len] = '\0';
    sh_write0(line);
    len = 0;
}
