//! `glider-range episode import`: a new episode from a base one, with its bathymetry,
//! currents, hidden reference and/or prior replaced by fields imported from the user's files (NetCDF of any kind,
//! GeoTIFF/COG; CF, HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS/CROCO, NEMO). The imports
//! are cut to the base episode's domain and, for curvilinear models, regridded onto its
//! mission grid; each keeps its provenance in the pack, so it travels into every run's
//! `result.json`. The new pack is validated as a whole (a deployment that the new
//! bathymetry puts on land is refused) before anything is written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glider_core::foundation::canonical::to_canonical_file;
use glider_core::foundation::provenance::Provenance;
use glider_core::pipeline::episode::{Episode, EpisodePack};
use glider_core::science::environment::ScalarField;
use glider_core::science::reference::ReferenceField;
use glider_core::vehicle::mission::parse_utc;
use glider_core::world::currents::CurrentSpec;
use glider_formats::Limits;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::scalar::{ImportedScalar, SideRole, import_scalar, import_side_role};
use glider_formats::import::{Detected, Overrides, import_currents_any, import_relief_any};
use glider_formats::netcdf::NetCdf;

use crate::episodes;

/// Arguments of `episode import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// Id of the new episode.
    id: String,
    /// Episode to start from: a built-in id or a pack path.
    #[arg(long, default_value = "csf")]
    base: String,
    /// Output directory (episode.json is written there).
    #[arg(long)]
    out: PathBuf,
    /// Relief or seabed-depth file (NetCDF or GeoTIFF).
    #[arg(long)]
    bathymetry: Option<PathBuf>,
    /// Current file (NetCDF: CF, HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS, NEMO U file).
    #[arg(long)]
    currents: Option<PathBuf>,
    /// NEMO V-point file, when u and v are in separate files.
    #[arg(long)]
    currents_v: Option<PathBuf>,
    /// Scalar field (NetCDF, the episode's variable) to become the hidden reference.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Scalar field to become the planner's prior (default with --reference: the
    /// reference's horizontal mean per depth and time).
    #[arg(long)]
    prior: Option<PathBuf>,
    /// Variable of the --reference/--prior files, instead of detecting it.
    #[arg(long)]
    field_variable: Option<String>,
    /// Scalar field to become the prior's uncertainty (a standard deviation in the
    /// episode's units; variable `uncertainty`, `sigma`, `std` or `error` unless named).
    #[arg(long)]
    uncertainty: Option<PathBuf>,
    /// Variable of the --uncertainty file.
    #[arg(long, requires = "uncertainty")]
    uncertainty_variable: Option<String>,
    /// Scalar field to become the sampling value (a 0–1 score; variable `sampling_value`,
    /// `value` or `weight` unless named).
    #[arg(long)]
    sampling_value: Option<PathBuf>,
    /// Variable of the --sampling-value file.
    #[arg(long, requires = "sampling_value")]
    sampling_variable: Option<String>,
    /// Relief variable, instead of detecting it.
    #[arg(long)]
    variable: Option<String>,
    /// Eastward current variable, instead of detecting it.
    #[arg(long)]
    u: Option<String>,
    /// Northward current variable, instead of detecting it.
    #[arg(long)]
    v: Option<String>,
    /// Relief is positive up (`true`, elevation) or down (`false`, depth).
    #[arg(long)]
    positive_up: Option<bool>,
    /// Time units where the file's are missing or wrong (`hours since 2000-01-01`).
    #[arg(long)]
    time_units: Option<String>,
    /// Calendar instead of the file's (`standard`, `noleap`, `360_day`, ...).
    #[arg(long)]
    calendar: Option<String>,
    /// The file's instant (RFC 3339 UTC) to take as the mission start, to replay an
    /// archived field as a scenario; by default file times are real times.
    #[arg(long)]
    file_time_at_start: Option<String>,
    /// Notes kept with the provenance (licence, origin).
    #[arg(long, default_value = "")]
    notes: String,
}

impl ImportArgs {
    /// Variable names, axis sign, time units and calendar given instead of detection.
    fn overrides(&self) -> Overrides {
        Overrides {
            variable: self.variable.clone(),
            u: self.u.clone(),
            v: self.v.clone(),
            positive_up: self.positive_up,
            time_units: self.time_units.clone(),
            calendar: self.calendar.clone(),
            convention: None,
        }
    }
}

/// The Unix time that file times are counted against: the mission start, or the file's
/// instant that `--file-time-at-start` maps onto it.
fn epoch(args: &ImportArgs, pack: &EpisodePack) -> Result<i64> {
    match args.file_time_at_start.as_deref() {
        Some(t) => parse_utc(t).with_context(|| format!("--file-time-at-start `{t}` is not an RFC 3339 time")),
        None => parse_utc(&pack.mission.clock.start_utc).context("the base mission's start time"),
    }
}

