//! quadsmc-core on a Cortex-M4F: the paper scenario (Table 3 initial state,
//! sinusoidal disturbances Δ1..Δ6, helix, PC in robust mode, 20 s at 1 kHz,
//! one RK4 sub-step per control step) flown entirely in f32 on the target,
//! under QEMU's `mps2-an386` machine.
//!
//! Prints, via semihosting:
//! * `e_pos t=<s> <m>` at 1, 2, 5, 10 and 20 s (compared with the host's f32
//!   run by `check.sh` / `crates/quadsmc-core/tests/firmware.rs`);
//! * the cost of `Controller::step` of PC per control step, mean and
//!   max, in instructions (SysTick under `-icount shift=0`, see [`Ticks`]);
//! * the stack high-water mark (the stack is painted before the run);
//! * `size_of` of each controller for f32.
//!
//! Exits with status 0 when the run converged (|e_pos(20 s)| < 0.1 m and
//! every step finite), 1 otherwise.
#![no_std]
#![no_main]

use core::mem::size_of;

use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use nalgebra::Vector3;
use panic_semihosting as _;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::{
    Actuator, Asmc32, Bsmc32, ControlOutput, Controller, Helix, Measurement, Mixer,
    PaperSinusoids, Params, PcMode, Plant, ProposedController, ProposedController32, Reference,
    Sbc32, State, Trajectory,
};

/// Final position error that counts as converged (m).
const CONVERGED_BOUND: f32 = 0.1;
/// Stack paint pattern.
const PAINT: u32 = 0xDEAD_BEEF;

/// SysTick as a down-counter on the processor clock (25 MHz on mps2-an386).
///
/// Under `-icount shift=0` QEMU advances virtual time by 1 ns per executed
/// instruction, so one SysTick tick is `1e9 / 25e6 = 40` instructions. The
/// ratio is not assumed: [`calibrate`] measures it on a loop of known
/// instruction count.
struct Ticks;

impl Ticks {
    const RELOAD: u32 = 0x00FF_FFFF;

    fn start(syst: &mut SYST) {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(Self::RELOAD);
        syst.clear_current();
        syst.enable_counter();
    }

    #[inline(always)]
    fn now() -> u32 {
        SYST::get_current()
    }

    /// Ticks elapsed from `before` to `after` (a down-counter, 24 bits).
    #[inline(always)]
    fn elapsed(before: u32, after: u32) -> u32 {
        before.wrapping_sub(after) & Self::RELOAD
    }
}

/// Instructions per SysTick tick, times 1000, measured on `2 * n`
/// instructions (a `subs`/`bne` loop).
fn calibrate() -> u32 {
    let n: u32 = 200_000;
    let before = Ticks::now();
    // SAFETY: a register-only countdown loop, no memory access.
    unsafe {
        core::arch::asm!(
            "1:",
            "subs {0}, {0}, #1",
            "bne 1b",
            inout(reg) n => _,
            options(nomem, nostack),
        );
    }
    let after = Ticks::now();
    let ticks = Ticks::elapsed(before, after).max(1);
    ((2 * u64::from(n) * 1000) / u64::from(ticks)) as u32
}

extern "C" {
    /// Start of the (unused) heap = end of .bss/.uninit (cortex-m-rt).
    static mut __sheap: u32;
    /// Initial stack pointer, top of RAM (cortex-m-rt).
    static _stack_start: u32;
}

