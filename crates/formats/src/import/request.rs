//! [`ImportRequest`]: what part of a gridded file to import (window, horizon, mission
//! epoch, support policy, regrid target), and the time axis it selects. Every gridded
//! importer takes one: regular currents ([`super::currents`]), scalar fields
//! ([`super::scalar`]), ROMS ([`super::roms`]) and NEMO ([`super::nemo`]).

use std::ops::Range;

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{GridGeometry, SupportPolicy};

use super::checks::{cover, regular_or_increasing};
use super::{Overrides, SourceRecord};
use crate::cf::{self, ConventionError, TimeUnits};
use crate::netcdf::{Decode, NetCdf};

/// What part of a gridded file to import, and how: the window in space and time, the
/// mission epoch file times are counted from, and what curvilinear and s-coordinate
/// models are regridded onto. Currents, scalar fields and relief-linked regrids all take it.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportRequest {
    /// Geographic window (the whole grid if `None`).
    pub bbox: Option<BoundingBox>,
    /// The mission epoch (Unix seconds, UTC) that times are counted from.
    pub epoch_unix_s: i64,
    /// Seconds since the epoch to cover (one time step of margin is added each side);
    /// all times if `None`.
    pub time_window_s: Option<(f64, f64)>,
    /// Deepest level needed (m); the first level at or below it is kept. All if `None`.
    pub max_depth_m: Option<f64>,
    /// What sampling outside the imported support does.
    pub policy: SupportPolicy,
    /// Masked values become 0 m/s (`true`, the default) or stay missing.
    pub missing_as_zero: bool,
    /// Grid that curvilinear files (ROMS, NEMO) are regridded onto; by default a regular
    /// grid over the box (or the file) at the file's own spacing.
    pub target: Option<GridGeometry>,
    /// Depths (m) that s-coordinate files are interpolated to; by default standard
    /// levels down to the deepest seabed in the window.
    pub depths_m: Option<Vec<f64>>,
}

impl ImportRequest {
    /// The whole file, counted from `epoch_unix_s`, clamped outside, masked values zero.
    pub fn whole(epoch_unix_s: i64) -> Self {
        Self {
            bbox: None,
            epoch_unix_s,
            time_window_s: None,
            max_depth_m: None,
            policy: SupportPolicy::default(),
            missing_as_zero: true,
            target: None,
            depths_m: None,
        }
    }
}

impl ImportRequest {
    /// What a mission needs from a file: its window, its horizon from the mission start
    /// `epoch_unix_s`, and the mission grid for curvilinear models to be regridded onto.
    /// The CLI's `episode import` and the page's drops both ask this.
    pub fn for_mission(domain: BoundingBox, horizon_s: f64, epoch_unix_s: i64, grid: Option<GridGeometry>) -> Self {
        Self {
            bbox: Some(domain),
            time_window_s: Some((0.0, horizon_s)),
            target: grid,
            ..Self::whole(epoch_unix_s)
        }
    }
}

/// Times of a coordinate in seconds since the mission epoch, and the index range the
/// request covers; the units and calendar go into the provenance.
pub(crate) fn time_axis(
    nc: &NetCdf,
    name: &str,
    req: &ImportRequest,
    ov: &Overrides,
    rec: &mut SourceRecord,
) -> Result<(Vec<f64>, Range<usize>), ConventionError> {
    let time_err = |reason: String| ConventionError::Time {
        file: nc.name().to_owned(),
        variable: name.to_owned(),
        reason,
    };
    let units = ov
        .time_units
        .clone()
        .or_else(|| cf::units(nc, name))
        .ok_or_else(|| time_err("no units; give time_units such as `hours since 2024-01-01`".into()))?;
    let calendar = ov.calendar.clone().or_else(|| nc.attr_text(name, "calendar"));
    let tu = TimeUnits::parse(&units, calendar.as_deref()).map_err(|e| {
        time_err(format!(
            "{e}; give time_units such as `seconds since 2016-01-01` if the file lacks a reference date"
        ))
    })?;
    let raw = nc.read(name, None, Decode::Cf)?;
    let mut t = Vec::with_capacity(raw.len());
    for &x in &raw {
        t.push(tu.to_unix_s(x).map_err(time_err)? - req.epoch_unix_s as f64);
    }
    regular_or_increasing(nc, name, "time", &t)?;
    let r = req.time_window_s.map_or(0..t.len(), |(a, b)| cover(&t, a, b));
    rec.attribute(name, "units", Some(units.clone()));
    rec.attribute(name, "calendar", calendar);
    rec.conversion(format!(
        "time `{units}` to seconds since the mission epoch (Unix {})",
        req.epoch_unix_s
    ));
    Ok((t[r.clone()].to_vec(), r))
}
