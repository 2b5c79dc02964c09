//! The evaluator: a distance-weighted local-kernel (Barnes-type) update of the planner
//! prior at the evaluation lattice from accepted observations, and the reconstruction
//! skill S_rec = 1 − RMSE_post / RMSE_prior against the hidden reference.
//!
//! Kernel distances are measured in the [`LocalFrame`] at the lattice centre, where the
//! Gaussian weight factorises into per-axis terms; the update then costs
//! O(observations × (nlon + nlat + ndepth)) exponentials and one multiply-add per
//! observation and lattice point. With no accepted observations the posterior equals the
//! prior, so a prior-only control scores exactly 0.

use serde::{Deserialize, Serialize};

use super::observe::Observation;
use crate::foundation::geo::{GeoPoint, LocalFrame, LonLat};
use crate::science::environment::Environment;
use crate::world::bathymetry::Bathymetry;

/// Reconstruction scores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScienceMetrics {
    /// S_rec = 1 − RMSE_post / RMSE_prior; `None` when the prior is already exact.
    pub skill: Option<f64>,
    /// RMSE of the prior against the reference on the lattice.
    pub rmse_prior: f64,
    /// RMSE of the posterior against the reference on the lattice.
    pub rmse_post: f64,
    /// Lattice points scored (in water, with a reference value).
    pub lattice_points: usize,
    /// Accepted observations used.
    pub observations_used: usize,
    /// observations_used / lattice_points.
    pub obs_to_lattice_ratio: f64,
}

/// The lattice with the prior and reference sampled on it.
#[derive(Debug, Clone, PartialEq)]
pub struct LatticeTruth {
    frame: LocalFrame,
    lon_rad: Vec<f64>,
    lat_rad: Vec<f64>,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    z_m: Vec<f64>,
    /// Prior at each point (NaN where the point is excluded), index (iz·nlat + iy)·nlon + ix.
    prior: Vec<f64>,
    reference: Vec<f64>,
    valid: usize,
}

/// Skill from two RMSEs; `None` when the prior is already perfect.
///
/// ```
/// use glider_core::science::evaluate::skill;
/// assert_eq!(skill(0.5, 0.5), Some(0.0)); // prior-only control
/// assert_eq!(skill(0.5, 0.0), Some(1.0)); // perfect posterior
/// assert_eq!(skill(0.0, 0.0), None);
/// ```
pub fn skill(rmse_prior: f64, rmse_post: f64) -> Option<f64> {
    (rmse_prior > 0.0).then(|| 1.0 - rmse_post / rmse_prior)
}

/// Root-mean-square difference over points where both are finite.
pub fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for (x, y) in a.iter().zip(b) {
        if x.is_finite() && y.is_finite() {
            s += (x - y) * (x - y);
            n += 1;
        }
    }
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

impl LatticeTruth {
    /// Samples prior and reference at every lattice point that lies in water (seabed
    /// deeper than the lattice depth) and where both fields have values.
    pub fn new(env: &Environment, bathy: &Bathymetry) -> Self {
        let l = &env.objective.lattice;
        let center = GeoPoint::new(0.5 * (l.lon.start + l.lon.end()), 0.5 * (l.lat.start + l.lat.end()));
        let frame = LocalFrame::new(center.to_lonlat("lattice centre").unwrap_or(LonLat::new(0.0, 0.0)));
        let points: Vec<LonLat> = (0..l.lat.len)
            .flat_map(|j| (0..l.lon.len).map(move |i| (i, j)))
            .map(|(i, j)| {
                GeoPoint::new(l.lon.value(i), l.lat.value(j))
                    .to_lonlat("lattice")
                    .unwrap_or(LonLat::new(f64::NAN, f64::NAN))
            })
            .collect();
        let x_m = (0..l.lon.len).map(|i| frame.to_local(points[i]).0).collect();
        let y_m = (0..l.lat.len)
            .map(|j| frame.to_local(points[j * l.lon.len]).1)
            .collect();
        let mut prior = Vec::with_capacity(points.len() * l.depths_m.len());
        let mut reference = Vec::with_capacity(prior.capacity());
        let mut valid = 0;
        for &z in &l.depths_m {
            for &p in &points {
                let wet = bathy.depth_at(p).is_some_and(|d| d > z);
                let pair = wet
                    .then(|| {
                        Some((
                            env.prior.sample(p, z, l.time_s).ok()?,
                            env.reference().sample(p, z, l.time_s).ok()?,
                        ))
                    })
                    .flatten();
                match pair {
                    Some((a, r)) => {
                        prior.push(a);
                        reference.push(r);
                        valid += 1;
                    }
                    None => {
                        prior.push(f64::NAN);
                        reference.push(f64::NAN);
                    }
                }
            }
        }
        let lon_rad = (0..l.lon.len).map(|i| points[i].lon_rad).collect();
        let lat_rad = (0..l.lat.len).map(|j| points[j * l.lon.len].lat_rad).collect();
        Self {
            frame,
            lon_rad,
            lat_rad,
            x_m,
            y_m,
            z_m: l.depths_m.clone(),
            prior,
            reference,
            valid,
        }
    }

