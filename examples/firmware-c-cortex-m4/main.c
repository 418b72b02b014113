/* The paper scenario flown through quadsmc's C ABI on an emulated
 * Cortex-M4F (QEMU mps2-an386, -icount shift=0), all in float: PC in
 * robust mode behind `qs_step` at 1 kHz (the one-rate step, Euler angles
 * and gyro rates in, thrust and body torques out), the plant of
 * tests/c/paper_plant.c (the paper's equations, one RK4 step a
 * millisecond, Table 3's initial state, helix, sinusoidal disturbances),
 * 20 s. The C twin of the Rust firmware's paper flight
 * (examples/firmware-cortex-m4/src/main.rs), measured the same way.
 *
 * Prints, through semihosting:
 *   calibration: <n.nnn> instructions per SysTick tick
 *   e_pos t=<s> <m>                      at 1, 2, 5, 10 and 20 s
 *   qs_step: mean <n> instructions/step, max <n> (SysTick ticks: ...)
 *   stack high-water mark: <n> bytes (painted <n> bytes); ... set-up, flight
 *                                        (the stack is painted before each)
 *   sizeof(qs_controller) = 1024
 *   result: converged | FAILED
 * and exits 0 when |e_pos(20 s)| < 0.1 m (every step QS_OK, the state
 * finite), 1 otherwise. */
#include <math.h>
#include <stdint.h>

#include "paper_plant.h"
#include "quadsmc.h"
#include "semihosting.h"

/* Final position error that counts as converged (m). */
#define CONVERGED_BOUND 0.1f
/* Control steps flown: 20 s at 1 kHz (-DFLIGHT_STEPS=N for a shorter run). */
#ifndef FLIGHT_STEPS
#define FLIGHT_STEPS 20000u
#endif
/* Stack paint pattern. */
#define PAINT 0xDEADBEEFu

/* SysTick, a 24-bit down-counter on the processor clock (25 MHz on
 * mps2-an386). Under -icount shift=0 QEMU advances virtual time by 1 ns
 * per instruction, so a tick is 40 instructions; calibrate() measures the
 * ratio on a loop of known length rather than assuming it (as the Rust
 * firmware's Ticks/calibrate). */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_RELOAD 0x00FFFFFFu

static void ticks_start(void) {
    SYST_CSR = 1u << 2; /* CLKSOURCE = processor clock, counter off */
    SYST_RVR = SYST_RELOAD;
    SYST_CVR = 0u; /* clears the counter */
    SYST_CSR = (1u << 2) | 1u;
}

static inline uint32_t ticks_now(void) { return SYST_CVR; }

/* Ticks from `before` to `after` (a down-counter, 24 bits). */
static inline uint32_t ticks_elapsed(uint32_t before, uint32_t after) {
    return (before - after) & SYST_RELOAD;
}

