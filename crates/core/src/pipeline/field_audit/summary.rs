//! The audit's statistics: error spread (median and interquartile range with percentile
//! bootstrap intervals), the paired comparison of two hypotheses on the segments both
//! apply to (the paper's "improved three, worsened five; median paired change +1.16 km"),
//! and error growth with segment duration. Intervals use the benchmark's seeded
//! bootstrap ([`crate::pipeline::stats::Bootstrap`]), so they repeat bit for bit.

use serde::Serialize;

use crate::pipeline::stats::{Bootstrap, IndexSets, Interval, quantile};

/// The spread of one set of errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Segments.
    pub n: usize,
    /// Median error (m) with its interval.
    pub median_m: Interval,
    /// First quartile (m).
    pub q25_m: f64,
    /// Third quartile (m).
    pub q75_m: f64,
    /// Interquartile range (m) with its interval.
    pub iqr_m: Interval,
    /// Largest error (m).
    pub max_m: f64,
}

/// The median of a sample (`NaN` when empty).
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() { f64::NAN } else { quantile(&v, 0.5) }
}

fn iqr(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    quantile(&v, 0.75) - quantile(&v, 0.25)
}

/// A statistic and its bootstrap interval over the resamples `sets` of `values` (drawn
/// once for all the statistics of one sample), each gathered into one reused buffer.
fn bootstrapped(values: &[f64], boot: &Bootstrap, sets: &IndexSets, stat: fn(&[f64]) -> f64) -> Interval {
    let mut sample = Vec::with_capacity(values.len());
    let resampled = sets
        .iter()
        .map(|set| {
            sample.clear();
            sample.extend(set.iter().map(|&i| values[i]));
            stat(&sample)
        })
        .collect();
    boot.interval(stat(values), resampled)
}

/// The spread of `errors_m`; `None` when empty.
///
/// ```
/// use glider_core::pipeline::{field_audit::summary::spread, stats::Bootstrap};
/// let s = spread(&[100.0, 200.0, 300.0, 400.0, 500.0], &Bootstrap::default()).unwrap();
/// assert_eq!((s.median_m.estimate, s.q25_m, s.q75_m, s.iqr_m.estimate), (300.0, 200.0, 400.0, 200.0));
/// assert!(s.median_m.lo >= 100.0 && s.median_m.hi <= 500.0);
/// ```
pub fn spread(errors_m: &[f64], boot: &Bootstrap) -> Option<Spread> {
    if errors_m.is_empty() {
        return None;
    }
    let mut v = errors_m.to_vec();
    v.sort_by(f64::total_cmp);
    let sets = boot.index_sets(v.len());
    Some(Spread {
        n: v.len(),
        median_m: bootstrapped(&v, boot, &sets, median),
        q25_m: quantile(&v, 0.25),
        q75_m: quantile(&v, 0.75),
        iqr_m: bootstrapped(&v, boot, &sets, iqr),
        max_m: v[v.len() - 1],
    })
}

/// One hypothesis against another on the segments both apply to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Paired {
    /// Segments with both errors.
    pub n: usize,
    /// Segments where the hypothesis's error is smaller than the baseline's.
    pub improved: usize,
    /// Segments where it is larger.
    pub worsened: usize,
    /// Median of (hypothesis − baseline) errors (m), negative when it helps, with its
    /// interval.
    pub median_change_m: Interval,
}

/// `errors_m` against `baseline_m`, pair by pair (`None` entries are skipped; `None`
/// when no pair is complete).
///
/// ```
/// use glider_core::pipeline::{field_audit::summary::paired, stats::Bootstrap};
/// let p = paired(&[Some(100.0), Some(300.0), None], &[Some(200.0), Some(250.0), Some(9.0)], &Bootstrap::default()).unwrap();
/// assert_eq!((p.n, p.improved, p.worsened), (2, 1, 1));
/// assert_eq!(p.median_change_m.estimate, -25.0);
/// ```
pub fn paired(errors_m: &[Option<f64>], baseline_m: &[Option<f64>], boot: &Bootstrap) -> Option<Paired> {
    let changes: Vec<f64> = errors_m
        .iter()
        .zip(baseline_m)
        .filter_map(|(e, b)| Some((*e)? - (*b)?))
        .collect();
    if changes.is_empty() {
        return None;
    }
    Some(Paired {
        n: changes.len(),
        improved: changes.iter().filter(|&&c| c < 0.0).count(),
        worsened: changes.iter().filter(|&&c| c > 0.0).count(),
        median_change_m: bootstrapped(&changes, boot, &boot.index_sets(changes.len()), median),
    })
}

/// Errors of segments within one duration band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Band {
    /// Shortest duration in the band (h, inclusive).
    pub from_h: f64,
    /// Longest (h, exclusive).
    pub to_h: f64,
    /// Segments.
    pub n: usize,
    /// Median error (m); `NaN` when empty.
    pub median_m: f64,
}

/// How the error grows with the time the glider was left to itself.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Growth {
    /// Least-squares slope through the origin of error against duration (m per hour),
    /// with its interval: the drift rate the hypothesis leaves unexplained.
    pub slope_m_per_h: Interval,
    /// Median error per duration band.
    pub bands: Vec<Band>,
}

/// Duration bands (h) the growth table uses.
pub const BANDS_H: [f64; 5] = [0.0, 0.5, 1.5, 3.0, f64::INFINITY];

fn slope_through_origin(pairs: &[(f64, f64)]) -> f64 {
    let sxx: f64 = pairs.iter().map(|(x, _)| x * x).sum();
    let sxy: f64 = pairs.iter().map(|(x, y)| x * y).sum();
    sxy / sxx
}

/// Error growth of `(duration_s, error_m)` pairs; `None` when empty.
///
/// ```
/// use glider_core::pipeline::{field_audit::summary::growth, stats::Bootstrap};
/// let g = growth(&[(3600.0, 500.0), (7200.0, 1000.0)], &Bootstrap::default()).unwrap();
/// assert!((g.slope_m_per_h.estimate - 500.0).abs() < 1e-9);
/// assert_eq!(g.bands[1].n, 1);
/// ```
pub fn growth(samples: &[(f64, f64)], boot: &Bootstrap) -> Option<Growth> {
    if samples.is_empty() {
        return None;
    }
    let pairs: Vec<(f64, f64)> = samples.iter().map(|&(d, e)| (d / 3600.0, e)).collect();
    let resampled = boot
        .index_sets(pairs.len())
        .iter()
        .map(|set| slope_through_origin(&set.iter().map(|&i| pairs[i]).collect::<Vec<_>>()))
        .collect();
    let slope_m_per_h = boot.interval(slope_through_origin(&pairs), resampled);
    let bands = BANDS_H
        .windows(2)
        .map(|w| {
            let e: Vec<f64> = pairs
                .iter()
                .filter(|(h, _)| *h >= w[0] && *h < w[1])
                .map(|p| p.1)
                .collect();
            Band {
                from_h: w[0],
                to_h: w[1],
                n: e.len(),
                median_m: median(&e),
            }
        })
        .collect();
    Some(Growth { slope_m_per_h, bands })
}