/// Fills the RAM between the end of the static data and (a margin below)
/// the current stack pointer with [`PAINT`]. Returns the painted range.
fn paint_stack() -> (usize, usize) {
    let lo = core::ptr::addr_of_mut!(__sheap) as usize;
    let sp = cortex_m::register::msp::read() as usize;
    let hi = (sp - 256) & !3;
    let mut p = lo;
    while p < hi {
        // SAFETY: [lo, hi) lies between the end of .bss and the live stack
        // (256 bytes below this frame's SP), RAM nobody else uses.
        unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
    (lo, hi)
}

/// Bytes of stack used so far: from the top of RAM down to the lowest word
/// that no longer holds the paint.
fn stack_high_water(lo: usize, hi: usize) -> usize {
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let mut p = lo;
    // SAFETY: reads of painted RAM, word aligned, inside [lo, hi).
    while p < hi && unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    top - p
}

#[entry]
fn main() -> ! {
    let (lo, hi) = paint_stack();
    let Some(mut cp) = cortex_m::Peripherals::take() else {
        debug::exit(debug::EXIT_FAILURE);
        loop {
            cortex_m::asm::wfi();
        }
    };
    Ticks::start(&mut cp.SYST);
    let milli_insn_per_tick = calibrate();
    hprintln!(
        "calibration: {}.{:03} instructions per SysTick tick",
        milli_insn_per_tick / 1000,
        milli_insn_per_tick % 1000
    );

    let ok = fly(milli_insn_per_tick);

    let used = stack_high_water(lo, hi);
    hprintln!(
        "stack high-water mark: {} bytes (painted {} bytes)",
        used,
        hi - lo
    );
    hprintln!(
        "size_of::<ProposedController32>() = {}",
        size_of::<ProposedController32>()
    );
    hprintln!("size_of::<Sbc32>() = {}", size_of::<Sbc32>());
    hprintln!("size_of::<Bsmc32>() = {}", size_of::<Bsmc32>());
    hprintln!("size_of::<Asmc32>() = {}", size_of::<Asmc32>());
    hprintln!("result: {}", if ok { "converged" } else { "FAILED" });
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::wfi();
    }
}

/// The paper scenario in f32. Returns whether it converged.
fn fly(milli_insn_per_tick: u32) -> bool {
    let params = Params::<f32>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let trajectory = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let Some(mut pc) = pc_new(&params) else {
        hprintln!("PC refused the paper's parameters");
        return false;
    };
    let mut state = State {
        pos: Vector3::new(0.5, 0.5, 0.0),
        att: Vector3::new(0.05, 0.05, 0.05),
        vel: Vector3::new(0.0, 0.0, 0.01),
        rate: Vector3::zeros(),
    };
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let report_at = [1_000, 2_000, 5_000, 10_000, 20_000];

    // Overhead of the two SysTick reads themselves, subtracted below.
    let b = Ticks::now();
    let a = Ticks::now();
    let overhead = Ticks::elapsed(b, a);

    let (mut sum, mut max) = (0_u64, 0_u32);
    let mut e = f32::NAN;
    for k in 0..=steps {
        let t = k as f32 * dt;
        let reference = trajectory.reference(t);
        if report_at.contains(&k) {
            e = (state.pos - reference.pos).norm();
            let (whole, frac) = split(e);
            hprintln!("e_pos t={} {}.{:06}", k / 1000, whole, frac);
        }
        if !state.is_finite() || state.att.x.abs().max(state.att.y.abs()) > 1.5 {
            hprintln!("diverged at step {}", k);
            return false;
        }
        if k == steps {
            break;
        }
        let measurement = Measurement::from_state(&state);
        let before = Ticks::now();
        let out = pc_step(&mut pc, &measurement, &reference, dt);
        let after = Ticks::now();
        let ticks = Ticks::elapsed(before, after).saturating_sub(overhead);
        sum += u64::from(ticks);
        max = max.max(ticks);
        let act = actuator.apply(&out.inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, 1);
    }
    let scale = u64::from(milli_insn_per_tick);
    let mean_insn = sum * scale / u64::from(steps) / 1000;
    let max_insn = u64::from(max) * scale / 1000;
    hprintln!(
        "pc.step: mean {} instructions/step, max {} (SysTick ticks: sum {}, max {}, over {} steps)",
        mean_insn,
        max_insn,
        sum,
        max,
        steps
    );
    e.is_finite() && e < CONVERGED_BOUND
}

/// The controller's construction, kept out of line so that `check.sh` can
/// attribute its flash (`llvm-nm -S`).
#[inline(never)]
fn pc_new(params: &Params<f32>) -> Option<ProposedController32> {
    ProposedController::paper(params, PcMode::Robust).ok()
}

/// One PC control step, kept out of line so that `check.sh` can attribute
/// the controller's flash (`llvm-nm -S`) and so that the measured cost is
/// that of one call.
#[inline(never)]
fn pc_step(
    pc: &mut ProposedController32,
    measurement: &Measurement<f32>,
    reference: &Reference<f32>,
    dt: f32,
) -> ControlOutput<f32> {
    pc.step(measurement, reference, dt)
}

/// `x >= 0` as whole part and millionths, printed without f32 formatting.
fn split(x: f32) -> (u32, u32) {
    let micro = (x * 1.0e6 + 0.5) as u64;
    ((micro / 1_000_000) as u32, (micro % 1_000_000) as u32)
}