/* 2 n instructions: a register-only subs/bne countdown (n >= 1). */
static inline void countdown(uint32_t n) {
    __asm__ volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

/* Instructions per SysTick tick, times 1000, measured on 2 n instructions
 * (a subs/bne loop). */
static uint32_t calibrate(void) {
    uint32_t n = 200000u;
    const uint32_t before = ticks_now();
    countdown(n);
    const uint32_t after = ticks_now();
    uint32_t ticks = ticks_elapsed(before, after);
    if (ticks == 0u) ticks = 1u;
    return (uint32_t)(2u * 200000ull * 1000u / ticks);
}

extern uint32_t __bss_end[];  /* end of the static data (the linker script) */
extern uint32_t __stack_top[]; /* initial stack pointer, top of RAM */

static uintptr_t paint_lo, paint_hi;

/* Fills the RAM from the end of .bss to 256 bytes below the current stack
 * pointer with PAINT. */
__attribute__((noinline)) static void paint_stack(void) {
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    paint_lo = (uintptr_t)__bss_end;
    paint_hi = (sp - 256u) & ~(uintptr_t)3u;
    for (uintptr_t p = paint_lo; p < paint_hi; p += 4u) *(volatile uint32_t *)p = PAINT;
}

/* Bytes of stack used so far: from the top of RAM down to the lowest word
 * that no longer holds the paint. */
static uint32_t stack_high_water(void) {
    uintptr_t p = paint_lo;
    while (p < paint_hi && *(volatile const uint32_t *)p == PAINT) p += 4u;
    return (uint32_t)((uintptr_t)__stack_top - p);
}

static int report_failure(const char *what, qs_status status, const qs_error *e) {
    sh_str(what);
    sh_str(": ");
    sh_str(qs_status_name((int32_t)status));
    sh_str(" (");
    sh_str(e->argument ? e->argument : "?");
    sh_str(".");
    sh_str(e->field ? e->field : "?");
    sh_str(": ");
    sh_str(e->message ? e->message : "?");
    sh_str(")");
    sh_line_end();
    return 0;
}

/* A delay of 2 (k % 20 + 1) instructions before the k-th timed call, as the
 * Rust firmware's dither: a tick is 40 instructions and the flight repeats
 * nearly the same instructions every step, so undithered the SysTick phase
 * at the start of a timed call stays nearly fixed and the mean of the
 * quantised samples is off by up to a tick; run through every even phase,
 * the mean is within an instruction of the true count (tools/profile.py
 * counts it from QEMU's execution log). */
static inline void dither(uint32_t k) { countdown(k % 20u + 1u); }

/* The two SysTick reads around nothing, the k-th time: their ticks. */
__attribute__((noinline)) static uint32_t timed_nothing(uint32_t k) {
    dither(k);
    const uint32_t before = ticks_now();
    const uint32_t after = ticks_now();
    return ticks_elapsed(before, after);
}

/* The mean cost of the two reads, in instructions times 1000, over 2000
 * dithered samples: subtracted from the means below. */
static uint64_t milli_read_overhead(uint32_t milli_insn_per_tick) {
    uint64_t sum = 0u;
    for (uint32_t k = 0u; k < 2000u; ++k) sum += timed_nothing(k);
    return sum * milli_insn_per_tick / 2000u;
}

/* The k-th timed qs_step, out of line like the Rust firmware's pc_step:
 * the measurement and reference are complete in memory before the first
 * SysTick read. Returns the status; `*ticks` the ticks it took. */
__attribute__((noinline)) static qs_status timed_step(qs_controller *c, const qs_measurement *m,
                                                      const qs_reference *r, float dt, qs_output *o,
                                                      qs_error *e, uint32_t k, uint32_t *ticks) {
    dither(k);
    const uint32_t before = ticks_now();
    const qs_status st = qs_step(c, m, r, dt, o, e);
    const uint32_t after = ticks_now();
    *ticks = ticks_elapsed(before, after);
    return st;
}

/* Instructions per call of `ticks` over `calls` calls, less the reads'
 * `milli_overhead`. */
static uint64_t per_call(uint64_t ticks, uint32_t calls, uint32_t milli_insn_per_tick,
                         uint64_t milli_overhead) {
    const uint64_t milli = ticks * milli_insn_per_tick / calls;
    return (milli > milli_overhead ? milli - milli_overhead : 0u) / 1000u;
}

static int state_is_finite(const paper_state *s) {
    for (int i = 0; i < 3; ++i) {
        if (!isfinite(s->pos[i]) || !isfinite(s->att[i]) || !isfinite(s->vel[i]) ||
            !isfinite(s->rate[i]))
            return 0;
    }
    return 1;
}

static qs_controller pc; /* static: zeroed, 8-aligned, no heap */
static uint32_t stack_setup, stack_flight;

/* The paper scenario; 1 when it converged. */
static int fly(uint32_t milli_insn_per_tick) {
    qs_params params;
    qs_gains gains;
    qs_limits limits;
    qs_error e = {0};
    qs_status st;
    if ((st = qs_params_paper(&params)) != QS_OK) return report_failure("qs_params_paper", st, &e);
    if ((st = qs_gains_paper(&gains)) != QS_OK) return report_failure("qs_gains_paper", st, &e);
    if ((st = qs_limits_for_params(&params, &limits, &e)) != QS_OK)
        return report_failure("qs_limits_for_params", st, &e);
    st = qs_controller_init(&pc, QS_KIND_PC, QS_MODE_ROBUST, &params, &gains, &limits, &e);
    if (st != QS_OK) return report_failure("qs_controller_init", st, &e);
    /* The set-up's stack (qs_controller_init builds the controller on the
     * stack), then the paint renewed for the flight's own. */
    stack_setup = stack_high_water();
    paint_stack();

    paper_state state = paper_initial_state();
    const float dt = 1e-3f;
    const uint32_t steps = FLIGHT_STEPS;
    static const uint32_t report_at[] = {1000u, 2000u, 5000u, 10000u, 20000u};

    const uint64_t milli_overhead = milli_read_overhead(milli_insn_per_tick);

    uint64_t sum = 0u;
    uint32_t max = 0u;
    float err = NAN;
    for (uint32_t k = 0u; k <= steps; ++k) {
        const float t = (float)k * dt;
        const qs_reference ref = paper_helix(t);
        for (unsigned i = 0u; i < sizeof report_at / sizeof report_at[0]; ++i) {
            if (k == report_at[i]) {
                const float ex = state.pos[0] - ref.pos[0], ey = state.pos[1] - ref.pos[1];
                const float ez = state.pos[2] - ref.pos[2];
                err = sqrtf(ex * ex + ey * ey + ez * ez);
                sh_str("e_pos t=");
                sh_u64(k / 1000u);
                sh_str(" ");
                sh_micro(err);
                sh_line_end();
            }
        }
        if (!state_is_finite(&state) || fmaxf(fabsf(state.att[0]), fabsf(state.att[1])) > 1.5f) {
            sh_str("diverged at step ");
            sh_u64(k);
            sh_line_end();
            return 0;
        }
        if (k == steps) break;
        const qs_measurement m = paper_measurement(&state, QS_ATTITUDE_EULER);
        qs_output o;
        uint32_t ticks;
        st = timed_step(&pc, &m, &ref, dt, &o, &e, k, &ticks);
        if (st != QS_OK) return report_failure("qs_step", st, &e);
        sum += ticks;
        if (ticks > max) max = ticks;
        paper_plant_step(&params, o.thrust, o.torque, t, dt, &state);
    }
    sh_str("qs_step: mean ");
    sh_u64(per_call(sum, steps, milli_insn_per_tick, milli_overhead));
    sh_str(" instructions/call, max ");
    sh_u64(per_call(max, 1u, milli_insn_per_tick, milli_overhead));
    sh_str(" (reads' overhead ");
    sh_u64(milli_overhead / 1000u);
    sh_str(".");
    sh_u64(milli_overhead % 1000u / 100u);
    sh_str(" subtracted; SysTick ticks: sum ");
    sh_u64(sum);
    sh_str(", max ");
    sh_u64(max);
    sh_str(", over ");
    sh_u64(steps);
    sh_str(" calls)");
    sh_line_end();
    stack_flight = stack_high_water();
    return isfinite(err) && err < CONVERGED_BOUND;
}

int main(void) {
    paint_stack();
    ticks_start();
    const uint32_t milli_insn_per_tick = calibrate();
    sh_str("calibration: ");
    sh_u64(milli_insn_per_tick / 1000u);
    sh_str(".");
    sh_u64(milli_insn_per_tick % 1000u / 100u);
    sh_u64(milli_insn_per_tick % 100u / 10u);
    sh_u64(milli_insn_per_tick % 10u);
    sh_str(" instructions per SysTick tick");
    sh_line_end();

    const int ok = fly(milli_insn_per_tick);

    uint32_t used = stack_high_water();
    if (stack_setup > used) used = stack_setup;
    sh_str("stack high-water mark: ");
    sh_u64(used);
    sh_str(" bytes (painted ");
    sh_u64(paint_hi - paint_lo);
    sh_str(" bytes); qs_controller_init and the set-up ");
    sh_u64(stack_setup);
    sh_str(", the flight (qs_step, the plant) ");
    sh_u64(stack_flight);
    sh_line_end();
    sh_str("sizeof(qs_controller) = ");
    sh_u64(sizeof(qs_controller));
    sh_line_end();
    sh_str(ok ? "result: converged" : "result: FAILED");
    sh_line_end();
    return ok ? 0 : 1;
}
