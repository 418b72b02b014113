//! The numbers of a run: its status and its metrics, taken online from
//! every control step ([`Metrics`]) with the windows of the scenario's
//! [`MetricSettings`], and the table of the metrics ([`METRICS`]): each
//! one's key, labels, unit, definition, window and value, which the
//! comparison, the command line's tables, the Monte Carlo columns and
//! statistics ([`BATCH_METRICS`]) and Python all read.
//!
//! A metric added later is, in this file, its [`Summary`] field, its
//! accumulator in [`Metrics`] (from [`crate::online`] when it needs a new
//! kind), its [`Metric`] and its place in [`METRICS`] (and in
//! [`BATCH_METRICS`] to be in Monte Carlo batches).

use std::collections::BTreeMap;

use serde::Serialize;

use crate::chattering::SegmentedShare;
use crate::online::{IntegralOfSquare, Lost, MaxAbs, Overshoot, Rms, Settling, TotalVariation};
use crate::scenario::MetricSettings;
use crate::status::{Outcome, Status};

/// Status and metrics of one run (the keys of `quadsmc run --json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// `completed`, `lost` or `diverged` ([`Outcome`]).
    pub status: &'static str,
    /// True when the run stopped early.
    pub diverged: bool,
    /// When it stopped (s), if it did.
    pub diverged_at_s: Option<f64>,
    /// Why it stopped, if it did.
    pub divergence_reason: Option<&'static str>,
    /// True when the flight was lost (and did not diverge).
    pub lost: bool,
    /// When it was lost (s): the end of the first stretch of
    /// `lost_after_s` above the bound.
    pub lost_at_s: Option<f64>,
    /// Control steps measured (one sample of every metric each).
    pub samples: usize,
    /// Control steps at which the controller flew its safe output (hover
    /// thrust, no torque: its input was unusable, or its laws' output was
    /// not finite), the trace's `invalid_input` column.
    pub safe_output_steps: usize,
    /// First time after which ‖e_pos‖ stays within 5 % of its initial value (s).
    pub settling_time_s: Option<f64>,
    /// First time after which ‖e_pos‖ stays within the fixed band `band_m` (s).
    pub settling_time_band_s: Option<f64>,
    /// The band of `settling_time_band_s` (m).
    pub band_m: f64,
    /// RMS of ‖e_pos‖ over t ≥ transient_s (m); `None` (JSON `null`) when
    /// the run ends before transient_s, as every windowed metric below.
    pub rms_position_error_m: Option<f64>,
    /// Max of ‖e_pos‖ over t ≥ transient_s (m).
    pub max_position_error_m: Option<f64>,
    /// Largest overshoot past zero of eφ, eθ, eψ (rad), see [`crate::record::overshoot`].
    pub attitude_overshoot_rad: f64,
    /// Largest |eφ|, |eθ|, |eψ| over the whole run (rad).
    pub attitude_error_peak_rad: f64,
    /// Largest share, over u1..u4, of input power above the cut-off frequency,
    /// over t ≥ transient_s, estimated segment by segment
    /// ([`crate::chattering`]; 0 = smooth, 1 = all chatter).
    pub chattering_index: Option<f64>,
    /// Total variation per second of u1..u4 over t ≥ transient_s (N/s, N/s, N/s, N·m/s).
    pub input_total_variation: [Option<f64>; 4],
    /// RMS of ‖e_pos‖ over t ≥ steady_state_s, where only the disturbance drives it (m).
    pub disturbance_rejection_rms_m: Option<f64>,
    /// What the run was too short to measure, if anything: the windows
    /// that hold no sample.
    pub short_of_windows: Option<String>,
    /// ∫ (u1 − m·g)² + u2² + u3² + u4² dt over the run (mixed units, relative use).
    pub control_effort: f64,
    /// ‖e_pos‖ at the last sample (m).
    pub final_position_error_m: f64,
    /// Largest tilt of the thrust axis from vertical over the run (deg).
    pub max_tilt_deg: f64,
    /// Share of the control steps at which the rotors could not deliver
    /// the inputs: commanded speeds outside [Ω_min, Ω_max] (on the ideal
    /// actuator too, which delivers them all the same), or the allocation
    /// desaturating.
    pub rotor_limit_share: f64,
    /// The controller's estimates at the end.
    pub final_estimates: BTreeMap<String, f64>,
}

