//! The `[trajectory]` table into its checked kind (docs/trajectories.md):
//! every error names the key and the value.

use std::f64::consts::TAU;
use std::path::Path;
use std::sync::Arc;

use quadsmc_core::{Circle, CircleYaw, Helix, Hover, Lemniscate};

use crate::trajectory::{min_snap, recorded, MinSnapError, Waypoint, MAX_WAYPOINTS};

use super::schema::{RawTrajectory, RawWaypoint};
use super::*;

impl RawTrajectory {
    /// The checked trajectory; a CSV file's relative path is read from
    /// `base` (the current directory without one).
    pub(super) fn validate(self, base: Option<&Path>) -> Result<TrajectorySpec, ScenarioError> {
        Ok(match self {
            RawTrajectory::Helix {
                radius,
                omega,
                phase,
                z0,
                climb_rate,
                yaw_amplitude,
                yaw_omega,
            } => {
                let p = Helix::paper();
                let pick =
                    |field: &str, v: Option<f64>, default: f64| finite(field, v.unwrap_or(default));
                TrajectorySpec::Helix(Helix {
                    radius: pick("trajectory.radius", radius, p.radius)?,
                    omega: pick("trajectory.omega", omega, p.omega)?,
                    phase: pick("trajectory.phase", phase, p.phase)?,
                    z0: pick("trajectory.z0", z0, p.z0)?,
                    climb_rate: pick("trajectory.climb_rate", climb_rate, p.climb_rate)?,
                    yaw_amplitude: pick(
                        "trajectory.yaw_amplitude",
                        yaw_amplitude,
                        p.yaw_amplitude,
                    )?,
                    yaw_omega: pick("trajectory.yaw_omega", yaw_omega, p.yaw_omega)?,
                })
            }
            RawTrajectory::Hover { position, yaw } => TrajectorySpec::Hover(Hover {
                pos: vector("trajectory.position", position)?,
                yaw: finite("trajectory.yaw", yaw.unwrap_or(0.0))?,
            }),
            RawTrajectory::Circle {
                center,
                radius,
                omega,
                period,
                phase,
                height,
                heading,
                yaw,
            } => {
                let yaw = match (heading.as_deref(), yaw) {
                    (None | Some("fixed"), yaw) => {
                        CircleYaw::Fixed(finite("trajectory.yaw", yaw.unwrap_or(0.0))?)
                    }
                    (Some("tangent"), None) => CircleYaw::Tangent,
                    (Some("tangent"), Some(y)) => {
                        return Err(invalid(
                            "trajectory.yaw",
                            y,
                            "must be left out with heading = \"tangent\" (the heading follows the velocity)",
                        ))
                    }
                    (Some(other), _) => {
                        return Err(invalid(
                            "trajectory.heading",
                            format!("\"{other}\""),
                            "must be \"fixed\" or \"tangent\"",
                        ))
                    }
                };
                TrajectorySpec::Circle(Circle {
                    center: center_of(center)?,
                    radius: positive("trajectory.radius", radius)?,
                    omega: rate("circle", omega, period)?,
                    phase: finite("trajectory.phase", phase.unwrap_or(0.0))?,
                    height: finite("trajectory.height", height)?,
                    yaw,
                })
            }
            RawTrajectory::Lemniscate {
                center,
                amplitude,
                omega,
                period,
                phase,
                height,
                yaw,
            } => TrajectorySpec::Lemniscate(Lemniscate {
                center: center_of(center)?,
                amplitude: positive("trajectory.amplitude", amplitude)?,
                omega: rate("lemniscate", omega, period)?,
                phase: finite("trajectory.phase", phase.unwrap_or(0.0))?,
                height: finite("trajectory.height", height)?,
                yaw: finite("trajectory.yaw", yaw.unwrap_or(0.0))?,
            }),
            RawTrajectory::MinSnap { waypoints } => {
                TrajectorySpec::MinSnap(Arc::new(min_snap_of(&waypoints)?))
            }
            RawTrajectory::Csv { path } => {
                let file = match base {
                    Some(dir) if Path::new(&path).is_relative() => dir.join(&path),
                    _ => Path::new(&path).to_path_buf(),
                };
                let read = recorded::read(&file).map_err(|e| {
                    invalid("trajectory.path", format!("\"{path}\""), &e.to_string())
                })?;
                TrajectorySpec::Csv(Arc::new(read))
            }
        })
    }
}

/// `trajectory.center`, [0, 0] when left out.
fn center_of(center: Option<[f64; 2]>) -> Result<[f64; 2], ScenarioError> {
    let c = center.unwrap_or([0.0, 0.0]);
    for x in c {
        finite("trajectory.center", x)?;
    }
    Ok(c)
}

/// ω of a periodic kind: `omega` (rad/s, finite) or 2π/`period` (s,
/// > 0), exactly one of them given.
fn rate(kind: &str, omega: Option<f64>, period: Option<f64>) -> Result<f64, ScenarioError> {
    match (omega, period) {
        (Some(w), None) => finite("trajectory.omega", w),
        (None, Some(p)) => Ok(TAU / positive("trajectory.period", p)?),
        (Some(_), Some(p)) => Err(invalid(
            "trajectory.period",
            p,
            "give either trajectory.omega or trajectory.period, not both",
        )),
        (None, None) => Err(invalid(
            "trajectory.kind",
            format!("\"{kind}\""),
            "needs trajectory.omega (rad/s) or trajectory.period (s)",
        )),
    }
}

/// The minimum-snap trajectory of the waypoints, each checked by its key.
fn min_snap_of(raw: &[RawWaypoint]) -> Result<crate::trajectory::Piecewise, ScenarioError> {
    let count = raw.len();
    if count < 2 {
        return Err(invalid(
            "trajectory.waypoints",
            count,
            "must hold at least 2 waypoints",
        ));
    }
    if count > MAX_WAYPOINTS {
        return Err(invalid(
            "trajectory.waypoints",
            count,
            &format!("must hold at most {MAX_WAYPOINTS} waypoints (a longer route can be a CSV trajectory)"),
        ));
    }
    let mut waypoints = Vec::with_capacity(count);
    for (i, w) in raw.iter().enumerate() {
        let field = |name: &str| format!("trajectory.waypoints[{i}].{name}");
        let t = finite(&field("t"), w.t)?;
        if let Some(previous) = waypoints.last().map(|p: &Waypoint| p.t) {
            if t <= previous {
                return Err(invalid(
                    &field("t"),
                    t,
                    &format!(
                        "must be greater than trajectory.waypoints[{}].t ({previous})",
                        i - 1
                    ),
                ));
            }
        }
        waypoints.push(Waypoint {
            t,
            pos: vector(&field("position"), w.position)?,
            yaw: finite(&field("yaw"), w.yaw.unwrap_or(0.0))?,
        });
    }
    min_snap(&waypoints).map_err(|e| match e {
        MinSnapError::IllConditioned(condition) => invalid(
            "trajectory.waypoints",
            condition,
            "is the condition number of the minimum-snap system these waypoint times give: \
             must be at most 1e12 (make the gaps between the times closer to one another)",
        ),
        other => invalid("trajectory.waypoints", count, &other.to_string()),
    })
}
