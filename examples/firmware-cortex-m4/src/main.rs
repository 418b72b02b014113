//! quadsmc-core on a Cortex-M4F, two flights entirely in f32 on the target,
//! under QEMU's `mps2-an386` machine:
//!
//! 1. the paper scenario (Table 3 initial state, sinusoidal disturbances
//!    Δ1..Δ6, helix, PC in robust mode, 20 s at 1 kHz, one RK4 sub-step per
//!    control step), PC's one-rate `step`;
//! 2. PX4's x500 on the paper's helix as a flight stack flies it: the
//!    rigid body with its rotor limits and motor lag, PC with the gains of
//!    the rule (`tuning::scaling`), the position loop at 100 Hz and the
//!    attitude loop at 500 Hz fed from the quaternion and the body rates,
//!    the inputs allocated to the rotors (`control::allocation`) and what
//!    they could not deliver fed back to PC's anti-windup.
//!
//! Prints, via semihosting:
//! * `e_pos t=<s> <m>` and `x500 e_pos t=<s> <m>` at 1, 2, 5, 10 and 20 s
//!   (compared with the host's f32 runs by `check.sh` /
//!   `crates/quadsmc-core/tests/firmware.rs`);
//! * the cost of PC's `step` per control step and of the measurement's
//!   conversion from the gyro's body rates before it, and of the x500's
//!   `position_step`, `attitude_step` and allocation, mean and max, in
//!   instructions (SysTick under `-icount shift=0`, see [`Ticks`]);
//! * the stack high-water mark (the stack is painted before the run);
//! * `size_of` of each controller for f32.
//!
//! Exits with status 0 when both runs converged (|e_pos(20 s)| < 0.1 m and
//! every step finite), 1 otherwise.
#![no_std]
#![no_main]

use core::mem::size_of;

use cortex_m::peripheral::{syst::SystClkSource, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use nalgebra::{Vector3, Vector4};
use panic_semihosting as _;
use quadsmc_core::control::allocation::{Allocated, Allocation};
use quadsmc_core::control::measurement::body_rates;
use quadsmc_core::model::integrator::step_plant;
use quadsmc_core::model::rigid_body::RigidBodyState;
use quadsmc_core::model::vehicle::Vehicle;
use quadsmc_core::tuning::scaling::Scaling;
use quadsmc_core::{
    Actuator, ActuatorSaturation, Asmc32, AttitudeSetpoint, Bsmc32, CascadeOptions, ControlOutput,
    Controller, Helix, Measurement, Mixer, Mode, NoDisturbance, PaperSinusoids, Params, Plant,
    ProposedController, ProposedController32, Px4, Px4Gains, Reference, Sbc32, Se3, Se3Gains,
    State, Trajectory,
};

/// Final position error that counts as converged (m).
const CONVERGED_BOUND: f32 = 0.1;
/// PX4's cascade tracks the x500's helix 0.15–0.2 m behind (its
/// simulator twin: 0.154 m RMS, docs/controllers.md): its bound.
const PX4_TRACKING_BOUND: f32 = 0.3;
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
    countdown(n);
    let after = Ticks::now();
    let ticks = Ticks::elapsed(before, after).max(1);
    ((2 * u64::from(n) * 1000) / u64::from(ticks)) as u32
}

/// `2 * n` instructions: a register-only `subs`/`bne` countdown (`n` ≥ 1).
#[inline(always)]
fn countdown(n: u32) {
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
}

/// A delay of `2 * (k % 20 + 1)` instructions before the `k`-th timed
/// call. One tick is 40 instructions and a control loop repeats almost
/// the same instructions every step, so undithered the SysTick phase at
/// the start of a timed call stays nearly fixed and the mean of the
/// quantised samples is off by up to a tick; shifted through every even
/// phase, the mean is within an instruction of the true count (checked
/// against QEMU's execution log, `tools/profile.py` of the C firmware).
#[inline(always)]
fn dither(k: u32) {
    countdown(k % 20 + 1);
}

/// What turns SysTick samples into instructions: the calibrated
/// instructions per tick and the mean cost of the two reads themselves,
/// both ×1000.
struct Clock {
    milli_insn_per_tick: u64,
    milli_overhead: u64,
}

impl Clock {
    /// Calibrates, then measures the two reads around nothing 2000 times
    /// (dithered like every timed call).
    fn new() -> Self {
        let milli_insn_per_tick = u64::from(calibrate());
        let mut empty = Cost::default();
        for _ in 0..2000 {
            empty.time(|| ());
        }
        let milli_overhead = empty.sum * milli_insn_per_tick / u64::from(empty.calls);
        Self {
            milli_insn_per_tick,
            milli_overhead,
        }
    }

