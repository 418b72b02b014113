//! Minimum-snap polynomial segments through timed waypoints, solved once
//! at load.
//!
//! Each of x, y, z and ψ is, on each segment between two waypoints, a
//! polynomial of degree 7 minimising
//!
//! ```text
//! J = ∫_{t₀}^{t_n} (d⁴p/dt⁴)² dt
//! ```
//!
//! subject to p(t_i) = w_i at every waypoint, rest at the first and the
//! last (ṗ = p̈ = p⃛ = 0 there) and p continuous with its first three
//! derivatives at the interior waypoints (what makes the snap, and J,
//! defined). The waypoint times are given, not chosen.
//!
//! The closed form: varying J, the minimiser has d⁸p/dt⁸ = 0 on each
//! segment (degree 7) and, at each interior waypoint where the position
//! is fixed but the first three derivatives are free, the boundary terms
//! of the integration by parts make the 4th, 5th and 6th derivatives
//! continuous too. So the minimiser is the piecewise 7th-degree
//! polynomial with
//!
//! ```text
//! 2n  conditions  p_i(t_i) = w_i,  p_i(t_{i+1}) = w_{i+1}   (i = 0 … n−1)
//!  6  conditions  p⁽ʲ⁾(t₀) = p⁽ʲ⁾(t_n) = 0                  (j = 1, 2, 3)
//! 6(n−1)          p_{i−1}⁽ʲ⁾(t_i) = p_i⁽ʲ⁾(t_i)              (j = 1 … 6)
//! ```
//!
//! 8n linear conditions on the 8n coefficients, one square system (the
//! quadratic program's KKT system with its multipliers eliminated), solved
//! here by LU with each segment in its normalised time s = (t − t_i)/h_i
//! and each continuity row scaled by (h_{i−1}·h_i)^{j/2}, so that its
//! entries are the two sides' ratios of durations. Its 1-norm condition
//! number is checked before the solution is used.

use nalgebra::{DMatrix, Vector3};

use super::piecewise::{Piecewise, Segment, COEFFICIENTS};

/// The most waypoints a trajectory may have: 63 segments, a dense system
/// of 504 unknowns (2 MB, its inverse about 0.1 s at load). A longer route
/// is a CSV trajectory ([`super::recorded`]).
pub const MAX_WAYPOINTS: usize = 64;

/// The largest 1-norm condition number of the system accepted: beyond it
/// the coefficients lose more than 12 of their 16 digits (waypoint times
/// whose gaps differ by about three orders of magnitude or more).
pub const MAX_CONDITION: f64 = 1e12;

/// A point to pass at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// When (s).
    pub t: f64,
    /// Where (m).
    pub pos: Vector3<f64>,
    /// The heading (rad).
    pub yaw: f64,
}

/// Why no minimum-snap trajectory was made; `index` counts waypoints
/// from 0.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MinSnapError {
    /// Fewer than two waypoints.
    #[error("{0} waypoints: needs at least 2")]
    TooFew(usize),
    /// More than [`MAX_WAYPOINTS`].
    #[error("{0} waypoints: at most {MAX_WAYPOINTS}")]
    TooMany(usize),
    /// A time, coordinate or yaw that is not finite.
    #[error("waypoint {index}: its {what} is not finite")]
    NotFinite {
        /// The waypoint.
        index: usize,
        /// `t`, `position` or `yaw`.
        what: &'static str,
    },
    /// A time not after the previous waypoint's.
    #[error("waypoint {index}: t = {t} is not after the previous waypoint's {previous}")]
    NotIncreasing {
        /// The waypoint.
        index: usize,
        /// Its time.
        t: f64,
        /// The previous waypoint's.
        previous: f64,
    },
    /// The system is too badly conditioned to trust its solution.
    #[error("the system's condition number is {0:e}, above {MAX_CONDITION:e}")]
    IllConditioned(f64),
}

