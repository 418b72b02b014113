//! A trajectory read from a CSV file: timed samples of position and yaw,
//! with their derivatives where the file gives them, interpolated
//! piecewise.
//!
//! The file: a header naming the columns, then one sample a line, values
//! separated by commas; blank lines and lines starting with `#` are
//! skipped. The columns, in any order:
//!
//! | columns | | interpolation of the channel |
//! |---|---|---|
//! | `t`, `x`, `y`, `z`, `yaw` | required | natural cubic spline (C²) |
//! | `vx`, `vy`, `vz` (all three) | optional | cubic Hermite on x, y, z (C¹) |
//! | `ax`, `ay`, `az` (all three, with the velocities) | optional | quintic Hermite on x, y, z (C²) |
//! | `yaw_rate` | optional | cubic Hermite on ψ |
//! | `yaw_acc` (with `yaw_rate`) | optional | quintic Hermite on ψ |
//!
//! `t` (s) strictly increasing, at least two samples, every value finite.
//! Before the first sample the reference holds it at rest, after the
//! last it holds the last at rest.
//!
//! Interpolation error of a smooth f on a gap h (per sample gap):
//! quintic Hermite |f − p| ≤ h⁶/46080·max|f⁽⁶⁾|, cubic Hermite
//! h⁴/384·max|f⁗|; the natural spline is O(h⁴) away from the ends, O(h²)
//! within a few samples of them (its second derivative is 0 there).

use std::path::Path;

use super::piecewise::{Piecewise, Segment, COEFFICIENTS};

/// The largest file read (bytes), checked before it is read: 32 MiB.
pub const MAX_CSV_BYTES: u64 = 32 << 20;

/// The most samples (rows) a file may hold: 200 000 (51 MB of segments,
/// 200 s at 1 kHz), checked as the rows are counted, before the samples
/// are stored.
pub const MAX_CSV_ROWS: usize = 200_000;

/// The columns a file may have.
const COLUMNS: [&str; 13] = [
    "t", "x", "y", "z", "yaw", "vx", "vy", "vz", "yaw_rate", "ax", "ay", "az", "yaw_acc",
];

/// Why a CSV trajectory could not be read.
#[derive(Debug, thiserror::Error)]
pub enum RecordedError {
    /// The file could not be opened or read.
    #[error("cannot read it: {0}")]
    Io(#[from] std::io::Error),
    /// Larger than [`MAX_CSV_BYTES`].
    #[error("is {0} bytes, more than the {MAX_CSV_BYTES} a trajectory file may have")]
    TooLarge(u64),
    /// More than [`MAX_CSV_ROWS`] samples.
    #[error("has more than {MAX_CSV_ROWS} samples")]
    TooManyRows,
    /// Fewer than two samples.
    #[error("has {0} samples: needs at least 2")]
    TooFew(usize),
    /// The header is missing a required column, names one twice, names
    /// an unknown one, or gives part of a group.
    #[error("header: {0}")]
    Header(String),
    /// A row is not as the header says.
    #[error("line {line}: {message}")]
    Row {
        /// The line in the file (from 1).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// The trajectory in the CSV file at `path`.
pub fn read(path: &Path) -> Result<Piecewise, RecordedError> {
    let size = std::fs::metadata(path)?.len();
    if size > MAX_CSV_BYTES {
        return Err(RecordedError::TooLarge(size));
    }
    let text = std::fs::read_to_string(path)?;
    parse(&text)
}

/// The trajectory of CSV text (see the module's documentation).
pub fn parse(text: &str) -> Result<Piecewise, RecordedError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (_, header) = lines.next().ok_or(RecordedError::TooFew(0))?;
    let slots = header_slots(header)?;
    let rows = text.lines().count();
    if rows > MAX_CSV_ROWS + 1 {
        // A bound on the samples before any is stored: each is one line.
        let samples = lines.clone().take(MAX_CSV_ROWS + 1).count();
        if samples > MAX_CSV_ROWS {
            return Err(RecordedError::TooManyRows);
        }
    }
    let given: Vec<bool> = slots.iter().map(Option::is_some).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); COLUMNS.len()];
    let width = slots.iter().flatten().count();
    let mut previous = f64::NEG_INFINITY;
    for (line, row) in lines {
        let values: Vec<&str> = row.split(',').map(str::trim).collect();
        if values.len() != width {
            return Err(RecordedError::Row {
                line,
                message: format!("{} values, the header names {width}", values.len()),
            });
        }
        for (c, slot) in slots.iter().enumerate() {
            let Some(at) = *slot else { continue };
            let raw = values.get(at).copied().unwrap_or("");
            let x: f64 = raw
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| RecordedError::Row {
                    line,
                    message: format!("`{}` = \"{raw}\": must be a finite number", COLUMNS[c]),
                })?;
            if c == 0 {
                if x <= previous {
                    return Err(RecordedError::Row {
                        line,
                        message: format!(
                            "`t` = {x}: must be greater than the previous sample's {previous}"
                        ),
                    });
                }
                previous = x;
            }
            if let Some(column) = columns.get_mut(c) {
                column.push(x);
            }
        }
    }
    let t = &columns[0];
    if t.len() < 2 {
        return Err(RecordedError::TooFew(t.len()));
    }
    let get = |name: &str| {
        let c = COLUMNS.iter().position(|n| *n == name).unwrap_or(0);
        given[c].then(|| columns[c].as_slice())
    };
    let channels = [
        ("x", "vx", "ax"),
        ("y", "vy", "ay"),
        ("z", "vz", "az"),
        ("yaw", "yaw_rate", "yaw_acc"),
    ]
    .map(|(p, v, a)| {
        let p = get(p).unwrap_or(&[]);
        interpolate(t, p, get(v), get(a))
    });
    let segments: Vec<Segment> = (0..t.len() - 1)
        .map(|i| [0, 1, 2, 3].map(|c| channels[c][i]))
        .collect();
    Piecewise::new(t.clone(), segments).ok_or(RecordedError::TooFew(t.len()))
}