    /// Horizontal position of lattice point `k` (index (iz·nlat + iy)·nlon + ix).
    pub fn position(&self, k: usize) -> LonLat {
        let nx = self.lon_rad.len();
        let ny = self.lat_rad.len();
        LonLat::new(self.lon_rad[k % nx], self.lat_rad[(k / nx) % ny])
    }

    /// RMSE of the prior and of `field` against the reference, and the number of points,
    /// over the lattice points where `keep` holds.
    pub fn rmse_where(&self, field: &[f64], keep: impl Fn(usize) -> bool) -> (f64, f64, usize) {
        let (mut a, mut b): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
        let mut reference = Vec::new();
        for k in (0..self.prior.len()).filter(|&k| keep(k) && self.prior[k].is_finite()) {
            a.push(self.prior[k]);
            b.push(field[k]);
            reference.push(self.reference[k]);
        }
        (rmse(&a, &reference), rmse(&b, &reference), a.len())
    }

    /// Number of lattice points scored.
    pub fn valid_points(&self) -> usize {
        self.valid
    }

    /// Prior at the lattice (NaN at excluded points).
    pub fn prior(&self) -> &[f64] {
        &self.prior
    }

    /// RMSE of any reconstruction on this lattice against the reference.
    pub fn rmse_of(&self, field: &[f64]) -> f64 {
        rmse(field, &self.reference)
    }

    /// The reference itself as a reconstruction: RMSE 0, the perfect-posterior bound.
    pub fn perfect_posterior(&self) -> Vec<f64> {
        self.reference.clone()
    }
}

/// Updates the prior at the lattice from accepted observations.
pub fn posterior(env: &Environment, lattice: &LatticeTruth, observations: &[Observation]) -> (Vec<f64>, usize) {
    let mut update = KernelUpdate::new(lattice);
    update.add(env, lattice, observations);
    (update.posterior(env, lattice), update.used())
}

/// The kernel update's sums, to which observations can be added as they arrive (a
/// closed-loop planner's training signal after every dive, `glider_range`'s Gymnasium
/// environment): adding observations in the order [`posterior`] is given them gives its
/// posterior bit for bit.
///
/// ```
/// use glider_core::pipeline::{episode::Episode, run::{RunOptions, run_planner}};
/// use glider_core::planning::planners::Direct;
/// use glider_core::science::evaluate::{KernelUpdate, LatticeTruth, posterior};
/// # let episode = Episode::from_json(include_str!("../../../../episodes/csf/episode.json")).unwrap();
/// let r = run_planner(&episode, &Direct, 1, RunOptions::default()).unwrap();
/// let (env, lattice) = (episode.environment(), LatticeTruth::new(episode.environment(), episode.bathymetry()));
/// let (half, rest) = r.observations.split_at(r.observations.len() / 2);
/// let mut update = KernelUpdate::new(&lattice);
/// update.add(env, &lattice, half);
/// update.add(env, &lattice, rest);
/// let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>(); // NaN off the lattice
/// assert_eq!(bits(update.posterior(env, &lattice)), bits(posterior(env, &lattice, &r.observations).0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KernelUpdate {
    num: Vec<f64>,
    den: Vec<f64>,
    used: usize,
}

impl KernelUpdate {
    /// No observations yet: the posterior is the prior.
    pub fn new(lattice: &LatticeTruth) -> Self {
        let n = lattice.x_m.len() * lattice.y_m.len() * lattice.z_m.len();
        Self {
            num: vec![0.0; n],
            den: vec![0.0; n],
            used: 0,
        }
    }

    /// Accepted observations used so far.
    pub fn used(&self) -> usize {
        self.used
    }

