//! `glider-range episode import`: a new episode from a base one, with its bathymetry,
//! currents, hidden reference and/or prior replaced by fields imported from the user's files (NetCDF of any kind,
//! GeoTIFF/COG; CF, HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS/CROCO, NEMO). The imports
//! are cut to the base episode's domain and, for curvilinear models, regridded onto its
//! mission grid; each keeps its provenance in the pack, so it travels into every run's
//! `result.json`. The new pack is validated as a whole (a deployment that the new
//! bathymetry puts on land is refused) before anything is written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glider_core::foundation::canonical::to_canonical_file;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::science::environment::ScalarField;
use glider_core::science::reference::ReferenceField;
use glider_core::vehicle::mission::parse_utc;
use glider_core::world::currents::CurrentSpec;
use glider_formats::Limits;
use glider_formats::geotiff::GeoTiff;
use glider_formats::import::currents::{CurrentRequest, import_currents};
use glider_formats::import::raster::{Target, import_geotiff_bathymetry};
use glider_formats::import::scalar::{ImportedScalar, import_scalar};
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
    /// A scalar field (NetCDF) to become the hidden reference the evaluator scores against.
    pub reference: Option<&'a Path>,
    /// A scalar field (NetCDF) to become the planner's prior; by default, with an imported
    /// reference, the reference's horizontal mean at each depth and time.
    pub prior: Option<&'a Path>,
    /// Variable of the reference and prior files, instead of detecting it.
    pub field_variable: Option<&'a str>,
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

/// The Unix time that file times are counted against: the mission start, or the file's
/// instant that `--file-time-at-start` maps onto it.
fn epoch(args: &ImportArgs, pack: &EpisodePack) -> Result<i64> {
    match args.file_time_at_start {
        Some(t) => parse_utc(t).with_context(|| format!("--file-time-at-start `{t}` is not an RFC 3339 time")),
        None => parse_utc(&pack.mission.clock.start_utc).context("the base mission's start time"),
    }
}

/// Replaces the environment's reference and/or prior with imported fields.
fn import_environment(args: &ImportArgs, pack: &mut EpisodePack, lines: &mut Vec<String>) -> Result<()> {
    let epoch = epoch(args, pack)?;
    let req = CurrentRequest {
        bbox: Some(pack.domain),
        time_window_s: Some((0.0, pack.mission.clock.horizon_s)),
        ..CurrentRequest::whole(epoch)
    };
    let ov = Overrides {
        variable: args.field_variable.map(str::to_owned),
        ..args.overrides.clone()
    };
    let env = &pack.environment;
    let read = |path: &Path, lines: &mut Vec<String>| -> Result<ImportedScalar> {
        let nc = NetCdf::open_path(path, Limits::default())?;
        let mut s = import_scalar(&nc, &req, &ov, Some(&env.units))?;
        if let Provenance::Source { notes, .. } = &mut s.provenance {
            args.notes.clone_into(notes);
        }
        describe(&format!("{} field", env.variable), path, &s.detected, lines);
        Ok(s)
    };
    let reference = args.reference.map(|p| read(p, lines)).transpose()?;
    let prior = args.prior.map(|p| read(p, lines)).transpose()?;
    let mut from = vec![env.provenance.clone()];
    let mut environment = env.clone();
    let mut what = Vec::new();
    let prior_field = match (&prior, &reference) {
        (Some(p), _) => {
            what.push("prior imported");
            from.push(p.provenance.clone());
            Some((p.field.clone(), p.provenance.clone()))
        }
        (None, Some(r)) => {
            what.push("prior = the imported reference's horizontal mean per depth and time");
            Some((
                glider_core::pipeline::experiment::level_means(&r.field)?,
                Provenance::derived("horizontal mean per depth and time", vec![r.provenance.clone()]),
            ))
        }
        (None, None) => None,
    };
    if let Some((field, _)) = prior_field {
        environment.prior = ScalarField {
            field,
            policy: environment.prior.policy,
        };
    }
    if let Some(r) = reference {
        what.insert(0, "reference imported");
        from.push(r.provenance.clone());
        let sealed = ReferenceField::new(r.field, environment.prior.policy, r.provenance)?;
        environment = environment.with_reference(sealed)?;
    }
    environment.provenance = Provenance::derived(&what.join("; "), from);
    environment.validate()?;
    pack.environment = environment;
    Ok(())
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
    if args.bathymetry.is_none() && args.currents.is_none() && args.reference.is_none() && args.prior.is_none() {
        bail!("nothing to import: give --bathymetry, --currents, --reference and/or --prior");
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
        let epoch = epoch(args, &pack)?;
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
        if let Provenance::Source { notes, .. } = &mut imported.current.provenance {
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
    if args.reference.is_some() || args.prior.is_some() {
        import_environment(args, &mut pack, &mut lines)?;
    }
    let episode = Episode::from_pack(pack).context("the episode with the imported data")?;
    std::fs::create_dir_all(args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let path = args.out.join("episode.json");
    std::fs::write(&path, to_canonical_file(episode.pack())?).with_context(|| format!("writing {}", path.display()))?;
    Ok((path, lines))
}
