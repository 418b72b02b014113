//! The fallible constructors: every field of every configuration struct,
//! set to each bad value its rule forbids, is refused by the controller
//! that takes it with a [`ConfigError`] naming exactly that section, field
//! and component and carrying the value; the defaults are accepted.
#![allow(clippy::indexing_slicing, clippy::unwrap_used)]

use core::f64::consts::FRAC_PI_2;

use quadsmc_core::{
    AdaptationOptions, Asmc, AsmcGains, Bsmc, BsmcGains, CascadeOptions, ConfigError, Leakage,
    Limits, Mode, Params, PcBounds, PcGains, Problem, ProposedController, Sbc, SbcGains, Section,
    SurfaceGains, SwitchingGains,
};

/// What a field must be.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rule {
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
}

use Rule::{NonNegative, Positive};

/// The values a rule refuses, with the problem each must be reported as.
fn bad_values(rule: Rule) -> Vec<(f64, Problem)> {
    let mut bad = vec![
        (f64::NAN, Problem::NotFinite),
        (f64::INFINITY, Problem::NotFinite),
        (f64::NEG_INFINITY, Problem::NotFinite),
    ];
    match rule {
        Positive => bad.extend([
            (-1.0, Problem::NotPositive),
            (0.0, Problem::NotPositive),
            (-0.0, Problem::NotPositive),
        ]),
        NonNegative => bad.extend([(-1.0, Problem::Negative), (-1e-300, Problem::Negative)]),
    }
    bad
}

/// The boundary values a rule accepts: 0 for ≥ 0.
fn edge_values(rule: Rule) -> &'static [f64] {
    match rule {
        Positive => &[],
        NonNegative => &[0.0, -0.0],
    }
}

/// One field of a configuration struct `S`: its name, its rule, whether
/// it is a vector (its errors carry the component) and its components.
struct Field<S> {
    name: &'static str,
    rule: Rule,
    vector: bool,
    get: fn(&mut S) -> &mut [f64],
}

fn scalar<S>(name: &'static str, rule: Rule, get: fn(&mut S) -> &mut [f64]) -> Field<S> {
    Field {
        name,
        rule,
        vector: false,
        get,
    }
}

fn vector<S>(name: &'static str, rule: Rule, get: fn(&mut S) -> &mut [f64]) -> Field<S> {
    Field {
        name,
        rule,
        vector: true,
        get,
    }
}

/// A constructor that takes an `S`, by name.
type Build<'a, S> = (&'a str, &'a dyn Fn(&S) -> Result<(), ConfigError<f64>>);

/// Asserts that `err` is `section.field[index] = value: problem`.
#[track_caller]
fn assert_names(
    err: &ConfigError<f64>,
    section: Section,
    field: &str,
    index: Option<u8>,
    value: f64,
    problem: Problem,
    context: &str,
) {
    assert_eq!(
        (err.section, err.field, err.index, err.problem),
        (section, field, index, problem),
        "{context}: {err}"
    );
    if value.is_nan() {
        assert!(err.value.is_nan(), "{context}: {err}");
    } else {
        assert_eq!(err.value, value, "{context}: {err}");
    }
}

/// Every bad value of every component of every field, through every
/// builder; and the accepted edge values.
fn check_fields<S: Copy>(section: Section, valid: S, fields: &[Field<S>], builds: &[Build<S>]) {
    for (name, build) in builds {
        assert!(
            build(&valid).is_ok(),
            "{name} refused the valid {section:?}"
        );
    }
    for field in fields {
        let len = (field.get)(&mut valid.clone()).len();
        assert!(len >= 1 && (field.vector || len == 1), "{}", field.name);
        for i in 0..len {
            let index = field.vector.then(|| u8::try_from(i).unwrap());
            for (value, problem) in bad_values(field.rule) {
                let mut s = valid;
                (field.get)(&mut s)[i] = value;
                for (name, build) in builds {
                    let context = format!("{name}, {}[{i}] = {value}", field.name);
                    let err = build(&s).unwrap_err();
                    assert_names(&err, section, field.name, index, value, problem, &context);
                }
            }
            for &value in edge_values(field.rule) {
                let mut s = valid;
                (field.get)(&mut s)[i] = value;
                for (name, build) in builds {
                    assert!(
                        build(&s).is_ok(),
                        "{name} refused {}[{i}] = {value}",
                        field.name
                    );
                }
            }
        }
    }
}

