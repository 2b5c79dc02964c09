//! `glider-range audit`: the field audit. Real Slocum deployments are cut into dive
//! segments (`glider_formats::deployment`), each replayed in the engine from its start
//! fix (`glider_core::pipeline::field_audit`) at the kinematic and steady-flight tiers
//! under no current, persistence and, with `--currents`, a current file; the report says
//! how far the predicted surfacings land from the real ones (audit.json, audit.csv,
//! audit.html). Surfacing-fix CSVs, which carry no heading, are summarised apart
//! (speed over ground, one leg's displacement as a predictor of the next). docs/field-audit.md.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::{Support, SupportPolicy};
use glider_core::pipeline::field_audit::fit::{fit_count, fit_speed};
use glider_core::pipeline::field_audit::summary::{Growth, Paired, Spread, growth, paired, spread};
use glider_core::pipeline::field_audit::{Forcing, Ground, Hypothesis, Segment, Vehicle, replay};
use glider_core::pipeline::stats::Bootstrap;
use glider_core::vehicle::engine::VehicleStatus;
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::world::currents::{CurrentField, GriddedCurrent};
use glider_formats::Limits;
use glider_formats::deployment::{Deployment, read_fix_csv, read_slocum_deployments};
use glider_formats::import::{Overrides, import_currents_any, import_relief_any, request::ImportRequest};
use glider_formats::netcdf::NetCdf;
use serde_json::{Value, json};

use crate::audit_tracks::{Audited, FixTrack, Outcome, PAIRS, VARIANTS, fix_track};
use crate::exit::outln;

/// Arguments of `audit`.
#[derive(Debug, Args)]
pub struct AuditArgs {
    /// Slocum flight files (.sbd, .dbd) or folders searched recursively for them (science
    /// files are listed and skipped), or surfacing-fix CSVs (no heading: summarised apart).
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

/// Every Slocum file under the paths (sorted), and the fix CSVs named.
fn collect(paths: &[PathBuf]) -> Result<(Vec<PathBuf>, Vec<PathBuf>)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("reading folder {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out)?;
            } else if is_slocum(&p) {
                out.push(p);
            }
        }
        Ok(())
    }
    let (mut slocum, mut csvs) = (Vec::new(), Vec::new());
    for p in paths {
        if p.is_dir() {
            walk(p, &mut slocum)?;
        } else if is_slocum(p) {
            slocum.push(p.clone());
        } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")) {
            csvs.push(p.clone());
        } else if !p.exists() {
            bail!("{}: no such file or folder", p.display());
        } else {
            bail!(
                "{}: not a Slocum binary (.sbd, .tbd, .dbd, .ebd) or a fix CSV; IOOS DAC profile files are not read by audit yet",
                p.display()
            );
        }
    }
    Ok((slocum, csvs))
}

fn is_slocum(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| ["sbd", "tbd", "dbd", "ebd"].contains(&e.to_ascii_lowercase().as_str()))
}

/// Folders a sensor-list cache may be in: `--cache`, else `cac/` in each file's folder and
/// each parent up to the path given, and beside that path (`maria997/cac` for
/// `maria997/realtime_raw`).
fn cache_dirs(args: &AuditArgs, files: &[PathBuf]) -> Vec<PathBuf> {
    if let Some(c) = &args.cache {
        return vec![c.clone()];
    }
    let mut dirs: Vec<PathBuf> = Vec::new();
    let mut add = |c: PathBuf| {
        if !dirs.contains(&c) {
            dirs.push(c);
        }
    };
    for f in files {
        let root = args
            .paths
            .iter()
            .find(|p| f.starts_with(p))
            .cloned()
            .unwrap_or_default();
        let mut d = f.parent();
        while let Some(dir) = d {
            add(dir.join("cac"));
            if dir == root || !dir.starts_with(&root) {
                break;
            }
            d = dir.parent();
        }
        if let Some(beside) = root.parent() {
            add(beside.join("cac"));
        }
    }
    dirs
}