/// Replaces the environment's reference and/or prior with imported fields.
fn import_environment(args: &ImportArgs, pack: &mut EpisodePack, lines: &mut Vec<String>) -> Result<()> {
    let epoch = epoch(args, pack)?;
    let req = ImportRequest::for_mission(pack.domain, pack.mission.clock.horizon_s, epoch, None);
    let ov = Overrides {
        variable: args.field_variable.clone(),
        ..args.overrides()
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
    let reference = args.reference.as_deref().map(|p| read(p, lines)).transpose()?;
    let prior = args.prior.as_deref().map(|p| read(p, lines)).transpose()?;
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
    for (path, variable, role, name) in [
        (
            &args.uncertainty,
            &args.uncertainty_variable,
            SideRole::Uncertainty,
            "uncertainty",
        ),
        (
            &args.sampling_value,
            &args.sampling_variable,
            SideRole::SamplingValue,
            "sampling value",
        ),
    ] {
        let Some(path) = path else { continue };
        let nc = NetCdf::open_path(path, Limits::default())?;
        let ov = Overrides {
            variable: variable.clone(),
            ..args.overrides()
        };
        let mut s = import_side_role(&nc, &req, &ov, role, &environment.units)?;
        if let Provenance::Source { notes, .. } = &mut s.provenance {
            args.notes.clone_into(notes);
        }
        describe(name, path, &s.detected, lines);
        let target = match role {
            SideRole::Uncertainty => &mut environment.uncertainty,
            SideRole::SamplingValue => &mut environment.sampling_value,
        };
        target.field = s.field;
        from.push(s.provenance);
        what.push(if role == SideRole::Uncertainty {
            "uncertainty imported"
        } else {
            "sampling value imported"
        });
    }
    environment.provenance = Provenance::derived(&what.join("; "), from);
    environment.validate()?;
    pack.environment = environment;
    Ok(())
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
    if args.bathymetry.is_none()
        && args.currents.is_none()
        && args.reference.is_none()
        && args.prior.is_none()
        && args.uncertainty.is_none()
        && args.sampling_value.is_none()
    {
        return Err(crate::exit::UsageError(
            "nothing to import: give --bathymetry, --currents, --reference, --prior, --uncertainty and/or --sampling-value"
                .to_owned(),
        )
        .into());
    }
    let base = episodes::load(&args.base)?;
    let mut pack = base.pack().clone();
    let mut lines = Vec::new();
    pack.id.clone_from(&args.id);
    pack.title = format!("{} with imported data", pack.title);
    let limits = Limits::default();
    // A spinner naming the step, drawn only when stderr is a terminal (indicatif's default).
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.enable_steady_tick(std::time::Duration::from_millis(120));
    if let Some(path) = &args.bathymetry {
        spinner.set_message(format!("importing bathymetry from {}", path.display()));
        let (name, source) = glider_formats::source::open_path(path).map_err(anyhow::Error::msg)?;
        let imported = import_relief_any(&name, source, Some(pack.domain), &args.overrides(), &args.notes, limits)?;
        describe("bathymetry", path, &imported.detected, &mut lines);
        pack.bathymetry = imported.bathymetry;
    }
    if let Some(path) = &args.currents {
        spinner.set_message(format!("importing currents from {}", path.display()));
        let epoch = epoch(args, &pack)?;
        let req = ImportRequest::for_mission(
            pack.domain,
            pack.mission.clock.horizon_s,
            epoch,
            Some(pack.bathymetry.depth_m.geometry),
        );
        let nc = NetCdf::open_path(path, limits)?;
        let v_nc = args
            .currents_v
            .as_deref()
            .map(|v| NetCdf::open_path(v, limits))
            .transpose()?;
        let mut imported = import_currents_any(&nc, v_nc.as_ref(), &req, &args.overrides())?;
        if let Provenance::Source { notes, .. } = &mut imported.current.provenance {
            args.notes.clone_into(notes);
        }
        if let Some(t) = &args.file_time_at_start {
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
    if args.reference.is_some() || args.prior.is_some() || args.uncertainty.is_some() || args.sampling_value.is_some() {
        spinner.set_message("importing the science fields");
        import_environment(args, &mut pack, &mut lines)?;
    }
    spinner.set_message("checking and compiling the episode");
    let episode = Episode::from_pack(pack).context("the episode with the imported data")?;
    // The pack's own mission must still fly on it: a sign flipped on the relief's depths,
    // say, puts the deployment on land.
    episode
        .preflight(&episode.pack().mission)
        .context("the episode's mission on the imported data (preflight)")?;
    spinner.finish_and_clear();
    crate::exit::create_out_dir(&args.out)?;
    let path = args.out.join("episode.json");
    std::fs::write(&path, to_canonical_file(episode.pack())?).with_context(|| format!("writing {}", path.display()))?;
    Ok((path, lines))
}