/// A case outside the per-field rules (the orderings).
fn check_case<S: Copy>(
    valid: S,
    change: impl Fn(&mut S),
    builds: &[Build<S>],
    expected: (Section, &str, Option<u8>, f64, Problem),
) {
    let mut s = valid;
    change(&mut s);
    let (section, field, index, value, problem) = expected;
    for (name, build) in builds {
        let err = build(&s).unwrap_err();
        assert_names(&err, section, field, index, value, problem, name);
    }
}

fn p() -> Params<f64> {
    Params::paper()
}

fn limits() -> Limits<f64> {
    Limits::for_params(&p())
}

/// The options of `limits`, `adaptation` and `mode`, the rest the paper's.
fn options(
    limits: Limits<f64>,
    adaptation: AdaptationOptions<f64>,
    mode: Mode,
) -> CascadeOptions<f64> {
    CascadeOptions {
        adaptation,
        mode,
        ..CascadeOptions::new(limits)
    }
}

fn pc(
    params: &Params<f64>,
    gains: PcGains<f64>,
    bounds: PcBounds<f64>,
    adaptation: AdaptationOptions<f64>,
    limits: Limits<f64>,
    mode: Mode,
) -> Result<(), ConfigError<f64>> {
    ProposedController::new(params, gains, bounds, options(limits, adaptation, mode)).map(|_| ())
}

fn pc_robust(params: &Params<f64>) -> Result<(), ConfigError<f64>> {
    let d = AdaptationOptions::default();
    pc(
        params,
        PcGains::paper(),
        PcBounds::default(),
        d,
        limits(),
        Mode::Robust,
    )
}

fn pc_as_printed(params: &Params<f64>) -> Result<(), ConfigError<f64>> {
    let d = AdaptationOptions::default();
    let l = limits();
    pc(
        params,
        PcGains::paper(),
        PcBounds::default(),
        d,
        l,
        Mode::AsPrinted,
    )
}

fn sbc(params: &Params<f64>) -> Result<(), ConfigError<f64>> {
    Sbc::new(params, SbcGains::paper(), CascadeOptions::new(limits())).map(|_| ())
}

fn bsmc(params: &Params<f64>) -> Result<(), ConfigError<f64>> {
    Bsmc::new(params, BsmcGains::paper(), CascadeOptions::new(limits())).map(|_| ())
}

fn asmc(params: &Params<f64>) -> Result<(), ConfigError<f64>> {
    Asmc::new(params, AsmcGains::paper(), CascadeOptions::new(limits())).map(|_| ())
}

/// The parameters that may be 0 (drags, rotor inertia, lowest rotor speed).
const PARAMS_NON_NEGATIVE: [&str; 8] = [
    "jr",
    "k_phi",
    "k_theta",
    "k_psi",
    "k_x",
    "k_y",
    "k_z",
    "omega_min",
];

#[test]
fn every_bad_parameter_is_named_by_every_controller() {
    let builds: [Build<Params<f64>>; 5] = [
        ("PC", &pc_robust),
        ("PC as printed", &pc_as_printed),
        ("SBC", &sbc),
        ("BSMC", &bsmc),
        ("ASMC", &asmc),
    ];
    let names = p().fields().map(|(name, _)| name);
    assert_eq!(names.len(), 17);
    for (j, name) in names.into_iter().enumerate() {
        let rule = if PARAMS_NON_NEGATIVE.contains(&name) {
            NonNegative
        } else {
            Positive
        };
        for (value, problem) in bad_values(rule) {
            let mut params = p();
            *params.fields_mut()[j].1 = value;
            for (build, b) in &builds {
                let err = b(&params).unwrap_err();
                let context = format!("{build}: {name} = {value}");
                assert_names(&err, Section::Params, name, None, value, problem, &context);
            }
        }
        for &value in edge_values(rule) {
            let mut params = p();
            *params.fields_mut()[j].1 = value;
            for (build, b) in &builds {
                assert!(b(&params).is_ok(), "{build} refused {name} = {value}");
            }
        }
    }
    // omega_max must exceed omega_min: the error names omega_max.
    for (min, max) in [(700.0, 700.0), (400.0, 300.0)] {
        let mut params = p();
        params.omega_min = min;
        params.omega_max = max;
        let not_above = Problem::NotAbove("omega_min");
        for (build, b) in &builds {
            let err = b(&params).unwrap_err();
            assert_names(
                &err,
                Section::Params,
                "omega_max",
                None,
                max,
                not_above,
                build,
            );
        }
        assert_eq!(
            params.validate().unwrap_err(),
            builds[0].1(&params).unwrap_err()
        );
    }
}