/// Where each of [`COLUMNS`] is in a row, checking the header.
fn header_slots(header: &str) -> Result<Vec<Option<usize>>, RecordedError> {
    let mut slots = vec![None; COLUMNS.len()];
    for (at, name) in header.split(',').map(str::trim).enumerate() {
        let Some(c) = COLUMNS.iter().position(|n| *n == name) else {
            return Err(RecordedError::Header(format!(
                "unknown column `{name}`: must be one of {}",
                COLUMNS.join(", ")
            )));
        };
        if slots[c].replace(at).is_some() {
            return Err(RecordedError::Header(format!("column `{name}` twice")));
        }
    }
    let has = |name: &str| {
        COLUMNS
            .iter()
            .position(|n| *n == name)
            .is_some_and(|c| slots[c].is_some())
    };
    for name in ["t", "x", "y", "z", "yaw"] {
        if !has(name) {
            return Err(RecordedError::Header(format!("no column `{name}`")));
        }
    }
    for group in [["vx", "vy", "vz"], ["ax", "ay", "az"]] {
        let count = group.iter().filter(|n| has(n)).count();
        if count != 0 && count != 3 {
            return Err(RecordedError::Header(format!(
                "give all of `{}` or none",
                group.join("`, `")
            )));
        }
    }
    for (needs, what) in [("vx", "ax"), ("yaw_rate", "yaw_acc")] {
        if has(what) && !has(needs) {
            return Err(RecordedError::Header(format!(
                "column `{what}` needs the first derivative's (`{needs}`) too"
            )));
        }
    }
    Ok(slots)
}

/// One channel's segments in normalised time s = (t − t_i)/h_i: quintic
/// Hermite with `vel` and `acc`, cubic Hermite with `vel`, else the
/// natural cubic spline.
fn interpolate(
    t: &[f64],
    pos: &[f64],
    vel: Option<&[f64]>,
    acc: Option<&[f64]>,
) -> Vec<[f64; COEFFICIENTS]> {
    let spline;
    let vel = match vel {
        Some(v) => v,
        None => {
            spline = natural_spline_slopes(t, pos);
            &spline
        }
    };
    (0..t.len() - 1)
        .map(|i| {
            let h = t[i + 1] - t[i];
            let (p0, p1) = (pos[i], pos[i + 1]);
            let (v0, v1) = (vel[i] * h, vel[i + 1] * h);
            let mut c = [0.0; COEFFICIENTS];
            match acc {
                Some(a) => {
                    // p(0), p'(0), p''(0), p(1), p'(1), p''(1) in s.
                    let (a0, a1) = (a[i] * h * h, a[i + 1] * h * h);
                    let d = p1 - p0;
                    c[0] = p0;
                    c[1] = v0;
                    c[2] = a0 / 2.0;
                    c[3] = 10.0 * d - 6.0 * v0 - 4.0 * v1 - (3.0 * a0 - a1) / 2.0;
                    c[4] = -15.0 * d + 8.0 * v0 + 7.0 * v1 + (3.0 * a0 - 2.0 * a1) / 2.0;
                    c[5] = 6.0 * d - 3.0 * v0 - 3.0 * v1 - (a0 - a1) / 2.0;
                }
                None => {
                    // p(0), p'(0), p(1), p'(1) in s (the spline is this
                    // Hermite cubic with the spline's own slopes).
                    c[0] = p0;
                    c[1] = v0;
                    c[2] = 3.0 * (p1 - p0) - 2.0 * v0 - v1;
                    c[3] = 2.0 * (p0 - p1) + v0 + v1;
                }
            }
            c
        })
        .collect()
}