    /// Adds the accepted observations among `observations`.
    pub fn add(&mut self, env: &Environment, lattice: &LatticeTruth, observations: &[Observation]) {
        let k = env.objective.kernel;
        let t_a = env.objective.lattice.time_s;
        let (nx, ny, nz) = (lattice.x_m.len(), lattice.y_m.len(), lattice.z_m.len());
        let (mut wx, mut wy, mut wz) = (vec![0.0; nx], vec![0.0; ny], vec![0.0; nz]);
        let gauss = |d: f64, scale: f64| libm::exp(-0.5 * (d / scale) * (d / scale));
        for o in observations.iter().filter(|o| o.accepted()) {
            let (Some(value), Ok(p)) = (o.value, GeoPoint::new(o.lon_deg, o.lat_deg).to_lonlat("observation")) else {
                continue;
            };
            let Ok(background) = env.prior.sample(p, o.depth_m, o.t_s) else {
                continue;
            };
            let innovation = value - background;
            let wt = k.time_scale_s.map_or(1.0, |lt| gauss(o.t_s - t_a, lt));
            let (x, y) = lattice.frame.to_local(p);
            for (w, &xi) in wx.iter_mut().zip(&lattice.x_m) {
                *w = gauss(xi - x, k.horizontal_scale_m);
            }
            for (w, &yj) in wy.iter_mut().zip(&lattice.y_m) {
                *w = gauss(yj - y, k.horizontal_scale_m);
            }
            for (w, &zk) in wz.iter_mut().zip(&lattice.z_m) {
                *w = wt * gauss(zk - o.depth_m, k.vertical_scale_m);
            }
            for (iz, &a) in wz.iter().enumerate() {
                for (iy, &b) in wy.iter().enumerate() {
                    let ab = a * b;
                    if ab == 0.0 {
                        continue;
                    }
                    let row = (iz * ny + iy) * nx;
                    for (ix, &c) in wx.iter().enumerate() {
                        let w = ab * c;
                        self.num[row + ix] += w * innovation;
                        self.den[row + ix] += w;
                    }
                }
            }
            self.used += 1;
        }
    }

    /// The posterior at the lattice from the observations added so far.
    pub fn posterior(&self, env: &Environment, lattice: &LatticeTruth) -> Vec<f64> {
        let k = env.objective.kernel;
        lattice
            .prior
            .iter()
            .zip(self.num.iter().zip(&self.den))
            .map(|(&prior, (&n, &d))| {
                if d > 0.0 {
                    prior + n / (k.prior_weight + d)
                } else {
                    prior
                }
            })
            .collect()
    }

    /// The skill S_rec of [`KernelUpdate::posterior`] (`None` when the prior is exact).
    pub fn skill(&self, env: &Environment, lattice: &LatticeTruth) -> Option<f64> {
        skill(
            lattice.rmse_of(&lattice.prior),
            lattice.rmse_of(&self.posterior(env, lattice)),
        )
    }
}

/// Scores observations: posterior on the lattice, RMSEs and skill.
pub fn evaluate(env: &Environment, bathy: &Bathymetry, observations: &[Observation]) -> ScienceMetrics {
    evaluate_on_lattice(env, bathy, observations).0
}

/// [`evaluate`], also returning the lattice and the posterior for finer reports.
pub fn evaluate_on_lattice(
    env: &Environment,
    bathy: &Bathymetry,
    observations: &[Observation],
) -> (ScienceMetrics, LatticeTruth, Vec<f64>) {
    let lattice = LatticeTruth::new(env, bathy);
    let (post, used) = posterior(env, &lattice, observations);
    let rmse_prior = lattice.rmse_of(&lattice.prior);
    let rmse_post = lattice.rmse_of(&post);
    let points = lattice.valid_points();
    let metrics = ScienceMetrics {
        skill: skill(rmse_prior, rmse_post),
        rmse_prior,
        rmse_post,
        lattice_points: points,
        observations_used: used,
        obs_to_lattice_ratio: if points == 0 { 0.0 } else { used as f64 / points as f64 },
    };
    (metrics, lattice, post)
}

/// A result the evaluator has scored: the proof [`revealed_reference`] asks for
/// (`pipeline::artifact::MissionResult` implements it).
pub trait Scored {
    /// Digest of the episode the result was scored on.
    fn scored_episode_digest(&self) -> &str;
}

/// The hidden reference at `points` (degrees) and (`depth_m`, `t_s`), for showing *after*
/// a run is scored, labelled evaluator-only. It asks for the scored result as the proof
/// of scoring and refuses one from another episode; planners never hold an
/// [`Environment`], so this does not open the information boundary.
pub fn revealed_reference(
    env: &Environment,
    episode_digest: &str,
    scored: &impl Scored,
    points: &[GeoPoint],
    depth_m: f64,
    t_s: f64,
) -> Option<Vec<Option<f64>>> {
    if scored.scored_episode_digest() != episode_digest {
        return None;
    }
    Some(
        points
            .iter()
            .map(|p| {
                let q = p.to_lonlat("reveal").ok()?;
                env.reference().sample(q, depth_m, t_s).ok()
            })
            .collect(),
    )
}