#[test]
fn every_bad_pc_gain_is_named() {
    // Every field of PcGains is in the table (a new field fails to compile here).
    let PcGains {
        surfaces:
            SurfaceGains {
                c_att: _,
                c_pos: _,
                lambda_att: _,
                lambda_pos: _,
            },
        gamma: _,
        beta: _,
        eta: _,
    } = PcGains::<f64>::paper();
    let fields: [Field<PcGains<f64>>; 7] = [
        vector("c_att", Positive, |g| g.surfaces.c_att.as_mut_slice()),
        vector("c_pos", Positive, |g| g.surfaces.c_pos.as_mut_slice()),
        vector("lambda_att", Positive, |g| {
            g.surfaces.lambda_att.as_mut_slice()
        }),
        vector("lambda_pos", Positive, |g| {
            g.surfaces.lambda_pos.as_mut_slice()
        }),
        vector("gamma", Positive, |g| g.gamma.as_mut_slice()),
        vector("beta", Positive, |g| g.beta.as_mut_slice()),
        vector("eta", Positive, |g| g.eta.as_mut_slice()),
    ];
    let d = AdaptationOptions::default();
    let b = PcBounds::default();
    let builds: [Build<PcGains<f64>>; 2] = [
        ("PC", &|g| pc(&p(), *g, b, d, limits(), Mode::Robust)),
        ("PC as printed", &|g| {
            pc(&p(), *g, b, d, limits(), Mode::AsPrinted)
        }),
    ];
    check_fields(Section::Gains, PcGains::paper(), &fields, &builds);
}

#[test]
fn every_bad_pc_bound_is_named() {
    let PcBounds {
        param_rel: _,
        d4_ratio: _,
        delta_att_max: _,
        delta_pos_max: _,
        a_pos_max: _,
        mu_max: _,
    } = PcBounds::<f64>::default();
    let fields: [Field<PcBounds<f64>>; 6] = [
        scalar("param_rel", NonNegative, |b| {
            core::slice::from_mut(&mut b.param_rel)
        }),
        vector("d4_ratio", Positive, |b| b.d4_ratio.as_mut_slice()),
        vector("delta_att_max", NonNegative, |b| {
            b.delta_att_max.as_mut_slice()
        }),
        scalar("delta_pos_max", NonNegative, |b| {
            core::slice::from_mut(&mut b.delta_pos_max)
        }),
        scalar("a_pos_max", NonNegative, |b| {
            core::slice::from_mut(&mut b.a_pos_max)
        }),
        scalar("mu_max", NonNegative, |b| {
            core::slice::from_mut(&mut b.mu_max)
        }),
    ];
    let d = AdaptationOptions::default();
    let g = PcGains::paper();
    let builds: [Build<PcBounds<f64>>; 2] = [
        ("PC", &|b| pc(&p(), g, *b, d, limits(), Mode::Robust)),
        ("PC as printed", &|b| {
            pc(&p(), g, *b, d, limits(), Mode::AsPrinted)
        }),
    ];
    check_fields(Section::Bounds, PcBounds::default(), &fields, &builds);
    // d4_ratio[1] must exceed d4_ratio[0]: the error names d4_ratio[1].
    for (lo, hi) in [(2.0, 2.0), (1.0, 0.5)] {
        check_case(
            PcBounds::default(),
            |b| b.d4_ratio = nalgebra::Vector2::new(lo, hi),
            &builds,
            (
                Section::Bounds,
                "d4_ratio",
                Some(1),
                hi,
                Problem::NotAbove("d4_ratio[0]"),
            ),
        );
    }
}