    /// Instructions of `ticks` over `calls` calls, per call, less the
    /// reads' overhead.
    fn per_call(&self, ticks: u64, calls: u32) -> u64 {
        (ticks * self.milli_insn_per_tick / u64::from(calls.max(1)))
            .saturating_sub(self.milli_overhead)
            / 1000
    }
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
    let clock = Clock::new();
    hprintln!(
        "calibration: {}.{:03} instructions per SysTick tick, reads' overhead {}.{:03}",
        clock.milli_insn_per_tick / 1000,
        clock.milli_insn_per_tick % 1000,
        clock.milli_overhead / 1000,
        clock.milli_overhead % 1000
    );

    let vehicle = Vehicle::<f32>::x500();
    let ok = fly(&clock)
        & x500_pc_new(&vehicle).is_some_and(|mut pc| fly_x500(&clock, &mut pc))
        & x500_se3_new(&vehicle).is_some_and(|mut se3| fly_x500(&clock, &mut se3))
        & x500_px4_new(&vehicle).is_some_and(|mut px4| fly_x500(&clock, &mut px4));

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
    hprintln!("size_of::<Se3<f32>>() = {}", size_of::<Se3<f32>>());
    hprintln!("size_of::<Px4<f32>>() = {}", size_of::<Px4<f32>>());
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
fn fly(clock: &Clock) -> bool {
    let params = Params::<f32>::paper();
    let plant = Plant::new(&params);
    let actuator = Actuator::Ideal(Mixer::new(&params));
    let trajectory = Helix::paper();
    let disturbance = PaperSinusoids::paper();
    let Some(mut pc) = pc_new(&params) else {
        hprintln!("PC refused the paper's parameters");
        return false;
    };
    let mut state = State::paper();
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let report_at = [1_000, 2_000, 5_000, 10_000, 20_000];

    let (mut step, mut conversion) = (Cost::default(), Cost::default());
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
        // What a gyro measures, the body rates; turned back into the
        // Euler-angle rates the laws use as a flight stack does, timed
        // apart from the step (the C ABI's `qs_step` does both).
        let gyro = body_rates(&state.att, &state.rate);
        let measurement = conversion.time(|| from_gyro(&state, &gyro));
        let out = step.time(|| pc_step(&mut pc, &measurement, &reference, dt));
        let act = actuator.apply(&out.inputs);
        state = step_plant(&plant, &disturbance, &act, t, &state, dt, 1);
    }
    step.print("pc.step", clock);
    conversion.print("from_body_rates", clock);
    e.is_finite() && e < CONVERGED_BOUND
}

/// Mean and max of timed calls, in SysTick ticks.
#[derive(Default)]
struct Cost {
    sum: u64,
    max: u32,
    calls: u32,
}

impl Cost {
    /// Times `f` (dithered by the number of calls so far).
    #[inline(always)]
    fn time<R>(&mut self, f: impl FnOnce() -> R) -> R {
        dither(self.calls);
        let before = Ticks::now();
        let r = f();
        let after = Ticks::now();
        let ticks = Ticks::elapsed(before, after);
        self.sum += u64::from(ticks);
        self.max = self.max.max(ticks);
        self.calls += 1;
        r
    }

    /// `<name>: mean <n> instructions/call, max <n> (SysTick ticks: sum
    /// <n>, max <n>, over <n> calls)`.
    fn print(&self, name: &str, clock: &Clock) {
        hprintln!(
            "{}: mean {} instructions/call, max {} (SysTick ticks: sum {}, max {}, over {} calls)",
            name,
            clock.per_call(self.sum, self.calls),
            clock.per_call(u64::from(self.max), 1),
            self.sum,
            self.max,
            self.calls
        );
    }
}

