//! `glider-range audit`: the field audit. Real Slocum deployments, or IOOS DAC profile
//! files, are cut into dive segments (`glider_formats::deployment`), each replayed in the engine from its start
//! fix (`glider_core::pipeline::field_audit`) at the kinematic and steady-flight tiers
//! under no current, persistence and, with `--currents`, a current file; the report says
//! how far the predicted surfacings land from the real ones (audit.json, audit.csv,
//! audit.html). Surfacing-fix CSVs, which carry no heading, are summarised apart
//! (speed over ground, one leg's displacement as a predictor of the next). docs/field-audit.md.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{Support, SupportPolicy};
use glider_core::pipeline::field_audit::report::{Audited, FixTrack, OPEN_WATER, assemble, csv, fix_track};
use glider_core::pipeline::field_audit::{Forcing, Ground, Segment};
use glider_core::pipeline::stats::Bootstrap;
use glider_core::world::currents::{CurrentField, GriddedCurrent};
use glider_formats::Limits;
use glider_formats::deployment::{
    DacFile, Deployment, read_dac_deployments, read_fix_csv, read_slocum_deployments, with_dac,
};
use glider_formats::deployment::{DeploymentError, audit_deployments, rules};
use glider_formats::import::{Overrides, import_currents_any, import_relief_any, request::ImportRequest};
use glider_formats::netcdf::NetCdf;
use glider_formats::slocum::SlocumError;
use serde_json::Value;

use crate::exit::outln;

/// Arguments of `audit`.
#[derive(Debug, Args)]
pub struct AuditArgs {
    /// Slocum flight files (.sbd, .dbd), IOOS DAC profile files (.nc), or folders searched
    /// recursively for them (science files and NetCDF files that are not DAC are skipped;
    /// DAC deployments repeating a Slocum one, as profiles written from the same binaries
    /// do, are dropped), or surfacing-fix CSVs (no heading: summarised apart).
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Output folder: audit.json, audit.csv, audit.html.
    #[arg(long)]
    out: PathBuf,
    /// Folder of sensor-list caches (.cac); by default a `cac` folder beside the files or
    /// in any parent folder up to the one given.
    #[arg(long)]
    cache: Option<PathBuf>,
    /// A current file (NetCDF; any importer: regular, HYCOM, Copernicus, ROMS, NEMO) for the
    /// `file` hypothesis, used where it covers the segment in time and place.
    #[arg(long)]
    currents: Option<PathBuf>,
    /// A relief file (NetCDF or GeoTIFF) to fly over; without it the replay flies in open
    /// water over a flat floor below the deepest sample.
    #[arg(long)]
    bathymetry: Option<PathBuf>,
    /// Bootstrap resamples of every interval.
    #[arg(long, default_value_t = 10_000)]
    resamples: usize,
}

/// The current file, imported once, times counted from `epoch_unix_s`.
struct CurrentFile {
    field: GriddedCurrent,
    epoch_unix_s: f64,
    name: String,
}

impl CurrentFile {
    fn open(path: &Path, epoch_unix_s: i64) -> Result<Self> {
        let nc = NetCdf::open_path(path, Limits::default()).with_context(|| format!("reading {}", path.display()))?;
        let mut req = ImportRequest::whole(epoch_unix_s);
        // A masked cell (land, an inlet the model does not resolve) is no current known, not
        // still water: the hypothesis then does not apply there.
        req.missing_as_zero = false;
        req.policy = SupportPolicy {
            time: Support::Error,
            depth: Support::Clamp,
            horizontal: Support::Error,
        };
        let imported = import_currents_any(&nc, None, &req, &Overrides::default())
            .with_context(|| format!("importing currents from {}", path.display()))?;
        Ok(Self {
            field: imported.current,
            epoch_unix_s: epoch_unix_s as f64,
            name: path.display().to_string(),
        })
    }

    /// Why the file forced no segment: its times against the deployments'.
    fn covers_nothing(&self, deployments: &[Deployment]) -> String {
        let utc = |t: f64| glider_core::vehicle::mission::format_utc(0, t.floor());
        let times = &self.field.axes.time_s.values;
        let span = |ts: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = ts.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| (lo.min(t), hi.max(t)));
            if lo.is_finite() {
                format!("{} to {}", utc(lo), utc(hi))
            } else {
                "no time".to_owned()
            }
        };
        let file = span(&mut times.iter().map(|t| t + self.epoch_unix_s));
        let fixes = span(&mut deployments.iter().flat_map(|d| d.fixes.iter().map(|f| f.t_unix_s)));
        format!(
            "the currents file {} forces no segment: each must lie in it from fix to fix, in time and place (the file: {file}; the fixes: {fixes})",
            self.name
        )
    }

    /// The forcing for `seg`, if the file covers its start and end in time and place.
    fn covering(&self, seg: &Segment) -> Option<Forcing<'_>> {
        let f = Forcing::Field {
            field: &self.field,
            epoch_unix_s: self.epoch_unix_s,
        };
        let covers = |fix: &glider_core::pipeline::field_audit::Fix| {
            fix.point()
                .to_lonlat("fix")
                .is_ok_and(|p| self.field.velocity(p, 0.0, fix.t_unix_s - self.epoch_unix_s).is_ok())
        };
        (covers(&seg.start) && covers(&seg.end)).then_some(f)
    }
}