/// The minimum-snap trajectory through `waypoints` (see the module's
/// documentation), at rest at the first and the last, holding them
/// before and after.
pub fn min_snap(waypoints: &[Waypoint]) -> Result<Piecewise, MinSnapError> {
    check(waypoints)?;
    let n = waypoints.len() - 1;
    let size = COEFFICIENTS * n;
    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut b = DMatrix::<f64>::zeros(size, 4);
    let value = |w: &Waypoint| [w.pos.x, w.pos.y, w.pos.z, w.yaw];
    let mut row = 0;
    let put_rhs = |b: &mut DMatrix<f64>, row: usize, v: [f64; 4]| {
        for (c, x) in v.into_iter().enumerate() {
            b[(row, c)] = x;
        }
    };
    let h: Vec<f64> = waypoints.windows(2).map(|w| w[1].t - w[0].t).collect();
    for (i, pair) in waypoints.windows(2).enumerate() {
        let col = COEFFICIENTS * i;
        // p_i(s = 0) = w_i and p_i(s = 1) = w_{i+1}.
        a[(row, col)] = 1.0;
        put_rhs(&mut b, row, value(&pair[0]));
        row += 1;
        for k in 0..COEFFICIENTS {
            a[(row, col + k)] = 1.0;
        }
        put_rhs(&mut b, row, value(&pair[1]));
        row += 1;
    }
    // Rest at both ends: dʲp/dsʲ = 0 for j = 1, 2, 3.
    let last = COEFFICIENTS * (n - 1);
    for j in 1..=3 {
        a[(row, j)] = falling(j, j);
        row += 1;
        for k in j..COEFFICIENTS {
            a[(row, last + k)] = falling(k, j);
        }
        row += 1;
    }
    // Continuity of the 1st to 6th derivatives in t at interior waypoints:
    // p_{i−1}⁽ʲ⁾(s=1)·(h_i/h_{i−1})^{j/2} = p_i⁽ʲ⁾(s=0)·(h_{i−1}/h_i)^{j/2}.
    for i in 1..n {
        let (hl, hr) = (h[i - 1], h[i]);
        for j in 1..=6 {
            let left = (hr / hl).powf(j as f64 / 2.0);
            let right = (hl / hr).powf(j as f64 / 2.0);
            for k in j..COEFFICIENTS {
                a[(row, COEFFICIENTS * (i - 1) + k)] = left * falling(k, j);
            }
            a[(row, COEFFICIENTS * i + j)] = -right * falling(j, j);
            row += 1;
        }
    }
    debug_assert_eq!(row, size);
    let norm = one_norm(&a);
    let lu = a.lu();
    let inverse = lu
        .try_inverse()
        .ok_or(MinSnapError::IllConditioned(f64::INFINITY))?;
    let condition = norm * one_norm(&inverse);
    if condition.is_nan() || condition > MAX_CONDITION {
        return Err(MinSnapError::IllConditioned(condition));
    }
    let x = inverse * b;
    let segments: Vec<Segment> = (0..n)
        .map(|i| {
            let mut segment = [[0.0; COEFFICIENTS]; 4];
            for (c, channel) in segment.iter_mut().enumerate() {
                for (k, coeff) in channel.iter_mut().enumerate() {
                    *coeff = x[(COEFFICIENTS * i + k, c)];
                }
            }
            segment
        })
        .collect();
    let knots = waypoints.iter().map(|w| w.t).collect();
    Piecewise::new(knots, segments).ok_or(MinSnapError::TooFew(waypoints.len()))
}

/// The count (before anything is allocated), finiteness and order of the
/// waypoints.
fn check(waypoints: &[Waypoint]) -> Result<(), MinSnapError> {
    match waypoints.len() {
        n if n < 2 => return Err(MinSnapError::TooFew(n)),
        n if n > MAX_WAYPOINTS => return Err(MinSnapError::TooMany(n)),
        _ => {}
    }
    let mut previous = f64::NEG_INFINITY;
    for (index, w) in waypoints.iter().enumerate() {
        let fields = [
            ("t", w.t.is_finite()),
            ("position", w.pos.iter().all(|x| x.is_finite())),
            ("yaw", w.yaw.is_finite()),
        ];
        if let Some((what, _)) = fields.iter().find(|(_, ok)| !ok) {
            return Err(MinSnapError::NotFinite { index, what });
        }
        if w.t <= previous {
            return Err(MinSnapError::NotIncreasing {
                index,
                t: w.t,
                previous,
            });
        }
        previous = w.t;
    }
    Ok(())
}

/// k!/(k−j)!: the j-th derivative of sᵏ at s = 1 (and j! at s = 0 for k = j).
fn falling(k: usize, j: usize) -> f64 {
    (0..j).map(|m| (k - m) as f64).product()
}

