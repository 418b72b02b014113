/* Minimal start-up for the Cortex-M4F of QEMU's mps2-an386: the vector
 * table (the 16 system exceptions; the firmware enables no interrupt), the
 * reset handler (FPU on through CPACR before any float instruction, .data
 * copied from flash, .bss zeroed, main, semihosting exit with its status)
 * and the fault handlers, which report through semihosting and end the
 * emulation with a non-zero status. A panic in the Rust staticlib executes
 * `udf` (quadsmc-ffi's `panic-handler` feature): a UsageFault, escalated to
 * HardFault since the configurable faults are left disabled. */
#include <stdint.h>

#include "semihosting.h"

int main(void);

extern uint32_t __stack_top[];
extern uint32_t __data_start[], __data_end[], __data_load[];
extern uint32_t __bss_start[], __bss_end[];

void reset_handler(void);
void hard_fault_handler(void);
void default_handler(void);

/* Copies .data and zeroes .bss, word by word, then runs main. Called once
 * the FPU is on; uses no float itself. */
__attribute__((noreturn, used)) void reset_c(void) {
    const uint32_t *src = __data_load;
    for (uint32_t *dst = __data_start; dst < __data_end;) *dst++ = *src++;
    for (uint32_t *dst = __bss_start; dst < __bss_end;) *dst++ = 0u;
    sh_exit(main() == 0);
}

/* CPACR (0xE000ED88): full access to CP10 and CP11, the FPU; then the
 * barriers the architecture asks for before the first FP instruction. In
 * assembly, so that no compiled code runs before. */
__attribute__((naked, noreturn)) void reset_handler(void) {
    __asm__ volatile(
        "ldr r0, =0xE000ED88\n"
        "ldr r1, [r0]\n"
        "orr r1, r1, #(0xF << 20)\n"
        "str r1, [r0]\n"
        "dsb\n"
        "isb\n"
        "b reset_c\n"
        ".ltorg\n");
}

/* The fault report: the stacked PC and LR of the faulting code, CFSR,
 * HFSR and, when valid, the fault address. */
void fault_report(const uint32_t *frame, uint32_t exc_return);
__attribute__((noreturn, used, noinline)) void fault_report(const uint32_t *frame, uint32_t exc_return) {
    const volatile uint32_t *scb = (const volatile uint32_t *)0xE000ED00u;
    const uint32_t icsr = scb[0x04 / 4], cfsr = scb[0x28 / 4], hfsr = scb[0x2C / 4];
    sh_str("HardFault: exception ");
    sh_u64(icsr & 0x1FFu);
    sh_str(", pc ");
    sh_hex32(frame[6]);
    sh_str(", lr ");
    sh_hex32(frame[5]);
    sh_str(", CFSR ");
    sh_hex32(cfsr);
    sh_str(", HFSR ");
    sh_hex32(hfsr);
    if (cfsr & (1u << 7)) {
        sh_str(", MMFAR ");
        sh_hex32(scb[0x34 / 4]);
    }
    if (cfsr & (1u << 15)) {
        sh_str(", BFAR ");
        sh_hex32(scb[0x38 / 4]);
    }
    if (cfsr & (1u << 16)) sh_str(" (UDF: a panic in the Rust library, or an undefined instruction)");
    sh_str(", EXC_RETURN ");
    sh_hex32(exc_return);
    sh_line_end();
    sh_exit(0);
}

/* The stacked frame is on MSP or PSP, as EXC_RETURN bit 2 says. */
__attribute__((naked, noreturn)) void hard_fault_handler(void) {
    __asm__ volatile(
        "tst lr, #4\n"
        "ite eq\n"
        "mrseq r0, msp\n"
        "mrsne r0, psp\n"
        "mov r1, lr\n"
        "b fault_report\n");
}

/* NMI, the configurable faults, SVC, PendSV, SysTick: none expected. */
__attribute__((naked, noreturn)) void default_handler(void) {
    __asm__ volatile("b hard_fault_handler\n");
}

typedef void (*vector)(void);

__attribute__((section(".vectors"), used)) static const vector vectors[16] = {
    (vector)(uintptr_t)__stack_top, /* initial MSP */
    reset_handler,
    default_handler,    /* NMI */
    hard_fault_handler, /* HardFault */
    default_handler,    /* MemManage */
    default_handler,    /* BusFault */
    default_handler,    /* UsageFault */
    0,
    0,
    0,
    0,
    default_handler, /* SVCall */
    default_handler, /* DebugMonitor */
    0,
    default_handler, /* PendSV */
    default_handler, /* SysTick */
};