/// The files an audit reads, each kind in order, each file once.
#[derive(Default)]
struct Inputs {
    slocum: Vec<PathBuf>,
    /// DAC files, and whether each was named (not found in a folder).
    dac: Vec<(PathBuf, bool)>,
    csvs: Vec<PathBuf>,
    seen: std::collections::BTreeSet<PathBuf>,
}

impl Inputs {
    /// Whether `p` is new: the same file named twice, or named and found in a folder
    /// given too, is read once.
    fn fresh(&mut self, p: &Path) -> bool {
        self.seen
            .insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()))
    }

    /// Adds a file found in a folder (`named` false) or named.
    fn add(&mut self, p: &Path, named: bool) -> Result<()> {
        let fresh = self.fresh(p);
        if is_slocum(p) {
            if fresh {
                self.slocum.push(p.to_path_buf());
            }
        } else if has_extension(p, "nc") {
            if fresh {
                self.dac.push((p.to_path_buf(), named));
            } else if named && let Some(d) = self.dac.iter_mut().find(|d| d.0 == p) {
                d.1 = true;
            }
        } else if named && has_extension(p, "csv") {
            if fresh {
                self.csvs.push(p.to_path_buf());
            }
        } else if named {
            bail!(
                "{}: not a Slocum binary (.sbd, .tbd, .dbd, .ebd), an IOOS DAC profile file (.nc) or a fix CSV",
                p.display()
            );
        }
        Ok(())
    }
}

/// Every Slocum and NetCDF file under the paths, and the fix CSVs named. NetCDF files found
/// in a folder that are not DAC files are skipped; DAC deployments that repeat a Slocum one
/// are dropped after reading ([`glider_formats::deployment::without_repeats`]).
fn collect(paths: &[PathBuf]) -> Result<Inputs> {
    fn walk(dir: &Path, inputs: &mut Inputs) -> Result<()> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("reading folder {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, inputs)?;
            } else {
                inputs.add(&p, false)?;
            }
        }
        Ok(())
    }
    let mut inputs = Inputs::default();
    for p in paths {
        if p.is_dir() {
            walk(p, &mut inputs)?;
        } else if !p.exists() {
            bail!("{}: no such file or folder", p.display());
        } else {
            inputs.add(p, true)?;
        }
    }
    Ok(inputs)
}

fn has_extension(p: &Path, ext: &str) -> bool {
    p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

fn is_slocum(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["sbd", "tbd", "dbd", "ebd"].contains(&e.to_ascii_lowercase().as_str()))
}

/// Folders a sensor-list cache may be in: `--cache`, else each file's
/// ([`glider_formats::slocum::cache_dirs`] under the path given that holds it).
fn cache_dirs(args: &AuditArgs, files: &[PathBuf]) -> Vec<PathBuf> {
    if let Some(c) = &args.cache {
        return vec![c.clone()];
    }
    let mut dirs: Vec<PathBuf> = Vec::new();
    for f in files {
        let root = args
            .paths
            .iter()
            .find(|p| f.starts_with(p))
            .cloned()
            .unwrap_or_default();
        for d in glider_formats::slocum::cache_dirs(f, &root) {
            if !dirs.contains(&d) {
                dirs.push(d);
            }
        }
    }
    dirs
}

/// Reads every file's bytes, named by its path.
fn read_all(files: &[PathBuf]) -> Result<Vec<(String, Vec<u8>)>> {
    files
        .iter()
        .map(|p| {
            Ok((
                p.display().to_string(),
                std::fs::read(p).with_context(|| format!("reading {}", p.display()))?,
            ))
        })
        .collect()
}