/// What the metrics read from one control step.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Position error ‖ξ − ξ_d‖ (m).
    pub pos_error: f64,
    /// Attitude errors Θ − Θ_d (rad), per axis.
    pub att_error: [f64; 3],
    /// Commanded inputs u1..u4.
    pub inputs: [f64; 4],
    /// Tilt of the thrust axis from vertical, acos(cos φ·cos θ) (rad).
    pub tilt: f64,
    /// Whether the rotors could not deliver the inputs (see
    /// [`crate::body::Rotors::limited`]).
    pub rotor_limited: bool,
    /// Whether the controller flew its safe output.
    pub safe_output: bool,
}

/// The metrics of a run, taken one control step at a time
/// ([`crate::online`], [`crate::chattering`]): memory fixed when it is
/// made, whatever the run's length.
pub struct Metrics {
    settings: MetricSettings,
    weight: f64,
    samples: usize,
    settling: Settling,
    settling_band: Settling,
    rms: Rms,
    max: MaxAbs,
    rejection: Rms,
    overshoot: [Overshoot; 3],
    attitude_peak: [MaxAbs; 3],
    chattering: SegmentedShare<4>,
    variation: [TotalVariation; 4],
    effort: IntegralOfSquare,
    last_pos_error: f64,
    max_tilt: f64,
    rotor_limited: usize,
    safe_outputs: usize,
    lost: Lost,
}

impl Metrics {
    /// The metrics of `settings` for a vehicle of weight m·g = `weight`
    /// (N), sampled at `sample_rate_hz`.
    pub fn new(settings: &MetricSettings, weight: f64, sample_rate_hz: f64) -> Self {
        let after = settings.transient_s;
        let segment = (settings.chattering_segment_s * sample_rate_hz).round() as usize;
        Self {
            settings: *settings,
            weight,
            samples: 0,
            settling: Settling::within_fraction(0.05),
            settling_band: Settling::within(settings.band_m),
            rms: Rms::between(after, f64::INFINITY),
            max: MaxAbs::after(after),
            rejection: Rms::between(settings.steady_state_s, f64::INFINITY),
            overshoot: [Overshoot::default(); 3],
            attitude_peak: [MaxAbs::after(f64::NEG_INFINITY); 3],
            chattering: SegmentedShare::new(
                after,
                sample_rate_hz,
                settings.chattering_cutoff_hz,
                segment,
            ),
            variation: [TotalVariation::after(after); 4],
            effort: IntegralOfSquare::default(),
            last_pos_error: f64::NAN,
            max_tilt: 0.0,
            rotor_limited: 0,
            safe_outputs: 0,
            lost: Lost::after(after, settings.lost_error_m, settings.lost_after_s),
        }
    }

    /// Takes one control step's sample; samples come in time order.
    pub fn sample(&mut self, s: &Sample) {
        let t = s.t;
        self.samples += 1;
        self.settling.push(t, s.pos_error);
        self.settling_band.push(t, s.pos_error);
        self.rms.push(t, s.pos_error);
        self.max.push(t, s.pos_error);
        self.rejection.push(t, s.pos_error);
        for ((overshoot, peak), e) in self
            .overshoot
            .iter_mut()
            .zip(self.attitude_peak.iter_mut())
            .zip(s.att_error)
        {
            overshoot.push(e);
            peak.push(t, e);
        }
        self.chattering.push(t, &s.inputs);
        for (variation, u) in self.variation.iter_mut().zip(s.inputs) {
            variation.push(t, u);
        }
        let [u1, u2, u3, u4] = s.inputs;
        let deviation = ((u1 - self.weight).powi(2) + u2 * u2 + u3 * u3 + u4 * u4).sqrt();
        self.effort.push(t, deviation);
        self.last_pos_error = s.pos_error;
        self.max_tilt = self.max_tilt.max(s.tilt);
        self.rotor_limited += usize::from(s.rotor_limited);
        self.safe_outputs += usize::from(s.safe_output);
        self.lost.push(t, s.pos_error);
    }

