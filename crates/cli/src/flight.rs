//! `glider-range flight` and `glider-range flight-calibrate`: the Slocum flight models on
//! a CSV record with the reference folder's `params.json`, and the calibration of
//! Cd0, Vg and mg against the measured depth rate.

use crate::exit::outln;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use glider_core::vehicle::flight::calibrate::{self, Model, Parameter};
use glider_core::vehicle::flight::{DynamicSettings, FlightParams, FlightRecord, ModelKind};
use glider_formats::flight_csv;

/// The model, record and coefficients every flight command takes.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Flight model: steady (equilibrium glide) or dynamic (inertia, added mass, RK45).
    #[arg(long, value_parser = ModelKind::parse)]
    model: ModelKind,
    /// Input CSV: time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3.
    #[arg(long)]
    input: PathBuf,
    /// Coefficients in the gliderflight reference folder's params.json layout.
    #[arg(long)]
    params: PathBuf,
}

impl RecordArgs {
    /// Reads and checks the record and the coefficients.
    fn read(&self) -> Result<(FlightRecord, FlightParams)> {
        read_inputs(&self.input, &self.params)
    }
}

fn read_inputs(input: &Path, params: &Path) -> Result<(FlightRecord, FlightParams)> {
    let text = std::fs::read_to_string(input).with_context(|| format!("reading {}", input.display()))?;
    let record = flight_csv::read_record(&text).with_context(|| format!("reading {}", input.display()))?;
    record
        .validate()
        .with_context(|| format!("checking {}", input.display()))?;
    let p = std::fs::read_to_string(params).with_context(|| format!("reading {}", params.display()))?;
    let params = FlightParams::from_json(&p).with_context(|| format!("reading {}", params.display()))?;
    Ok((record, params))
}

/// Arguments of `flight`.
#[derive(Debug, Args)]
pub struct FlightArgs {
    #[command(flatten)]
    record: RecordArgs,
    /// Output CSV: t,u,w,U,alpha,pitch,ww,depth.
    #[arg(long)]
    out: PathBuf,
    /// Integrator relative tolerance (dynamic model; scipy's default).
    #[arg(long, default_value_t = 1e-3)]
    rtol: f64,
    /// Integrator absolute tolerance (dynamic model; scipy's default).
    #[arg(long, default_value_t = 1e-6)]
    atol: f64,
}

/// Arguments of `flight-calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// The model, the record and the starting coefficients.
    #[command(flatten)]
    record: RecordArgs,
    /// Coefficients to fit, comma-separated: Cd0, Vg, mg.
    #[arg(long, value_delimiter = ',', default_value = "Cd0,mg")]
    fit: Vec<String>,
    /// Mask samples shallower than this (m, from pressure at 1 bar per 10 m).
    #[arg(long, default_value_t = 2.0)]
    min_depth_m: f64,
    /// Mask samples with |pitch| below this (degrees): dive apices and surfacing.
    #[arg(long, default_value_t = 10.0)]
    min_abs_pitch_deg: f64,
    /// Nelder-Mead tolerance on the scaled parameters (gliderflight: 1e-4 steady, 1e-2 dynamic).
    #[arg(long)]
    xtol: Option<f64>,
}

/// Runs `flight`.
pub fn run(args: &FlightArgs) -> Result<()> {
    let (record, params) = args.record.read()?;
    let settings = DynamicSettings {
        rtol: args.rtol,
        atol: args.atol,
        ..params.dynamic_settings()?
    };
    let (out, stats) = glider_core::vehicle::flight::run(args.record.model, &record, &params, Some(settings))?;
    if let Some(stats) = stats {
        eprintln!(
            "dynamic model: {} accepted steps, {} rejected, {} right-hand-side evaluations",
            stats.accepted, stats.rejected, stats.evaluations
        );
    }
    std::fs::write(&args.out, flight_csv::write_result(&out))
        .with_context(|| format!("writing {}", args.out.display()))?;
    outln!("wrote {} rows to {}", out.len(), args.out.display());
    Ok(())
}

/// Runs `flight-calibrate` and prints the fit as JSON.
pub fn calibrate(args: &CalibrateArgs) -> Result<()> {
    let (record, params) = args.record.read()?;
    let start = params.coefficients()?;
    let fit: Vec<Parameter> = args
        .fit
        .iter()
        .map(|n| Parameter::parse(n.trim()))
        .collect::<Result<_, _>>()?;
    if !(args.min_depth_m.is_finite() && args.min_abs_pitch_deg.is_finite()) {
        bail!("--min-depth-m and --min-abs-pitch-deg must be finite");
    }
    let exclude: Vec<bool> = (0..record.len())
        .map(|i| {
            record.pressure_bar[i] * 10. < args.min_depth_m
                || record.pitch_rad[i].abs() < args.min_abs_pitch_deg.to_radians()
        })
        .collect();
    let (model, xtol) = match args.record.model {
        ModelKind::Steady => (
            Model::Steady {
                rho0_kgm3: params.steady_state.rho0,
            },
            args.xtol.unwrap_or(1e-4),
        ),
        ModelKind::Dynamic => (Model::Dynamic(params.dynamic_settings()?), args.xtol.unwrap_or(1e-2)),
    };
    let result = calibrate::calibrate(&record, &start, &fit, model, &exclude, xtol)?;
    let fitted: serde_json::Map<String, serde_json::Value> = result
        .fitted
        .iter()
        .map(|(p, v)| (p.name().to_string(), serde_json::json!(v)))
        .collect();
    let report = serde_json::json!({
        "model": format!("{:?}", args.record.model).to_lowercase(),
        "fitted": fitted,
        "rms_before_mps": result.rms_before_mps,
        "rms_after_mps": result.rms_after_mps,
        "samples_used": result.samples_used,
        "samples_masked": record.len() - result.samples_used,
        "evaluations": result.evaluations,
        "iterations": result.iterations,
        "converged": result.converged,
    });
    outln!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

/// Arguments of `bench-flight`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Input CSV (as for `flight`).
    #[arg(long)]
    input: PathBuf,
    /// Coefficients (params.json layout).
    #[arg(long)]
    params: PathBuf,
    /// Timed runs of each model after three warm-up runs.
    #[arg(long, default_value_t = 50)]
    runs: usize,
}

/// Times both models on one record; prints one JSON line per model (the same workload
/// as `flight_bench` in wasm).
pub fn bench(args: &BenchArgs) -> Result<()> {
    let (record, params) = read_inputs(&args.input, &args.params)?;
    for kind in [ModelKind::Steady, ModelKind::Dynamic] {
        for _ in 0..3 {
            glider_core::vehicle::flight::run(kind, &record, &params, None)?;
        }
        let mut samples = Vec::with_capacity(args.runs);
        let mut last = None;
        for _ in 0..args.runs {
            let t0 = std::time::Instant::now();
            last = Some(glider_core::vehicle::flight::run(kind, &record, &params, None)?.0);
            samples.push(t0.elapsed().as_secs_f64() * 1000.0);
        }
        let csv = last.map(|r| flight_csv::write_result(&r)).unwrap_or_default();
        samples.sort_by(f64::total_cmp);
        let median = samples.get(args.runs / 2).copied().unwrap_or(f64::NAN);
        let json = serde_json::json!({
            "workload": format!("flight_{kind:?}").to_lowercase(), "rows": record.len(), "runs": args.runs,
            "median_ms": median, "us_per_sample": median * 1000.0 / record.len() as f64,
            "digest": glider_core::foundation::canonical::sha256_hex(csv.as_bytes()),
        });
        outln!("{json}");
    }
    Ok(())
}