fn read_deployments(args: &AuditArgs, files: &[PathBuf]) -> Result<Vec<Deployment>> {
    let dirs = cache_dirs(args, files);
    let cache = |crc: &str| {
        dirs.iter()
            .find_map(|d| std::fs::read_to_string(d.join(format!("{crc}.cac"))).ok())
    };
    let bytes = files
        .iter()
        .map(|p| {
            Ok((
                p.display().to_string(),
                std::fs::read(p).with_context(|| format!("reading {}", p.display()))?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    read_slocum_deployments(&bytes, &cache).map_err(|e| {
        let hint = match &args.cache {
            Some(c) => format!("caches searched in {}", c.display()),
            None => format!("caches searched in {} folders named cac; pass --cache DIR", dirs.len()),
        };
        anyhow::Error::new(e).context(format!("reading the Slocum files ({hint})"))
    })
}

/// The ground of one deployment: the relief file cut to it, or open water.
fn ground(args: &AuditArgs, d: &Deployment) -> Result<(Ground, bool)> {
    let (mut w, mut s, mut e, mut n) = (180.0f64, 90.0f64, -180.0f64, -90.0f64);
    for f in &d.fixes {
        (w, e) = (w.min(f.lon_deg), e.max(f.lon_deg));
        (s, n) = (s.min(f.lat_deg), n.max(f.lat_deg));
    }
    // A few hundred metres of margin, so a deployment of one fix still has a box.
    let pad = 0.005;
    let bbox = BoundingBox::new(w - pad, s - pad, e + pad, n + pad)?;
    match &args.bathymetry {
        None => Ok((Ground::open_water(bbox, d.max_depth_m + 100.0)?, true)),
        Some(path) => {
            let (name, source) = glider_formats::source::open_path(path).map_err(anyhow::Error::msg)?;
            let wide = BoundingBox::new(w - 0.5, s - 0.5, e + 0.5, n + 0.5)?;
            let relief = import_relief_any(&name, source, Some(wide), &Overrides::default(), "", Limits::default())
                .with_context(|| format!("importing relief from {}", path.display()))?;
            Ok((Ground::over(relief.bathymetry)?, false))
        }
    }
}

/// Replays one deployment's segments in every variant and hypothesis.
fn audit_deployment(d: &Deployment, ground: &Ground, file: Option<&CurrentFile>) -> Result<(Vec<Audited>, Value)> {
    let forcing = |s: &Segment, h: Hypothesis| -> Option<Forcing<'_>> {
        match h {
            Hypothesis::NoCurrent => Some(Forcing::None),
            Hypothesis::Persistence => s.persistence_mps.map(Forcing::Uniform),
            Hypothesis::File => file.and_then(|f| f.covering(s)),
        }
    };
    let n_fit = fit_count(d.segments.len());
    let fit: Vec<&Segment> = d.segments[..n_fit].iter().collect();
    let mut fitted = [None; 3];
    for h in Hypothesis::ALL {
        fitted[h as usize] = fit_speed(&fit, ground, |s| forcing(s, h))?;
    }
    let mut out = Vec::new();
    for (k, s) in d.segments.iter().enumerate() {
        let role = if k < n_fit { "fit" } else { "score" };
        let mut outcomes = [[None; 3]; 3];
        for h in Hypothesis::ALL {
            let Some(f) = forcing(s, h) else { continue };
            let vehicles = [
                Some(Vehicle {
                    tier: FlightTier::Kinematic,
                    speed_mps: None,
                }),
                Some(Vehicle {
                    tier: FlightTier::SteadyFlight,
                    speed_mps: None,
                }),
                fitted[h as usize].filter(|_| role == "score").map(|u| Vehicle {
                    tier: FlightTier::Kinematic,
                    speed_mps: Some(u),
                }),
            ];
            for (v, vehicle) in vehicles.into_iter().enumerate() {
                let Some(vehicle) = vehicle else { continue };
                let r = replay(s, ground, f, vehicle)?;
                // A field that stops covering the glider mid-dive does not apply to it.
                if !(h == Hypothesis::File && r.status == VehicleStatus::OutOfDomain) {
                    outcomes[v][h as usize] = Some(Outcome::from(r));
                }
            }
        }
        let replays = VARIANTS
            .iter()
            .enumerate()
            .map(|(v, name)| {
                let per: serde_json::Map<String, Value> = Hypothesis::ALL
                    .iter()
                    .map(|h| (h.name().to_string(), json!(outcomes[v][*h as usize])))
                    .collect();
                ((*name).to_string(), Value::Object(per))
            })
            .collect::<serde_json::Map<_, _>>();
        out.push(Audited {
            segment: s.clone(),
            role,
            duration_s: s.duration_s(),
            outcomes,
            replays: Value::Object(replays),
        });
    }
    let fitted: serde_json::Map<String, Value> = Hypothesis::ALL
        .iter()
        .map(|h| (h.name().to_string(), json!(fitted[*h as usize])))
        .collect();
    Ok((out, Value::Object(fitted)))
}

/// The spread and growth of each variant and hypothesis, and the paired comparisons.
fn summarise(segs: &[&Audited], boot: &Bootstrap) -> Value {
    let mut variants = serde_json::Map::new();
    for (v, name) in VARIANTS.iter().enumerate() {
        let mut per = serde_json::Map::new();
        for h in Hypothesis::ALL {
            let errors: Vec<f64> = segs.iter().filter_map(|s| s.error_m(v, h)).collect();
            let samples: Vec<(f64, f64)> = segs
                .iter()
                .filter_map(|s| Some((s.duration_s, s.error_m(v, h)?)))
                .collect();
            let spread: Option<Spread> = spread(&errors, boot);
            let growth: Option<Growth> = growth(&samples, boot);
            per.insert(h.name().into(), json!({"spread": spread, "growth": growth}));
        }
        let mut pairs = serde_json::Map::new();
        for (h, base) in PAIRS {
            let a: Vec<Option<f64>> = segs.iter().map(|s| s.error_m(v, h)).collect();
            let b: Vec<Option<f64>> = segs.iter().map(|s| s.error_m(v, base)).collect();
            let p: Option<Paired> = paired(&a, &b, boot);
            pairs.insert(format!("{}-vs-{}", h.name(), base.name()), json!(p));
        }
        per.insert("paired".into(), Value::Object(pairs));
        variants.insert((*name).into(), Value::Object(per));
    }
    Value::Object(variants)
}

/// Runs `audit`.
pub fn audit(args: &AuditArgs) -> Result<()> {
    let (slocum, csvs) = collect(&args.paths)?;
    if slocum.is_empty() && csvs.is_empty() {
        bail!(
            "no Slocum files or fix CSVs under {}",
            args.paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let deployments = if slocum.is_empty() {
        Vec::new()
    } else {
        read_deployments(args, &slocum)?
    };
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
    let mut all: Vec<Audited> = Vec::new();
    let mut per_deployment = Vec::new();
    let mut open_water = true;
    for d in &deployments {
        let (g, open) = ground(args, d)?;
        open_water &= open;
        bar.set_message(d.name.clone());
        let (segs, fitted) = audit_deployment(d, &g, file.as_ref())?;
        bar.inc(segs.len() as u64);
        let fit_segments: Vec<usize> = segs
            .iter()
            .filter(|s| s.role == "fit")
            .map(|s| s.segment.index)
            .collect();
        let score_segments: Vec<usize> = segs
            .iter()
            .filter(|s| s.role == "score")
            .map(|s| s.segment.index)
            .collect();
        let refs: Vec<&Audited> = segs.iter().collect();
        per_deployment.push(json!({
            "name": d.name,
            "files": d.files.len(),
            "fixes": d.fixes.len(),
            "segments": segs.len(),
            "max_depth_m": d.max_depth_m,
            "fitted_speed_mps": fitted,
            "fit_segments": fit_segments,
            "score_segments": score_segments,
            "summary": summarise(&refs, &boot),
        }));
        all.extend(segs);
    }
    bar.finish_and_clear();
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
    let refs: Vec<&Audited> = all.iter().collect();
    let ground_note = if open_water {
        "open water: a flat floor 100 m below each deployment's deepest sample, no land or masks (no relief given)"
    } else {
        "over the relief file given"
    };
    let report = json!({
        "format": "glider-range-audit/1",
        "ground": ground_note,
        "currents_file": file.as_ref().map(|f| f.name.clone()),
        "variants": VARIANTS,
        "hypotheses": Hypothesis::ALL.map(Hypothesis::name),
        "rules": {
            "surface_m": glider_formats::deployment::SURFACE_M,
            "dive_m": glider_formats::deployment::DIVE_M,
            "deployment_gap_s": glider_formats::deployment::DEPLOYMENT_GAP_S,
            "deployment_jump_m": glider_formats::deployment::DEPLOYMENT_JUMP_M,
            "replay_dt_s": glider_core::pipeline::field_audit::REPLAY_DT_S,
            "fit": "the kinematic speed is fitted per deployment and hypothesis on the earlier half of its segments (role fit) and scored on the later half (role score)",
            "persistence": "the depth-averaged current reported at the surfacing before the dive (the previous dive's), never the segment's own",
            "bootstrap": {"resamples": boot.resamples, "level": boot.level, "seed": boot.seed},
        },
        "deployments": per_deployment,
        "overall": summarise(&refs, &boot),
        "segments": all,
        "fix_tracks": tracks,
    });
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let json_text = serde_json::to_string_pretty(&report)?;
    write(&args.out.join("audit.json"), json_text.as_bytes())?;
    write(&args.out.join("audit.csv"), crate::audit_tracks::csv(&all).as_bytes())?;
    write(
        &args.out.join("audit.html"),
        crate::audit_html::html(&report, &all, &deployments).as_bytes(),
    )?;
    for line in crate::audit_tracks::table(&report) {
        outln!("{line}");
    }
    outln!("wrote {}", args.out.display());
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}