    /// The summary of a run that ended with `status` at time `end` (the
    /// last sample's), its controller ending with `final_estimates`.
    pub fn finish(
        self,
        status: Status,
        end: Option<f64>,
        final_estimates: &[(&'static str, f64)],
    ) -> Summary {
        let lost_at_s = self.lost.value();
        let (outcome, diverged_at_s, divergence_reason) = match status {
            Status::Completed if lost_at_s.is_some() => (Outcome::Lost, None, None),
            Status::Completed => (Outcome::Completed, None, None),
            Status::Diverged { t, reason } => (Outcome::Diverged, Some(t), Some(reason.name())),
        };
        let lost = outcome == Outcome::Lost;
        let settings = self.settings;
        Summary {
            status: outcome.name(),
            diverged: diverged_at_s.is_some(),
            diverged_at_s,
            divergence_reason,
            lost,
            lost_at_s: lost_at_s.filter(|_| lost),
            samples: self.samples,
            safe_output_steps: self.safe_outputs,
            settling_time_s: self.settling.value(),
            settling_time_band_s: self.settling_band.value(),
            band_m: settings.band_m,
            rms_position_error_m: self.rms.value(),
            max_position_error_m: self.max.value(),
            attitude_overshoot_rad: self
                .overshoot
                .iter()
                .map(Overshoot::value)
                .fold(0.0, f64::max),
            attitude_error_peak_rad: self
                .attitude_peak
                .iter()
                .filter_map(MaxAbs::value)
                .fold(0.0, f64::max),
            chattering_index: self
                .chattering
                .finish()
                .map(|shares| shares.into_iter().fold(0.0, f64::max)),
            input_total_variation: self.variation.map(|v| v.value()),
            disturbance_rejection_rms_m: self.rejection.value(),
            short_of_windows: short_of_windows(end, &settings),
            control_effort: self.effort.value(),
            final_position_error_m: self.last_pos_error,
            max_tilt_deg: self.max_tilt.to_degrees(),
            rotor_limit_share: if self.samples == 0 {
                0.0
            } else {
                self.rotor_limited as f64 / self.samples as f64
            },
            final_estimates: final_estimates
                .iter()
                .map(|(n, v)| (n.to_string(), *v))
                .collect(),
        }
    }
}

/// The note of a run that ends before its metric windows start: which
/// windows hold no sample, so that their metrics are absent, not 0.
fn short_of_windows(end: Option<f64>, settings: &MetricSettings) -> Option<String> {
    let end = end.unwrap_or(f64::NEG_INFINITY);
    let mut missing = Vec::new();
    if end < settings.transient_s {
        missing.push(format!(
            "transient_s = {} s (RMS and max error, chattering, input variation)",
            settings.transient_s
        ));
    }
    if end < settings.steady_state_s {
        missing.push(format!(
            "steady_state_s = {} s (disturbance rejection)",
            settings.steady_state_s
        ));
    }
    (!missing.is_empty())
        .then(|| format!("the run ends at {end} s, before {}", missing.join(" and ")))
}

/// Which samples of a run a metric is taken over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Window {
    /// Every sample.
    Run,
    /// t ≥ `transient_s`: no value when the run ends before.
    Transient,
    /// t ≥ `steady_state_s`: no value when the run ends before.
    SteadyState,
}

impl Window {
    /// `run`, `transient` or `steady-state`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Run => "run",
            Self::Transient => "transient",
            Self::SteadyState => "steady-state",
        }
    }
}

/// How a table writes a metric's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    /// With this many digits after the point; `—` when there is no value.
    Decimals(usize),
    /// In seconds, `1.23 s`; `never` when there is no value (a settling
    /// time that never came).
    Seconds,
    /// A share as a percentage with one decimal.
    Percent,
}

impl Shown {
    /// `value` as this form writes it.
    pub fn cell(self, value: Option<f64>) -> String {
        match (self, value) {
            (Self::Decimals(decimals), _) => shown(value, decimals),
            (Self::Seconds, Some(v)) => format!("{v:.2} s"),
            (Self::Seconds, None) => "never".to_string(),
            (Self::Percent, v) => shown(v.map(|v| 100.0 * v), 1),
        }
    }
}