fn read_deployments(args: &AuditArgs, files: &[PathBuf]) -> Result<Vec<Deployment>> {
    let dirs = cache_dirs(args, files);
    let cache = |crc: &str| {
        dirs.iter()
            .find_map(|d| std::fs::read_to_string(d.join(format!("{crc}.cac"))).ok())
    };
    read_slocum_deployments(&read_all(files)?, &cache).map_err(|e| {
        // Where the caches were looked for matters only when one was missing.
        let hint = match (&e, &args.cache) {
            (DeploymentError::Slocum(SlocumError::MissingCache { .. }), Some(c)) => {
                format!(" (caches searched in {})", c.display())
            }
            (DeploymentError::Slocum(SlocumError::MissingCache { .. }), None) => {
                format!(
                    " (caches searched in {} folders named cac; pass --cache DIR)",
                    dirs.len()
                )
            }
            _ => String::new(),
        };
        anyhow::Error::new(e).context(format!("reading the Slocum files{hint}"))
    })
}

/// The ground of one deployment: the relief file cut to it, or open water.
fn ground(args: &AuditArgs, d: &Deployment) -> Result<Ground> {
    let Some(path) = &args.bathymetry else {
        return Ok(d.open_water()?);
    };
    let b = d.bbox()?;
    let (name, source) = glider_formats::source::open_path(path).map_err(anyhow::Error::msg)?;
    let wide = BoundingBox::new(b.west_deg - 0.5, b.south_deg - 0.5, b.east_deg + 0.5, b.north_deg + 0.5)?;
    let relief = import_relief_any(&name, source, Some(wide), &Overrides::default(), "", Limits::default())
        .with_context(|| format!("importing relief from {}", path.display()))?;
    Ok(Ground::over(relief.bathymetry)?)
}