#[test]
fn every_bad_adaptation_option_is_named_by_pc_and_asmc() {
    let AdaptationOptions {
        leakage: _,
        dead_zone: _,
    } = AdaptationOptions::<f64>::default();
    let fields: [Field<AdaptationOptions<f64>>; 2] = [
        scalar("leakage", Positive, |a| match &mut a.leakage {
            Leakage::Sigma(sigma) => core::slice::from_mut(sigma),
            Leakage::None => &mut [],
        }),
        scalar("dead_zone", NonNegative, |a| {
            core::slice::from_mut(&mut a.dead_zone)
        }),
    ];
    let b = PcBounds::default();
    let g = PcGains::paper();
    let builds: [Build<AdaptationOptions<f64>>; 3] = [
        ("PC", &|a| pc(&p(), g, b, *a, limits(), Mode::Robust)),
        ("PC as printed", &|a| {
            pc(&p(), g, b, *a, limits(), Mode::AsPrinted)
        }),
        ("ASMC", &|a| {
            let o = options(limits(), *a, Mode::Robust);
            Asmc::new(&p(), AsmcGains::paper(), o).map(|_| ())
        }),
    ];
    let leaky = AdaptationOptions {
        leakage: Leakage::Sigma(0.05),
        dead_zone: 0.1,
    };
    check_fields(Section::Adaptation, leaky, &fields, &builds);
    for (name, build) in &builds {
        assert!(build(&AdaptationOptions::default()).is_ok(), "{name}");
    }
}

#[test]
fn every_bad_limit_is_named_by_every_controller() {
    let Limits {
        tilt_max: _,
        thrust_min: _,
        thrust_max: _,
        torque_max: _,
    } = limits();
    let fields: [Field<Limits<f64>>; 4] = [
        scalar("tilt_max", Positive, |l| {
            core::slice::from_mut(&mut l.tilt_max)
        }),
        scalar("thrust_min", NonNegative, |l| {
            core::slice::from_mut(&mut l.thrust_min)
        }),
        scalar("thrust_max", Positive, |l| {
            core::slice::from_mut(&mut l.thrust_max)
        }),
        vector("torque_max", Positive, |l| l.torque_max.as_mut_slice()),
    ];
    let d = AdaptationOptions::default();
    let builds: [Build<Limits<f64>>; 5] = [
        ("PC", &|l| {
            pc(
                &p(),
                PcGains::paper(),
                PcBounds::default(),
                d,
                *l,
                Mode::Robust,
            )
        }),
        ("PC as printed", &|l| {
            let b = PcBounds::default();
            pc(&p(), PcGains::paper(), b, d, *l, Mode::AsPrinted)
        }),
        ("SBC", &|l| {
            Sbc::new(&p(), SbcGains::paper(), CascadeOptions::new(*l)).map(|_| ())
        }),
        ("BSMC", &|l| {
            Bsmc::new(&p(), BsmcGains::paper(), CascadeOptions::new(*l)).map(|_| ())
        }),
        ("ASMC", &|l| {
            Asmc::new(&p(), AsmcGains::paper(), CascadeOptions::new(*l)).map(|_| ())
        }),
    ];
    check_fields(Section::Limits, limits(), &fields, &builds);
    let l = Section::Limits;
    // 0 < tilt_max < π/2.
    for tilt in [FRAC_PI_2, 2.0, 1e300] {
        let below = Problem::NotBelow(FRAC_PI_2);
        check_case(
            limits(),
            |x| x.tilt_max = tilt,
            &builds,
            (l, "tilt_max", None, tilt, below),
        );
    }
    // thrust_max must exceed thrust_min: the error names thrust_max.
    let weight = p().weight();
    for (min, max) in [(weight, weight), (2.0 * weight, weight)] {
        let above = Problem::NotAbove("thrust_min");
        let change = |x: &mut Limits<f64>| {
            x.thrust_min = min;
            x.thrust_max = max;
        };
        check_case(
            limits(),
            change,
            &builds,
            (l, "thrust_max", None, max, above),
        );
    }
}

#[test]
fn every_bad_sbc_gain_is_named_by_sbc_and_bsmc() {
    let SbcGains {
        k1_att: _,
        k2_att: _,
        k1_pos: _,
        k2_pos: _,
    } = SbcGains::<f64>::paper();
    let fields: [Field<SbcGains<f64>>; 4] = [
        vector("k1_att", Positive, |g| g.k1_att.as_mut_slice()),
        vector("k2_att", Positive, |g| g.k2_att.as_mut_slice()),
        vector("k1_pos", Positive, |g| g.k1_pos.as_mut_slice()),
        vector("k2_pos", Positive, |g| g.k2_pos.as_mut_slice()),
    ];
    let builds: [Build<SbcGains<f64>>; 2] = [
        ("SBC", &|g| {
            Sbc::new(&p(), *g, CascadeOptions::new(limits())).map(|_| ())
        }),
        // BSMC's backstepping gains are SBC's, and named as SBC's.
        ("BSMC", &|g| {
            let gains = BsmcGains {
                backstepping: *g,
                ..BsmcGains::paper()
            };
            Bsmc::new(&p(), gains, CascadeOptions::new(limits())).map(|_| ())
        }),
    ];
    check_fields(Section::Gains, SbcGains::paper(), &fields, &builds);
}