/// One metric of a run, defined once.
#[derive(Clone, Copy, Debug)]
pub struct Metric {
    /// Its key: the [`Summary`] field (JSON), the Monte Carlo column, the
    /// Python name.
    pub key: &'static str,
    /// Its row name in the comparison (Table 4), with the unit;
    /// `{band}` stands for the scenario's `band_m`.
    pub label: &'static str,
    /// Its column name in the wide tables (`quadsmc robustness`,
    /// `quadsmc vehicles`).
    pub short: &'static str,
    /// Its unit (`-` for a ratio, `mixed` for a sum of unlike squares).
    pub unit: &'static str,
    /// What it is, in one line.
    pub definition: &'static str,
    /// The samples it is taken over.
    pub window: Window,
    /// How the comparison writes it.
    pub shown: Shown,
    /// Its value in a run's summary; `None` when its window held no sample
    /// (or a settling time never came).
    pub value: fn(&Summary) -> Option<f64>,
}

impl Metric {
    /// Its value in `summary`, as the comparison writes it.
    pub fn cell(&self, summary: &Summary) -> String {
        self.shown.cell((self.value)(summary))
    }
}

/// ‖e_pos‖ settled within 5 % of its initial value.
pub const SETTLING_TIME: Metric = Metric {
    key: "settling_time_s",
    label: "settling time (5 %)",
    short: "settling (5 %)",
    unit: "s",
    definition: "first time after which ‖e_pos‖ stays within 5 % of its initial value",
    window: Window::Run,
    shown: Shown::Seconds,
    value: |s| s.settling_time_s,
};

/// ‖e_pos‖ settled within a fixed band.
pub const SETTLING_TIME_BAND: Metric = Metric {
    key: "settling_time_band_s",
    label: "settling time ({band} m band)",
    short: "settling (band)",
    unit: "s",
    definition: "first time after which ‖e_pos‖ stays within the fixed band `band_m`",
    window: Window::Run,
    shown: Shown::Seconds,
    value: |s| s.settling_time_band_s,
};

/// RMS of the position error.
pub const RMS_POSITION_ERROR: Metric = Metric {
    key: "rms_position_error_m",
    label: "RMS position error [m]",
    short: "RMS error [m]",
    unit: "m",
    definition: "RMS of ‖e_pos‖",
    window: Window::Transient,
    shown: Shown::Decimals(4),
    value: |s| s.rms_position_error_m,
};

/// Largest position error.
pub const MAX_POSITION_ERROR: Metric = Metric {
    key: "max_position_error_m",
    label: "max position error [m]",
    short: "max error [m]",
    unit: "m",
    definition: "largest ‖e_pos‖",
    window: Window::Transient,
    shown: Shown::Decimals(4),
    value: |s| s.max_position_error_m,
};

/// Largest tilt of the thrust axis.
pub const MAX_TILT: Metric = Metric {
    key: "max_tilt_deg",
    label: "max tilt [deg]",
    short: "max tilt [deg]",
    unit: "deg",
    definition: "largest tilt of the thrust axis from vertical",
    window: Window::Run,
    shown: Shown::Decimals(1),
    value: |s| Some(s.max_tilt_deg),
};

/// Share of the steps the rotors could not deliver.
pub const ROTOR_LIMIT_SHARE: Metric = Metric {
    key: "rotor_limit_share",
    label: "rotors at a limit [% steps]",
    short: "rotors at a limit [%]",
    unit: "-",
    definition: "share of the steps whose commanded rotor speeds fall outside [Ω_min, Ω_max] \
                 (or whose allocation desaturated)",
    window: Window::Run,
    shown: Shown::Percent,
    value: |s| Some(s.rotor_limit_share),
};

/// Steps flown on the safe output.
pub const SAFE_OUTPUT_STEPS: Metric = Metric {
    key: "safe_output_steps",
    label: "safe output flown [steps]",
    short: "safe output [steps]",
    unit: "steps",
    definition: "control steps at which the controller flew its safe output",
    window: Window::Run,
    shown: Shown::Decimals(0),
    value: |s| Some(s.safe_output_steps as f64),
};

/// Overshoot of the attitude errors.
pub const ATTITUDE_OVERSHOOT: Metric = Metric {
    key: "attitude_overshoot_rad",
    label: "attitude overshoot [rad]",
    short: "attitude overshoot [rad]",
    unit: "rad",
    definition: "largest excursion past zero of eφ, eθ, eψ after their first zero crossing",
    window: Window::Run,
    shown: Shown::Decimals(4),
    value: |s| Some(s.attitude_overshoot_rad),
};

