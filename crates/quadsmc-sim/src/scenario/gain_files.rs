//! Gain files: a controller's gains for one vehicle kept in their own
//! TOML file (what a tuning study writes), named per controller by a
//! scenario's `[controller.gains]`:
//!
//! ```toml
//! # gains/x500/pc.toml
//! controller = "pc"          # the controller the gains are for
//! vehicle = "x500"           # the preset they were found on
//! filter_omega = 31.4        # optional, as [controller] filter_omega
//! [study]                    # optional: how they were found, kept as written
//! seed = 1
//! [pc]                       # optional tables, as [controller.pc] ...
//! c_att = [11.3, 11.3, 10.0]
//! [bounds]                   # ... [controller.bounds], [controller.bsmc],
//! [bsmc]                     # [controller.se3], [controller.px4]
//! ```
//!
//! The controller named is built from the vehicle rule's gains (or the
//! paper's, `gain_rule`), then the file's, then the scenario's own tables:
//! the scenario being edited has the last word, field by field. A path is
//! read from the scenario file's directory (the current directory for a
//! built-in scenario or a dict).

use std::path::Path;

use quadsmc_core::registry::KindNames;
use quadsmc_core::{PcBounds, PcGains, Px4Gains, Se3Gains, SwitchingGains};
use serde::Deserialize;

use super::overrides::Overrides;
use super::schema::RawController;
use super::{invalid, positive, ScenarioError};
use crate::controllers::{ControllerKind, Tuning};

/// The largest gain file read (a tuned set is a few kB): a path to a
/// device or a huge file is refused, not read to its end.
const MAX_BYTES: u64 = 1 << 20;

/// The text of `file` when it has at most `max` bytes.
fn read_at_most(file: &Path, max: u64) -> std::io::Result<String> {
    use std::io::Read;
    let mut text = String::new();
    std::fs::File::open(file)?
        .take(max + 1)
        .read_to_string(&mut text)?;
    if text.len() as u64 > max {
        return Err(std::io::Error::other(format!("longer than {max} bytes")));
    }
    Ok(text)
}

/// A gain file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGainFile {
    controller: String,
    vehicle: String,
    filter_omega: Option<f64>,
    study: Option<toml::Table>,
    pc: Option<Overrides<PcGains<f64>>>,
    bounds: Option<Overrides<PcBounds<f64>>>,
    bsmc: Option<Overrides<SwitchingGains<f64>>>,
    se3: Option<Overrides<Se3Gains<f64>>>,
    px4: Option<Overrides<Px4Gains<f64>>>,
}

/// One controller's gains from its file, the rule's beneath them and the
/// scenario's own tables above.
#[derive(Clone, Debug, PartialEq)]
pub struct OwnGains {
    /// The controller they are for.
    pub controller: ControllerKind,
    /// The file, as the scenario names it.
    pub path: String,
    /// The gains the controller is built from.
    pub tuning: Tuning,
    /// Its command filter's ω (rad/s).
    pub filter_omega: f64,
    /// The file's `[study]`: how the gains were found, as written (not
    /// applied).
    pub study: Option<toml::Table>,
}

/// The gain file `path` named by `[controller.gains] <key>`, for a scenario
/// of the preset `vehicle` read from `base`: its tables over `rule`, then
/// the scenario's `own` tables over those; `filter_omega` the scenario's,
/// else the file's, else `rule_filter`.
pub(super) fn read(
    key: &str,
    path: &str,
    base: Option<&Path>,
    vehicle: &str,
    rule: Tuning,
    rule_filter: f64,
    own: &RawController,
) -> Result<OwnGains, ScenarioError> {
    let field = format!("controller.gains.{key}");
    let controller: ControllerKind = key.parse().map_err(|_| {
        invalid(
            "controller.gains",
            format!("\"{key}\""),
            &format!("must name a controller, one of {KindNames}"),
        )
    })?;
    let file = match base {
        Some(dir) if Path::new(path).is_relative() => dir.join(path),
        _ => Path::new(path).to_path_buf(),
    };
    let text = read_at_most(&file, MAX_BYTES).map_err(|e| {
        invalid(
            &field,
            format!("\"{path}\""),
            &format!("cannot be read: {e}"),
        )
    })?;
    let in_file = format!("{field} (\"{path}\")");
    let de = toml::Deserializer::parse(&text).map_err(|e| ScenarioError::Parse {
        field: in_file.clone(),
        message: e.message().to_string(),
    })?;
    let raw: RawGainFile =
        serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::Parse {
            field: format!("{in_file} {}", e.path()),
            message: e.into_inner().message().to_string(),
        })?;
    if raw.controller != key {
        return Err(invalid(
            &format!("{in_file} controller"),
            format!("\"{}\"", raw.controller),
            &format!("must be \"{key}\", the controller the scenario gives the file to"),
        ));
    }
    if raw.vehicle != vehicle {
        return Err(invalid(
            &format!("{in_file} vehicle"),
            format!("\"{}\"", raw.vehicle),
            &format!("must be \"{vehicle}\", the scenario's vehicle preset"),
        ));
    }
    let file_tables = RawController {
        pc: raw.pc,
        bounds: raw.bounds,
        bsmc: raw.bsmc,
        se3: raw.se3,
        px4: raw.px4,
        ..RawController::default()
    };
    let from_file = raw
        .filter_omega
        .map(|w| positive(&format!("{in_file} filter_omega"), w))
        .transpose()?;
    let filter_omega = own.filter_omega.or(from_file).unwrap_or(rule_filter);
    Ok(OwnGains {
        controller,
        path: path.to_string(),
        tuning: own.tuning(file_tables.tuning(rule)),
        filter_omega,
        study: raw.study,
    })
}