/// The slopes at the samples of the natural cubic spline through them
/// (zero second derivative at both ends): the second derivatives M_i
/// solve h_{i−1}·M_{i−1} + 2(h_{i−1} + h_i)·M_i + h_i·M_{i+1} =
/// 6·(δ_i − δ_{i−1}), δ_i = (p_{i+1} − p_i)/h_i, M₀ = M_n = 0 (by the
/// tridiagonal elimination, stable as the system is diagonally
/// dominant); then v_i = δ_i − h_i·(2M_i + M_{i+1})/6 and v_n = δ_{n−1} +
/// h_{n−1}·(M_{n−1} + 2M_n)/6.
fn natural_spline_slopes(t: &[f64], p: &[f64]) -> Vec<f64> {
    let n = t.len() - 1;
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n).map(|i| (p[i + 1] - p[i]) / h[i]).collect();
    let mut m = vec![0.0; n + 1];
    if n >= 2 {
        // Unknowns M_1 … M_{n−1}: forward elimination, back substitution.
        let size = n - 1;
        let mut diag = vec![0.0; size];
        let mut rhs = vec![0.0; size];
        for k in 0..size {
            let i = k + 1;
            diag[k] = 2.0 * (h[i - 1] + h[i]);
            rhs[k] = 6.0 * (delta[i] - delta[i - 1]);
            if k > 0 {
                let factor = h[i - 1] / diag[k - 1];
                diag[k] -= factor * h[i - 1];
                rhs[k] -= factor * rhs[k - 1];
            }
        }
        for k in (0..size).rev() {
            let i = k + 1;
            let next = if k + 1 < size { m[i + 1] } else { 0.0 };
            m[i] = (rhs[k] - h[i] * next) / diag[k];
        }
    }
    let mut v: Vec<f64> = (0..n)
        .map(|i| delta[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0)
        .collect();
    v.push(delta[n - 1] + h[n - 1] * (m[n - 1] + 2.0 * m[n]) / 6.0);
    v
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use quadsmc_core::{Helix, Trajectory};
    use std::fmt::Write;

    /// The paper's helix sampled every `h` s over [0, 20] with the columns
    /// `columns` (a subset of the helix's derivatives).
    fn sampled(h: f64, velocity: bool, acceleration: bool) -> String {
        let helix = Helix::<f64>::paper();
        let mut text = String::from("# the paper's helix\nt, x, y, z, yaw");
        if velocity {
            text.push_str(", vx, vy, vz, yaw_rate");
        }
        if acceleration {
            text.push_str(", ax, ay, az, yaw_acc");
        }
        text.push('\n');
        let n = (20.0 / h).round() as usize;
        for k in 0..=n {
            let t = k as f64 * h;
            let r = helix.reference(t);
            let (p, v, a) = (r.pos, r.vel, r.acc);
            write!(text, "{t}, {}, {}, {}, {}", p.x, p.y, p.z, r.yaw).unwrap();
            if velocity {
                write!(text, ", {}, {}, {}, {}", v.x, v.y, v.z, r.yaw_rate).unwrap();
            }
            if acceleration {
                write!(text, ", {}, {}, {}, {}", a.x, a.y, a.z, r.yaw_acc).unwrap();
            }
            text.push('\n');
        }
        text
    }

    /// The largest position and yaw gaps to the helix on a 1 ms grid over
    /// [from, until].
    fn gaps(p: &Piecewise, from: f64, until: f64) -> (f64, f64) {
        let helix = Helix::<f64>::paper();
        let n = ((until - from) / 1e-3).round() as usize;
        (0..=n)
            .map(|k| from + k as f64 * 1e-3)
            .map(|t| (p.reference(t), helix.reference(t)))
            .map(|(a, b)| ((a.pos - b.pos).amax(), (a.yaw - b.yaw).abs()))
            .fold((0.0, 0.0), |(m, y), (a, b)| {
                (f64::max(m, a), f64::max(y, b))
            })
    }

    #[test]
    fn a_sampled_helix_comes_back_within_the_interpolation_error() {
        // R = 5, ω = 0.5: |x⁽ᵏ⁾| ≤ 5·0.5ᵏ; yaw A = 0.01, ω_ψ = 1.
        let h: f64 = 0.1;
        let quintic = parse(&sampled(h, true, true)).unwrap();
        let (pos, yaw) = gaps(&quintic, 0.0, 20.0);
        let bound = |d: i32, scale: f64, amplitude: f64, omega: f64| {
            h.powi(d) / scale * amplitude * omega.powi(d)
        };
        assert!(pos <= bound(6, 46080.0, 5.0, 0.5) + 1e-13, "{pos}");
        assert!(yaw <= bound(6, 46080.0, 0.01, 1.0) + 1e-15, "{yaw}");
        let cubic = parse(&sampled(h, true, false)).unwrap();
        let (pos, yaw) = gaps(&cubic, 0.0, 20.0);
        assert!(pos <= bound(4, 384.0, 5.0, 0.5), "{pos}");
        assert!(
            pos > bound(6, 46080.0, 5.0, 0.5),
            "the cubic is not the quintic"
        );
        assert!(yaw <= bound(4, 384.0, 0.01, 1.0), "{yaw}");
        // The natural spline: the clamped spline's 5h⁴/384·max|f⁗| two
        // seconds (20 samples) in from the ends; O(h²) at the ends.
        let natural = parse(&sampled(h, false, false)).unwrap();
        let (pos, _) = gaps(&natural, 2.0, 18.0);
        assert!(pos <= 5.0 * bound(4, 384.0, 5.0, 0.5), "{pos}");
        let (pos, _) = gaps(&natural, 0.0, 20.0);
        assert!(pos <= h * h * 5.0 * 0.25, "{pos}");
        // Derivatives follow too (the quintic's acceleration to h⁴).
        let r = quintic.reference(7.33);
        let e = Helix::<f64>::paper().reference(7.33);
        assert!((r.acc - e.acc).amax() < 1e-5 && (r.jerk - e.jerk).amax() < 1e-3);
        // Held at rest outside the samples.
        let after = quintic.reference(25.0);
        let end = Helix::<f64>::paper().reference(20.0);
        assert!((after.pos - end.pos).amax() < 1e-12 && after.vel.amax() == 0.0);
    }

    #[test]
    fn the_interpolants_meet_the_samples_and_their_derivatives() {
        let text = "t,x,y,z,yaw,vx,vy,vz,ax,ay,az\n0,0,0,1,0,1,0,0,0,0,0\n0.5,1,2,1,0.1,0,1,0,2,0,0\n2,0,1,3,-0.2,0,0,0,0,0,1\n";
        let p = parse(text).unwrap();
        let r = p.reference(0.5 + 1e-12);
        assert!((r.pos.y - 2.0).abs() < 1e-9 && (r.vel.y - 1.0).abs() < 1e-9);
        assert!((r.acc.x - 2.0).abs() < 1e-6 && (r.yaw - 0.1).abs() < 1e-9);
        let l = p.reference(0.5 - 1e-12);
        assert!((l.acc - r.acc).amax() < 1e-6, "C² at a sample");
        // The natural spline's yaw: C² at the samples, ψ̈ = 0 at the ends.
        assert!((l.yaw_acc - r.yaw_acc).abs() < 1e-6);
        assert!(p.reference(1e-12).yaw_acc.abs() < 1e-6);
        assert!(p.reference(2.0 - 1e-12).yaw_acc.abs() < 1e-6);
    }

    fn message(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn refuses_bad_files_naming_the_line_and_column() {
        assert_eq!(
            message("t,x,y,z,yaw\n0,0,0,0,0\n1,0,abc,0,0\n"),
            "line 3: `y` = \"abc\": must be a finite number"
        );
        assert_eq!(
            message("t,x,y,z,yaw\n0,0,0,0,0\n1,0,0,inf,0\n"),
            "line 3: `z` = \"inf\": must be a finite number"
        );
        assert_eq!(
            message("t,x,y,z,yaw\n0,0,0,0,0\n# a comment\n0,1,0,0,0\n"),
            "line 4: `t` = 0: must be greater than the previous sample's 0"
        );
        assert_eq!(
            message("t,x,y,z,yaw\n0,0,0,0,0\n1,0,0\n"),
            "line 3: 3 values, the header names 5"
        );
        assert_eq!(
            message("t,x,y,z,yaw\n0,0,0,0,0\n"),
            "has 1 samples: needs at least 2"
        );
        assert_eq!(message(""), "has 0 samples: needs at least 2");
        assert_eq!(message("t,x,y,yaw\n"), "header: no column `z`");
        assert_eq!(
            message("t,x,y,z,yaw,vx\n"),
            "header: give all of `vx`, `vy`, `vz` or none"
        );
        assert_eq!(
            message("t,x,y,z,yaw,ax,ay,az\n"),
            "header: column `ax` needs the first derivative's (`vx`) too"
        );
        assert_eq!(message("t,x,y,z,yaw,x\n"), "header: column `x` twice");
        assert!(message("t,x,y,z,yaw,speed\n").starts_with("header: unknown column `speed`"));
        let mut long = String::from("t,x,y,z,yaw\n");
        for k in 0..=MAX_CSV_ROWS {
            writeln!(long, "{k},0,0,0,0").unwrap();
        }
        assert_eq!(
            message(&long),
            format!("has more than {MAX_CSV_ROWS} samples")
        );
    }
}