/// Peak of the attitude errors.
pub const ATTITUDE_ERROR_PEAK: Metric = Metric {
    key: "attitude_error_peak_rad",
    label: "attitude error peak [rad]",
    short: "attitude peak [rad]",
    unit: "rad",
    definition: "largest |eφ|, |eθ|, |eψ|",
    window: Window::Run,
    shown: Shown::Decimals(4),
    value: |s| Some(s.attitude_error_peak_rad),
};

/// Input power above the chattering cut-off.
pub const CHATTERING_INDEX: Metric = Metric {
    key: "chattering_index",
    label: "chattering index [-]",
    short: "chattering [-]",
    unit: "-",
    definition: "largest share, over u1..u4, of input power above the cut-off frequency",
    window: Window::Transient,
    shown: Shown::Decimals(4),
    value: |s| s.chattering_index,
};

/// Total variation of the roll torque input.
pub const U2_TOTAL_VARIATION: Metric = Metric {
    key: "u2_total_variation",
    label: "u2 total variation [N/s]",
    short: "u2 variation [N/s]",
    unit: "N/s",
    definition: "Σ|u2[k+1] − u2[k]| per second (the second of `input_total_variation`)",
    window: Window::Transient,
    shown: Shown::Decimals(1),
    value: |s| s.input_total_variation[1],
};

/// Position error where only the disturbance drives it.
pub const DISTURBANCE_REJECTION: Metric = Metric {
    key: "disturbance_rejection_rms_m",
    label: "disturbance rejection [m]",
    short: "dist. rejection RMS [m]",
    unit: "m",
    definition: "RMS of ‖e_pos‖ where only the disturbance drives it",
    window: Window::SteadyState,
    shown: Shown::Decimals(4),
    value: |s| s.disturbance_rejection_rms_m,
};

/// Effort of the inputs beyond hover.
pub const CONTROL_EFFORT: Metric = Metric {
    key: "control_effort",
    label: "control effort",
    short: "control effort",
    unit: "mixed",
    definition: "∫ (u1 − m·g)² + u2² + u3² + u4² dt (trapezoid rule; for relative use)",
    window: Window::Run,
    shown: Shown::Decimals(1),
    value: |s| Some(s.control_effort),
};

/// Position error at the end.
pub const FINAL_POSITION_ERROR: Metric = Metric {
    key: "final_position_error_m",
    label: "final position error [m]",
    short: "final error [m]",
    unit: "m",
    definition: "‖e_pos‖ at the last sample",
    window: Window::Run,
    shown: Shown::Decimals(4),
    value: |s| Some(s.final_position_error_m),
};

/// Every metric, in the order of the comparison's rows.
pub const METRICS: [&Metric; 14] = [
    &SETTLING_TIME,
    &SETTLING_TIME_BAND,
    &RMS_POSITION_ERROR,
    &MAX_POSITION_ERROR,
    &MAX_TILT,
    &ROTOR_LIMIT_SHARE,
    &SAFE_OUTPUT_STEPS,
    &ATTITUDE_OVERSHOOT,
    &ATTITUDE_ERROR_PEAK,
    &CHATTERING_INDEX,
    &U2_TOTAL_VARIATION,
    &DISTURBANCE_REJECTION,
    &CONTROL_EFFORT,
    &FINAL_POSITION_ERROR,
];

/// The metrics of a Monte Carlo batch, in its columns' order: each row's
/// and each of the distribution's.
pub const BATCH_METRICS: [&Metric; 13] = [
    &SETTLING_TIME,
    &SETTLING_TIME_BAND,
    &RMS_POSITION_ERROR,
    &MAX_POSITION_ERROR,
    &MAX_TILT,
    &ROTOR_LIMIT_SHARE,
    &ATTITUDE_OVERSHOOT,
    &ATTITUDE_ERROR_PEAK,
    &CHATTERING_INDEX,
    &U2_TOTAL_VARIATION,
    &DISTURBANCE_REJECTION,
    &CONTROL_EFFORT,
    &FINAL_POSITION_ERROR,
];

/// A value for a table: `decimals` digits after the point, or `—` when
/// there is none.
fn shown(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{v:.decimals$}"))
}

impl Summary {
    /// How the run ended.
    pub fn outcome(&self) -> Outcome {
        if self.diverged {
            Outcome::Diverged
        } else if self.lost {
            Outcome::Lost
        } else {
            Outcome::Completed
        }
    }
}