/// A controller's two loops as the x500 flight calls them: each kind's
/// out of line in its own functions, for `check.sh`'s flash attribution.
trait X500Loops {
    /// The prefix of the flight's printed errors.
    const FLIGHT: &'static str;
    /// The names of its timed calls: position loop, attitude loop,
    /// allocation.
    const TIMED: [&'static str; 3];
    /// The final error within which the flight counts as converged (m).
    const BOUND: f32 = CONVERGED_BOUND;
    fn position(
        &mut self,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32>;
    fn attitude(
        &mut self,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32>;
    fn saturation(&mut self, s: ActuatorSaturation);
}

impl X500Loops for ProposedController32 {
    const FLIGHT: &'static str = "x500";
    const TIMED: [&'static str; 3] = [
        "x500 pc.position_step (100 Hz)",
        "x500 pc.attitude_step (500 Hz)",
        "x500 allocation (500 Hz)",
    ];
    fn position(
        &mut self,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32> {
        pc_position_step(self, m, r, dt)
    }
    fn attitude(
        &mut self,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        pc_attitude_step(self, m, sp, dt)
    }
    fn saturation(&mut self, s: ActuatorSaturation) {
        self.set_actuator_saturation(s);
    }
}

impl X500Loops for Se3<f32> {
    const FLIGHT: &'static str = "x500-se3";
    const TIMED: [&'static str; 3] = [
        "x500 se3.position_step (100 Hz)",
        "x500 se3.attitude_step (500 Hz)",
        "x500-se3 allocation (500 Hz)",
    ];
    fn position(
        &mut self,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32> {
        se3_position_step(self, m, r, dt)
    }
    fn attitude(
        &mut self,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        se3_attitude_step(self, m, sp, dt)
    }
    fn saturation(&mut self, s: ActuatorSaturation) {
        self.set_actuator_saturation(s);
    }
}

impl X500Loops for Px4<f32> {
    const FLIGHT: &'static str = "x500-px4";
    const TIMED: [&'static str; 3] = [
        "x500 px4.position_step (100 Hz)",
        "x500 px4.attitude_step (500 Hz)",
        "x500-px4 allocation (500 Hz)",
    ];
    const BOUND: f32 = PX4_TRACKING_BOUND;
    fn position(
        &mut self,
        m: &Measurement<f32>,
        r: &Reference<f32>,
        dt: f32,
    ) -> AttitudeSetpoint<f32> {
        px4_position_step(self, m, r, dt)
    }
    fn attitude(
        &mut self,
        m: &Measurement<f32>,
        sp: &AttitudeSetpoint<f32>,
        dt: f32,
    ) -> ControlOutput<f32> {
        px4_attitude_step(self, m, sp, dt)
    }
    fn saturation(&mut self, s: ActuatorSaturation) {
        self.set_actuator_saturation(s);
    }
}

/// The x500 on the paper's helix, two loop rates, rigid body, in f32, with
/// `controller`, its lines named by [`X500Loops::FLIGHT`] and
/// [`X500Loops::TIMED`] (the host's twin: `host_f32_x500_errors` in
/// `tests/firmware.rs`). Returns whether it converged.
fn fly_x500<C: X500Loops>(clock: &Clock, controller: &mut C) -> bool {
    let vehicle = Vehicle::<f32>::x500();
    let (Ok(body), Some(allocation)) = (
        vehicle.rigid_body(),
        Allocation::new(&vehicle.params, vehicle.frame),
    ) else {
        hprintln!("the x500 preset was refused");
        return false;
    };
    let flight = C::FLIGHT;
    let trajectory = Helix::paper();
    let hover = vehicle.params.hover_speed();
    let mut state = RigidBodyState::at_rest(trajectory.reference(0.0).pos, Vector4::repeat(hover));
    let dt = 1e-3_f32;
    let steps: u32 = 20_000;
    let report_at = [1_000, 2_000, 5_000, 10_000, 20_000];
    let (mut position, mut attitude, mut allocate) =
        (Cost::default(), Cost::default(), Cost::default());
    let mut setpoint = AttitudeSetpoint::safe(vehicle.params.weight(), 0.0);
    let mut speeds = Vector4::repeat(hover);
    let mut e = f32::NAN;
    for k in 0..=steps {
        let t = k as f32 * dt;
        let reference = trajectory.reference(t);
        if report_at.contains(&k) {
            e = (state.pos - reference.pos).norm();
            let (whole, frac) = split(e);
            hprintln!("{} e_pos t={} {}.{:06}", flight, k / 1000, whole, frac);
        }
        if !state.is_finite() {
            hprintln!("{} diverged at step {}", flight, k);
            return false;
        }
        if k == steps {
            break;
        }
        let m = Measurement::from_quaternion(state.pos, state.vel, &state.att, state.rate);
        if k % 10 == 0 {
            setpoint = position.time(|| controller.position(&m, &reference, 10.0 * dt));
        }
        if k % 2 == 0 {
            let out = attitude.time(|| controller.attitude(&m, &setpoint, 2.0 * dt));
            let allocated = allocate.time(|| allocate_x500(&allocation, &out.inputs));
            controller.saturation(allocated.saturation());
            speeds = allocated.speeds;
        }
        state = body.step(&NoDisturbance, &speeds, t, &state, dt, 1);
    }
    let [p, a, l] = C::TIMED;
    position.print(p, clock);
    attitude.print(a, clock);
    allocate.print(l, clock);
    e.is_finite() && e < C::BOUND
}

/// PC for the x500 by the gain rule at 100/500 Hz, out of line for
/// `check.sh`'s flash attribution.
#[inline(never)]
fn x500_pc_new(vehicle: &Vehicle<f32>) -> Option<ProposedController32> {
    let scaling = Scaling::new(vehicle, 100.0, 500.0).ok()?;
    scaling
        .proposed_controller(&vehicle.params, Mode::Robust)
        .ok()
}

/// SE3 for the x500 with RotorPy's gains (which the gain rule keeps) and
/// the rule's options (the rotors' limits, the frame), out of line for
/// `check.sh`'s flash attribution.
#[inline(never)]
fn x500_se3_new(vehicle: &Vehicle<f32>) -> Option<Se3<f32>> {
    let scaling = Scaling::new(vehicle, 100.0, 500.0).ok()?;
    let options = scaling.options(&CascadeOptions::for_params(&vehicle.params));
    Se3::new(&vehicle.params, Se3Gains::rotorpy(), options).ok()
}

/// PX4's cascade for the x500 with PX4's defaults (which the gain rule
/// keeps) and the rule's options, out of line for `check.sh`'s flash
/// attribution.
#[inline(never)]
fn x500_px4_new(vehicle: &Vehicle<f32>) -> Option<Px4<f32>> {
    let scaling = Scaling::new(vehicle, 100.0, 500.0).ok()?;
    let options = scaling.options(&CascadeOptions::for_params(&vehicle.params));
    Px4::new(&vehicle.params, Px4Gains::default(), options).ok()
}

/// PX4's position loop (mc_pos_control), out of line.
#[inline(never)]
fn px4_position_step(
    px4: &mut Px4<f32>,
    m: &Measurement<f32>,
    reference: &Reference<f32>,
    dt: f32,
) -> AttitudeSetpoint<f32> {
    px4.position_step(m, reference, dt)
}

/// PX4's attitude and rate loops (mc_att_control, mc_rate_control), out
/// of line.
#[inline(never)]
fn px4_attitude_step(
    px4: &mut Px4<f32>,
    m: &Measurement<f32>,
    setpoint: &AttitudeSetpoint<f32>,
    dt: f32,
) -> ControlOutput<f32> {
    px4.attitude_step(m, setpoint, dt)
}

/// SE3's position loop, out of line.
#[inline(never)]
fn se3_position_step(
    se3: &mut Se3<f32>,
    m: &Measurement<f32>,
    reference: &Reference<f32>,
    dt: f32,
) -> AttitudeSetpoint<f32> {
    se3.position_step(m, reference, dt)
}

/// SE3's attitude loop, out of line.
#[inline(never)]
fn se3_attitude_step(
    se3: &mut Se3<f32>,
    m: &Measurement<f32>,
    setpoint: &AttitudeSetpoint<f32>,
    dt: f32,
) -> ControlOutput<f32> {
    se3.attitude_step(m, setpoint, dt)
}

/// PC's position loop, out of line (flash attribution, one call timed).
#[inline(never)]
fn pc_position_step(
    pc: &mut ProposedController32,
    m: &Measurement<f32>,
    reference: &Reference<f32>,
    dt: f32,
) -> AttitudeSetpoint<f32> {
    pc.position_step(m, reference, dt)
}

/// PC's attitude loop, out of line.
#[inline(never)]
fn pc_attitude_step(
    pc: &mut ProposedController32,
    m: &Measurement<f32>,
    setpoint: &AttitudeSetpoint<f32>,
    dt: f32,
) -> ControlOutput<f32> {
    pc.attitude_step(m, setpoint, dt)
}

/// The allocation to the x500's rotors, out of line.
#[inline(never)]
fn allocate_x500(allocation: &Allocation<f32>, inputs: &Vector4<f32>) -> Allocated<f32> {
    allocation.allocate(inputs)
}

/// The controller's construction, kept out of line so that `check.sh` can
/// attribute its flash (`llvm-nm -S`).
#[inline(never)]
fn pc_new(params: &Params<f32>) -> Option<ProposedController32> {
    ProposedController::paper(params, Mode::Robust).ok()
}

/// The measurement of `state` as a flight stack has it, from the gyro's
/// body rates (`Measurement::from_body_rates`: W(φ, θ)·ω), kept out of
/// line so that its cost is that of one call.
#[inline(never)]
fn from_gyro(state: &State<f32>, gyro: &Vector3<f32>) -> Measurement<f32> {
    Measurement::from_body_rates(state.pos, state.vel, state.att, *gyro)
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