#[test]
fn every_bad_bsmc_switching_gain_is_named() {
    let BsmcGains {
        backstepping: _,
        switching: SwitchingGains {
            k_s_att: _,
            k_s_pos: _,
        },
    } = BsmcGains::<f64>::paper();
    let fields: [Field<BsmcGains<f64>>; 2] = [
        vector("k_s_att", NonNegative, |g| {
            g.switching.k_s_att.as_mut_slice()
        }),
        vector("k_s_pos", NonNegative, |g| {
            g.switching.k_s_pos.as_mut_slice()
        }),
    ];
    let builds: [Build<BsmcGains<f64>>; 1] = [("BSMC", &|g| {
        Bsmc::new(&p(), *g, CascadeOptions::new(limits())).map(|_| ())
    })];
    check_fields(Section::Gains, BsmcGains::paper(), &fields, &builds);
}

#[test]
fn every_bad_asmc_gain_is_named() {
    let AsmcGains {
        surfaces:
            SurfaceGains {
                c_att: _,
                c_pos: _,
                lambda_att: _,
                lambda_pos: _,
            },
        gamma_att: _,
        gamma_pos: _,
        k_max_att: _,
        k_max_pos: _,
    } = AsmcGains::<f64>::paper();
    let fields: [Field<AsmcGains<f64>>; 8] = [
        vector("c_att", Positive, |g| g.surfaces.c_att.as_mut_slice()),
        vector("c_pos", Positive, |g| g.surfaces.c_pos.as_mut_slice()),
        vector("lambda_att", Positive, |g| {
            g.surfaces.lambda_att.as_mut_slice()
        }),
        vector("lambda_pos", Positive, |g| {
            g.surfaces.lambda_pos.as_mut_slice()
        }),
        vector("gamma_att", NonNegative, |g| g.gamma_att.as_mut_slice()),
        vector("gamma_pos", NonNegative, |g| g.gamma_pos.as_mut_slice()),
        vector("k_max_att", NonNegative, |g| g.k_max_att.as_mut_slice()),
        vector("k_max_pos", NonNegative, |g| g.k_max_pos.as_mut_slice()),
    ];
    let builds: [Build<AsmcGains<f64>>; 1] = [("ASMC", &|g| {
        Asmc::new(&p(), *g, CascadeOptions::new(limits())).map(|_| ())
    })];
    check_fields(Section::Gains, AsmcGains::paper(), &fields, &builds);
}

/// The command filter's ω, shared by every controller through its
/// options, is named as a gain by each.
#[test]
fn a_bad_filter_frequency_is_named_by_every_controller() {
    let fields: [Field<CascadeOptions<f64>>; 1] = [scalar("filter_omega", Positive, |o| {
        core::slice::from_mut(&mut o.filter_omega)
    })];
    let b = PcBounds::default();
    let builds: [Build<CascadeOptions<f64>>; 4] = [
        ("PC", &|o| {
            ProposedController::new(&p(), PcGains::paper(), b, *o).map(|_| ())
        }),
        ("SBC", &|o| {
            Sbc::new(&p(), SbcGains::paper(), *o).map(|_| ())
        }),
        ("BSMC", &|o| {
            Bsmc::new(&p(), BsmcGains::paper(), *o).map(|_| ())
        }),
        ("ASMC", &|o| {
            Asmc::new(&p(), AsmcGains::paper(), *o).map(|_| ())
        }),
    ];
    check_fields(
        Section::Gains,
        CascadeOptions::new(limits()),
        &fields,
        &builds,
    );
}

