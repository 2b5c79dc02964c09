//! `glider-range episode import`: a new episode from a base one, with its bathymetry and
//! or currents replaced by fields imported from the user's files (NetCDF of any kind,
//! GeoTIFF/COG; CF, HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS/CROCO, NEMO). The imports
//! are cut to the base episode's domain and, for curvilinear models, regridded onto its
//! mission grid; each keeps its provenance in the pack, so it travels into every run's
//! `result.json`. The new pack is validated as a whole (a deployment that the new
//! bathymetry puts on land is refused) before anything is written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glider_core::canonical::to_canonical_file;
use glider_core::currents::CurrentSpec;
use glider_core::episode::Episode;
use glider_core::mission::parse_utc;
use glider_formats::Limits;
use glider_formats::geotiff::GeoTiff;
use glider_formats::import::currents::{CurrentRequest, import_currents};
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::import::{
    Detected, Overrides, bathymetry::import_bathymetry, nemo::import_nemo, roms::import_roms,
};
use glider_formats::netcdf::NetCdf;

use crate::episodes;

/// What to import, from the command line.
pub struct ImportArgs<'a> {
    /// Built-in id or pack path of the episode to start from.
    pub base: &'a str,
    /// New episode id.
    pub id: &'a str,
    /// Relief or depth file (NetCDF or GeoTIFF).
    pub bathymetry: Option<&'a Path>,
    /// Current file (NetCDF); for NEMO the U-point file.
    pub currents: Option<&'a Path>,
    /// NEMO's V-point file, where u and v are in separate files.
    pub currents_v: Option<&'a Path>,
    /// Variable names, axis sign, time units and calendar, instead of detecting them.
    pub overrides: Overrides,
    /// The file's instant (RFC 3339 UTC) to take as the mission start, for archived
    /// fields replayed as a scenario; by default file times are real times.
    pub file_time_at_start: Option<&'a str>,
    /// Notes recorded with each import (licence, where the file came from).
    pub notes: &'a str,
    /// Output directory.
    pub out: &'a Path,
}

fn is_tiff(path: &Path) -> Result<bool> {
    let mut head = [0u8; 4];
    let mut f = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    std::io::Read::read(&mut f, &mut head).with_context(|| format!("reading {}", path.display()))?;
    Ok(matches!(&head, b"II*\0" | b"MM\0*" | b"II+\0" | b"MM\0+"))
}

fn describe(what: &str, path: &Path, d: &Detected, lines: &mut Vec<String>) {
    lines.push(format!("{what}: {} as {:?}", path.display(), d.convention));
    for c in &d.choices {
        lines.push(format!("  {} = {} ({})", c.role, c.chosen, c.reason));
    }
    for w in &d.warnings {
        lines.push(format!("  warning: {w}"));
    }
}

/// Builds and writes the new pack; returns its path and what was detected, line by line.
pub fn import(args: &ImportArgs) -> Result<(PathBuf, Vec<String>)> {
    if args.bathymetry.is_none() && args.currents.is_none() {
        bail!("nothing to import: give --bathymetry and/or --currents");
    }
    let base = episodes::load(args.base)?;
    let mut pack = base.pack().clone();
    let mut lines = Vec::new();
    pack.id = args.id.to_owned();
    pack.title = format!("{} with imported data", pack.title);
    let limits = Limits::default();
    if let Some(path) = args.bathymetry {
        let imported = if is_tiff(path)? {
            let (name, source) = glider_formats::source::open_path(path).map_err(anyhow::Error::msg)?;
            let gt = GeoTiff::open(&name, source, limits)?;
            let target = Target::Native {
                bbox: Some(pack.domain),
                resolution_deg: None,
            };
            import_geotiff_bathymetry(&gt, target, &args.overrides, args.notes)?
        } else {
            let nc = NetCdf::open_path(path, limits)?;
            import_bathymetry(&nc, Some(&pack.domain), &args.overrides, args.notes)?
        };
        describe("bathymetry", path, &imported.detected, &mut lines);
        pack.bathymetry = imported.bathymetry;
    }
    if let Some(path) = args.currents {
        let epoch = match args.file_time_at_start {
            Some(t) => parse_utc(t).with_context(|| format!("--file-time-at-start `{t}` is not an RFC 3339 time"))?,
            None => parse_utc(&pack.mission.clock.start_utc).context("the base mission's start time")?,
        };
        let req = CurrentRequest {
            bbox: Some(pack.domain),
            time_window_s: Some((0.0, pack.mission.clock.horizon_s)),
            target: Some(pack.bathymetry.depth_m.geometry),
            ..CurrentRequest::whole(epoch)
        };
        let nc = NetCdf::open_path(path, limits)?;
        let mut imported = if nc.has_variable("lon_rho") {
            import_roms(&nc, &req, &args.overrides)?
        } else if nc.has_variable("nav_lon") {
            let v_nc = match args.currents_v {
                Some(v) => NetCdf::open_path(v, limits)?,
                None => NetCdf::open_path(path, limits)?,
            };
            import_nemo(&nc, &v_nc, &req, &args.overrides)?
        } else {
            import_currents(&nc, &req, &args.overrides)?
        };
        if let glider_core::provenance::Provenance::Source { notes, .. } = &mut imported.current.provenance {
            args.notes.clone_into(notes);
        }
        if let Some(t) = args.file_time_at_start {
            imported.current.provenance.record_conversion(format!(
                "file time {t} taken as the mission start ({}): an archived field replayed as a scenario",
                pack.mission.clock.start_utc
            ));
        }
        describe("currents", path, &imported.detected, &mut lines);
        pack.currents = CurrentSpec::Gridded {
            field: Box::new(imported.current),
        };
    }
    let episode = Episode::from_pack(pack).context("the episode with the imported data")?;
    std::fs::create_dir_all(args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let path = args.out.join("episode.json");
    std::fs::write(&path, to_canonical_file(episode.pack())?).with_context(|| format!("writing {}", path.display()))?;
    Ok((path, lines))
}