/// The largest column sum of |a|.
fn one_norm(a: &DMatrix<f64>) -> f64 {
    a.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use quadsmc_core::Trajectory;

    fn waypoints() -> Vec<Waypoint> {
        let w = |t: f64, x: f64, y: f64, z: f64, yaw: f64| Waypoint {
            t,
            pos: Vector3::new(x, y, z),
            yaw,
        };
        vec![
            w(0.0, 0.0, 0.0, 1.0, 0.0),
            w(2.0, 2.0, 1.0, 1.5, 0.5),
            w(3.5, 3.0, -1.0, 2.0, 1.0),
            w(6.0, 0.5, -2.0, 1.2, -0.3),
            w(8.0, 0.0, 0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn passes_the_waypoints_at_their_times_and_rests_at_the_ends() {
        let wps = waypoints();
        let p = min_snap(&wps).unwrap();
        for w in &wps {
            let r = p.reference(w.t);
            assert!((r.pos - w.pos).norm() < 1e-10, "{:?} vs {:?}", r.pos, w.pos);
            assert!((r.yaw - w.yaw).abs() < 1e-10);
        }
        for t in [0.0, 8.0] {
            // Just inside the ends, the evaluated segment's derivatives.
            let inside = p.reference(if t == 0.0 { 1e-12 } else { 8.0 - 1e-12 });
            for v in [inside.vel, inside.acc, inside.jerk] {
                assert!(v.norm() < 1e-8, "{v:?} at {t}");
            }
            assert!(inside.yaw_rate.abs() < 1e-8 && inside.yaw_acc.abs() < 1e-8);
        }
        // Held at rest outside.
        assert_eq!(
            p.reference(-3.0),
            quadsmc_core::Reference::hold(wps[0].pos, 0.0)
        );
        let after = p.reference(30.0);
        assert!((after.pos - wps[4].pos).norm() < 1e-10 && after.vel == Vector3::zeros());
    }

    #[test]
    fn derivatives_are_continuous_at_interior_waypoints() {
        let wps = waypoints();
        let p = min_snap(&wps).unwrap();
        // Left and right of each interior waypoint, the derivative d as
        // evaluated on each side's segment, up to the 6th (via the
        // coefficients for 5 and 6, which the reference does not carry).
        for (i, w) in wps.iter().enumerate().take(4).skip(1) {
            let (l, r) = (p.reference(w.t - 1e-9), p.reference(w.t + 1e-9));
            for (name, a, b) in [
                ("vel", l.vel, r.vel),
                ("acc", l.acc, r.acc),
                ("jerk", l.jerk, r.jerk),
                ("snap", l.snap, r.snap),
            ] {
                assert!((a - b).norm() < 1e-6 * (1.0 + a.norm()), "{name} at {i}");
            }
            let (hl, hr) = (w.t - wps[i - 1].t, wps[i + 1].t - w.t);
            for c in 0..4 {
                for j in 5..=6 {
                    let left: f64 = (j..COEFFICIENTS)
                        .map(|k| falling(k, j) * p.segments()[i - 1][c][k])
                        .sum::<f64>()
                        / hl.powi(j as i32);
                    let right = falling(j, j) * p.segments()[i][c][j] / hr.powi(j as i32);
                    assert!(
                        (left - right).abs() < 1e-8 * (1.0 + left.abs()),
                        "derivative {j} of channel {c} at {i}: {left} vs {right}"
                    );
                }
            }
        }
    }

    /// Coefficients (ascending powers of t) of the product of two
    /// polynomials.
    fn times(a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                out[i + j] += x * y;
            }
        }
        out
    }

    fn eval(c: &[f64], t: f64) -> f64 {
        c.iter().rev().fold(0.0, |acc, x| acc * t + x)
    }

    fn derive(c: &[f64]) -> Vec<f64> {
        c.iter()
            .enumerate()
            .skip(1)
            .map(|(k, x)| k as f64 * x)
            .collect()
    }

    #[test]
    fn no_admissible_variation_lowers_the_snap_cost() {
        // J is stationary at the minimiser: for every variation b that
        // keeps the constraints (b = 0 at the waypoints, C³, zero with its
        // first three derivatives at the ends), ∫ p⁗·b⁗ dt = 0. Take the
        // variation about interior waypoint i
        // b(t) = (t − t_i)·((t − t_{i−1})(t_{i+1} − t))⁴ on [t_{i−1}, t_{i+1}],
        // 0 elsewhere: it moves the derivatives at t_i, which the
        // continuity of the 4th to 6th derivatives is what makes stationary.
        let wps = waypoints();
        let p = min_snap(&wps).unwrap();
        for i in 1..wps.len() - 1 {
            let (a, m, z) = (wps[i - 1].t, wps[i].t, wps[i + 1].t);
            let window = times(&[-a, 1.0], &[z, -1.0]);
            let mut b = vec![-m, 1.0];
            for _ in 0..4 {
                b = times(&b, &window);
            }
            let b4 = derive(&derive(&derive(&derive(&b))));
            for c in 0..4 {
                let (mut cross, mut scale) = (0.0, 0.0);
                // Simpson on a fine grid; the integrand has degree 8.
                let steps = 2000;
                let dt = (z - a) / steps as f64;
                for q in 0..=steps {
                    let t = a + q as f64 * dt;
                    let r = p.reference(t.clamp(a + 1e-12, z - 1e-12));
                    let snap = match c {
                        3 => {
                            // ψ's 4th derivative from its coefficients.
                            let seg = usize::from(t >= m) + i - 1;
                            let h = wps[seg + 1].t - wps[seg].t;
                            let s = (t - wps[seg].t) / h;
                            (4..COEFFICIENTS)
                                .map(|k| {
                                    falling(k, 4) * p.segments()[seg][3][k] * s.powi(k as i32 - 4)
                                })
                                .sum::<f64>()
                                / h.powi(4)
                        }
                        _ => r.snap[c],
                    };
                    let w = if q == 0 || q == steps {
                        1.0
                    } else if q % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let f = snap * eval(&b4, t);
                    cross += w * f * dt / 3.0;
                    scale += w * f.abs() * dt / 3.0;
                }
                assert!(
                    cross.abs() < 1e-9 * scale,
                    "waypoint {i}, channel {c}: {cross} against {scale}"
                );
            }
        }
    }

    #[test]
    fn refuses_bad_waypoints() {
        let wps = waypoints();
        assert_eq!(min_snap(&wps[..1]), Err(MinSnapError::TooFew(1)));
        assert_eq!(min_snap(&[]), Err(MinSnapError::TooFew(0)));
        let many = vec![wps[0]; MAX_WAYPOINTS + 1];
        assert_eq!(min_snap(&many), Err(MinSnapError::TooMany(65)));
        let mut late = wps.clone();
        late[2].t = 2.0;
        assert_eq!(
            min_snap(&late),
            Err(MinSnapError::NotIncreasing {
                index: 2,
                t: 2.0,
                previous: 2.0
            })
        );
        let mut nan = wps.clone();
        nan[3].pos.y = f64::NAN;
        assert_eq!(
            min_snap(&nan),
            Err(MinSnapError::NotFinite {
                index: 3,
                what: "position"
            })
        );
        // Gaps of 10⁻⁴ s against seconds: refused for its conditioning.
        let mut squeezed = wps.clone();
        squeezed[2].t = squeezed[1].t + 1e-4;
        assert!(matches!(
            min_snap(&squeezed),
            Err(MinSnapError::IllConditioned(c)) if c > MAX_CONDITION
        ));
    }

    #[test]
    fn two_waypoints_give_the_rest_to_rest_septic() {
        // From rest at 0 to rest at 1 in time T: the unique degree-7
        // polynomial with zero 1st..3rd derivatives at both ends,
        // 35s⁴ − 84s⁵ + 70s⁶ − 20s⁷.
        let a = Waypoint {
            t: 1.0,
            pos: Vector3::zeros(),
            yaw: 0.0,
        };
        let b = Waypoint {
            t: 3.0,
            pos: Vector3::new(1.0, 2.0, -1.0),
            yaw: 0.5,
        };
        let p = min_snap(&[a, b]).unwrap();
        for q in 0..=10 {
            let s = q as f64 / 10.0;
            let f = 35.0 * s.powi(4) - 84.0 * s.powi(5) + 70.0 * s.powi(6) - 20.0 * s.powi(7);
            let r = p.reference(1.0 + 2.0 * s);
            assert!((r.pos - b.pos * f).norm() < 1e-12, "{s}");
            assert!((r.yaw - 0.5 * f).abs() < 1e-12);
        }
    }
}