/// The defaults of every struct, and the paper constructors, are accepted
/// in both precisions; `paper()` gains are the defaults.
#[test]
fn the_defaults_construct() {
    fn check<T: quadsmc_core::Real>() {
        let p = Params::<T>::paper();
        let l = Limits::for_params(&p);
        let a = AdaptationOptions::default();
        assert!(p.validate().is_ok() && l.validate().is_ok() && a.validate().is_ok());
        assert!(PcGains::<T>::default().validate().is_ok());
        assert!(PcBounds::<T>::default().validate().is_ok());
        assert!(SbcGains::<T>::default().validate().is_ok());
        assert!(BsmcGains::<T>::default().validate().is_ok());
        assert!(AsmcGains::<T>::default().validate().is_ok());
        assert_eq!(PcGains::<T>::default(), PcGains::paper());
        assert_eq!(SbcGains::<T>::default(), SbcGains::paper());
        assert_eq!(BsmcGains::<T>::default(), BsmcGains::paper());
        assert_eq!(AsmcGains::<T>::default(), AsmcGains::paper());
        let o = CascadeOptions::new(l);
        assert_eq!(o.adaptation, a);
        for mode in [Mode::Robust, Mode::AsPrinted] {
            let options = CascadeOptions { mode, ..o };
            let pc = ProposedController::new(&p, PcGains::default(), PcBounds::default(), options);
            assert_eq!(pc.unwrap(), ProposedController::paper(&p, mode).unwrap());
        }
        assert_eq!(Mode::default(), Mode::Robust);
        let sbc = Sbc::new(&p, SbcGains::default(), o).unwrap();
        assert_eq!(sbc, Sbc::paper(&p).unwrap());
        let bsmc = Bsmc::new(&p, BsmcGains::default(), o).unwrap();
        assert_eq!(bsmc, Bsmc::paper(&p).unwrap());
        let asmc = Asmc::new(&p, AsmcGains::default(), o).unwrap();
        assert_eq!(asmc, Asmc::paper(&p).unwrap());
    }
    check::<f64>();
    check::<f32>();
}

/// One message per section, in the form `section.field[i] = value: problem`.
#[test]
fn errors_display_the_section_field_value_and_rule() {
    let params = Params { mass: -1.0, ..p() };
    let err = sbc(&params).unwrap_err();
    assert_eq!(err.to_string(), "params.mass = -1: must be > 0");
    assert_eq!(err.path().to_string(), "mass");
    let params = Params {
        omega_min: 400.0,
        omega_max: 300.0,
        ..p()
    };
    assert_eq!(
        asmc(&params).unwrap_err().to_string(),
        "params.omega_max = 300: must exceed `omega_min`"
    );

    let mut gains = PcGains::paper();
    gains.beta.z = f64::NAN;
    let d = AdaptationOptions::default();
    let err = pc(&p(), gains, PcBounds::default(), d, limits(), Mode::Robust).unwrap_err();
    assert_eq!(err.to_string(), "gains.beta[2] = NaN: must be finite");
    assert_eq!(err.path().to_string(), "beta[2]");

    let bounds = PcBounds {
        mu_max: -1.0,
        ..PcBounds::default()
    };
    let err = pc(&p(), PcGains::paper(), bounds, d, limits(), Mode::Robust).unwrap_err();
    assert_eq!(err.to_string(), "bounds.mu_max = -1: must be >= 0");

    let leaky = AdaptationOptions {
        leakage: Leakage::Sigma(0.0),
        dead_zone: 0.0,
    };
    let o = options(limits(), leaky, Mode::Robust);
    let err = Asmc::new(&p(), AsmcGains::paper(), o).unwrap_err();
    assert_eq!(err.to_string(), "adaptation.leakage = 0: must be > 0");

    let mut l = limits();
    l.torque_max.z = f64::INFINITY;
    let err = Bsmc::new(&p(), BsmcGains::paper(), CascadeOptions::new(l)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "limits.torque_max[2] = inf: must be finite"
    );
    let mut l = limits();
    l.tilt_max = 2.0;
    let err = Sbc::new(&p(), SbcGains::paper(), CascadeOptions::new(l)).unwrap_err();
    assert_eq!(
        err.to_string(),
        "limits.tilt_max = 2: must be < 1.5707963267948966"
    );

    // f32 values are carried as f64 (exactly: −1 stays −1).
    let p32 = Params::<f32> {
        mass: -1.0,
        ..Params::paper()
    };
    let err = Sbc::<f32>::paper(&p32).unwrap_err();
    assert_eq!(err.to_string(), "params.mass = -1: must be > 0");
    let boxed: Box<dyn std::error::Error> = Box::new(err);
    assert_eq!(boxed.to_string(), "params.mass = -1: must be > 0");
}