/// Runs `audit`.
pub fn audit(args: &AuditArgs) -> Result<()> {
    let Inputs { slocum, dac, csvs, .. } = collect(&args.paths)?;
    if slocum.is_empty() && dac.is_empty() && csvs.is_empty() {
        bail!(
            "no Slocum files, DAC profile files or fix CSVs under {}",
            args.paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let mut deployments = if slocum.is_empty() {
        Vec::new()
    } else {
        read_deployments(args, &slocum)?
    };
    let mut notes = Vec::new();
    if !dac.is_empty() {
        let paths: Vec<PathBuf> = dac.iter().map(|(p, _)| p.clone()).collect();
        let files = read_all(&paths)?
            .into_iter()
            .zip(&dac)
            .map(|((name, bytes), (_, required))| DacFile {
                name,
                bytes,
                required: *required,
            })
            .collect();
        let read = read_dac_deployments(files).context("reading the IOOS DAC profile files")?;
        (deployments, notes) = with_dac(deployments, read);
    }
    for n in &notes {
        // A note, not output: a closed stderr must not stop the audit.
        let _ = writeln!(std::io::stderr(), "note: {n}");
    }
    let first_t = deployments
        .iter()
        .flat_map(|d| d.fixes.first())
        .map(|f| f.t_unix_s)
        .fold(f64::INFINITY, f64::min);
    let file = match &args.currents {
        Some(p) if first_t.is_finite() => Some(CurrentFile::open(p, first_t.floor() as i64)?),
        _ => None,
    };
    let boot = Bootstrap {
        resamples: args.resamples.max(1),
        ..Bootstrap::default()
    };
    // indicatif draws only when stderr is a terminal.
    let bar = indicatif::ProgressBar::new(deployments.iter().map(|d| d.segments.len() as u64).sum());
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} segments {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let grounds = deployments
        .iter()
        .map(|d| ground(args, d))
        .collect::<Result<Vec<_>>>()?;
    let covered = std::cell::Cell::new(0_usize);
    let covering = |s: &Segment| {
        let f = file.as_ref().and_then(|f| f.covering(s));
        covered.set(covered.get() + usize::from(f.is_some()));
        f
    };
    let per_deployment = audit_deployments(&deployments, &grounds, &covering, &mut |name, n| {
        bar.set_message(name.to_string());
        bar.inc(n as u64);
    })?;
    bar.finish_and_clear();
    // A file that covers no segment would show only dashes, and no segment at all only an
    // empty table: say why.
    let mut late = Vec::new();
    if let Some(f) = &file
        && covered.get() == 0
    {
        late.push(f.covers_nothing(&deployments));
    }
    if per_deployment.iter().all(|d| d.segments.is_empty()) && !deployments.is_empty() {
        late.push(
            "no segment to audit: a segment is one complete, steered dive between two GPS fixes (docs/field-audit.md), and none was found"
                .to_owned(),
        );
    }
    for n in late {
        let _ = writeln!(std::io::stderr(), "note: {n}");
        notes.push(n);
    }
    let tracks: Vec<FixTrack> = csvs
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            Ok(fix_track(&name, &read_fix_csv(&name, &text)?, &boot))
        })
        .collect::<Result<_>>()?;
    let ground_note = if args.bathymetry.is_none() {
        OPEN_WATER
    } else {
        "over the relief file given"
    };
    let currents = file.as_ref().map(|f| f.name.as_str());
    let mut report = assemble(&per_deployment, &tracks, ground_note, currents, rules(&boot), &boot);
    report["notes"] = serde_json::json!(notes);
    let all: Vec<Audited> = per_deployment.into_iter().flat_map(|d| d.segments).collect();
    crate::exit::create_out_dir(&args.out)?;
    let json_text = serde_json::to_string_pretty(&report)?;
    write(&args.out.join("audit.json"), json_text.as_bytes())?;
    write(&args.out.join("audit.csv"), csv(&all).as_bytes())?;
    write(
        &args.out.join("audit.html"),
        crate::audit_html::html(&report, &all, &deployments).as_bytes(),
    )?;
    for line in table(&report) {
        outln!("{line}");
    }
    outln!("wrote {}", args.out.display());
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

fn km(v: &Value) -> String {
    v.as_f64().map_or_else(|| "-".into(), |m| format!("{:.2}", m / 1000.0))
}

/// The summary printed on standard output: per deployment and overall, the median error
/// (km) per hypothesis of the kinematic replay and persistence's improved/worsened count.
pub fn table(report: &Value) -> Vec<String> {
    let mut lines = vec![format!(
        "{:<28} {:>4} {:>8} {:>8} {:>8}  {}",
        "deployment", "segs", "no-curr", "persist", "file", "persistence vs no-current (improved/worsened)"
    )];
    let row = |name: &str, n: String, s: &Value| {
        let k = &s["kinematic"];
        let med = |h: &str| km(&k[h]["spread"]["median_m"]["estimate"]);
        let p = &k["paired"]["persistence-vs-no-current"];
        let pw = if p.is_null() {
            "-".to_string()
        } else {
            format!("{}/{}", p["improved"], p["worsened"])
        };
        format!(
            "{name:<28} {n:>4} {:>8} {:>8} {:>8}  {pw}",
            med("no-current"),
            med("persistence"),
            med("file")
        )
    };
    for d in report["deployments"].as_array().into_iter().flatten() {
        lines.push(row(
            d["name"].as_str().unwrap_or(""),
            d["segments"].to_string(),
            &d["summary"],
        ));
    }
    let n = report["segments"].as_array().map_or(0, Vec::len);
    lines.push(row("overall", n.to_string(), &report["overall"]));
    lines.push("median endpoint error (km), kinematic tier, reference vehicle; audit.json has the rest".into());
    for t in report["fix_tracks"].as_array().into_iter().flatten() {
        let p = &t["previous_velocity_vs_stay_put"];
        if t["legs"].as_u64() == Some(0) {
            let (lo, hi) = glider_core::pipeline::field_audit::report::LEG_HOURS;
            lines.push(format!(
                "fix track {}: {} fixes, no legs: a leg is two successive fixes {lo}–{hi} h apart (a dive's surfacings), and none are",
                t["name"].as_str().unwrap_or(""),
                t["fixes"],
            ));
            continue;
        }
        lines.push(format!(
            "fix track {}: {} fixes, {} legs, speed over ground median {:.3} m/s; previous leg's velocity {} km vs staying put {} km (median), better on {} of {}",
            t["name"].as_str().unwrap_or(""),
            t["fixes"],
            t["legs"],
            t["speed_over_ground_mps"]["median"].as_f64().unwrap_or(f64::NAN),
            km(&t["previous_velocity_error"]["median_m"]["estimate"]),
            km(&t["stay_put_error"]["median_m"]["estimate"]),
            p["improved"],
            p["n"]
        ));
    }
    lines
}

#[cfg(test)]
mod tests {
    /// A fix track without a leg says what a leg is, not a NaN speed of no legs.
    #[test]
    fn a_fix_track_without_legs_says_why() {
        let report = serde_json::json!({
            "segments": [], "overall": {}, "deployments": [],
            "fix_tracks": [{"name": "track.csv", "fixes": 26, "legs": 0}],
        });
        let lines = super::table(&report);
        let line = lines.iter().find(|l| l.starts_with("fix track")).unwrap();
        assert_eq!(
            line,
            "fix track track.csv: 26 fixes, no legs: a leg is two successive fixes 1–6 h apart (a dive's surfacings), and none are"
        );
        assert!(!lines.iter().any(|l| l.contains("NaN")), "{lines:?}");
    }
}
