//! The statistics a benchmark reports, so that "planner A beat planner B" comes with how
//! sure one can be: means with percentile-bootstrap intervals, paired differences against a
//! baseline (pairs share a seed: the same ocean, the same noise), win rates, Kendall's τ-b,
//! and the bootstrap probability that each planner ranks first.
//!
//! Written here rather than taken from a crate: the bootstrap must draw from the project's
//! seeded ChaCha streams ([`crate::foundation::rng`]) so that an interval is bit-identical
//! natively and in wasm, and the pieces are a few lines each; they are checked against
//! SciPy (`scipy.stats.bootstrap`, `kendalltau`) in tests/gliderflight/check_stats.py.
//!
//! Quantiles interpolate linearly between order statistics (NumPy's default, Hyndman and
//! Fan's type 7), so an interval is `[q(α/2), q(1 − α/2)]` of the resampled statistic.

use rand_chacha::rand_core::RngCore;
use serde::Serialize;

use crate::foundation::rng::{self, Purpose};

/// Bootstrap resamples a benchmark uses unless told otherwise.
pub const RESAMPLES: usize = 10_000;
/// Coverage of the reported intervals.
pub const LEVEL: f64 = 0.95;

/// A statistic with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// The statistic on the sample itself.
    pub estimate: f64,
    /// Lower end of the interval.
    pub lo: f64,
    /// Upper end of the interval.
    pub hi: f64,
}

/// How the bootstrap draws: resamples, coverage and the seed of its stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bootstrap {
    /// Resamples (10,000 by default).
    pub resamples: usize,
    /// Coverage, e.g. 0.95.
    pub level: f64,
    /// Seed of the resampling stream.
    pub seed: u64,
}

impl Default for Bootstrap {
    fn default() -> Self {
        Self {
            resamples: RESAMPLES,
            level: LEVEL,
            seed: 1,
        }
    }
}

impl Bootstrap {
    /// Resample index sets of `n` items: `resamples` draws of `n` indices with replacement,
    /// the same sets for every statistic computed with this bootstrap and `n`.
    pub fn index_sets(&self, n: usize) -> IndexSets {
        let mut rng = rng::stream(self.seed, Purpose::Bootstrap);
        IndexSets {
            n,
            resamples: self.resamples,
            flat: (0..self.resamples * n).map(|_| below(&mut rng, n)).collect(),
        }
    }

    /// The mean of `values` with its percentile interval (`None` for an empty sample).
    ///
    /// ```
    /// use glider_core::pipeline::stats::Bootstrap;
    /// let ci = Bootstrap::default().mean(&[1.0, 2.0, 3.0, 4.0]).unwrap();
    /// assert_eq!(ci.estimate, 2.5);
    /// assert!(ci.lo < 2.5 && ci.hi > 2.5 && ci.lo >= 1.0 && ci.hi <= 4.0);
    /// ```
    pub fn mean(&self, values: &[f64]) -> Option<Interval> {
        self.mean_over(values, &self.index_sets(values.len()))
    }

    /// [`Bootstrap::mean`] over sets already drawn for `values.len()` items.
    fn mean_over(&self, values: &[f64], sets: &IndexSets) -> Option<Interval> {
        let estimate = mean(values)?;
        let means: Vec<f64> = sets
            .iter()
            .map(|set| set.iter().map(|&i| values[i]).sum::<f64>() / set.len() as f64)
            .collect();
        Some(self.interval(estimate, means))
    }

    /// The interval of resampled statistics around `estimate`.
    pub fn interval(&self, estimate: f64, mut resampled: Vec<f64>) -> Interval {
        resampled.sort_by(f64::total_cmp);
        let tail = (1.0 - self.level) / 2.0;
        Interval {
            estimate,
            lo: quantile(&resampled, tail),
            hi: quantile(&resampled, 1.0 - tail),
        }
    }
}

/// A [`Bootstrap`] that keeps the index sets it draws, by sample size: every interval over
/// `n` values uses the same sets, so a comparison of many metrics and planners draws each
/// size once. Its intervals are [`Bootstrap::mean`]'s and [`Bootstrap::first_place`]'s.
#[derive(Debug)]
pub struct Resampler {
    boot: Bootstrap,
    drawn: Vec<IndexSets>,
}

impl Resampler {
    /// A resampler drawing as `boot` does.
    pub fn new(boot: Bootstrap) -> Self {
        Self {
            boot,
            drawn: Vec::new(),
        }
    }

    fn sets(&mut self, n: usize) -> &IndexSets {
        let k = match self.drawn.iter().position(|s| s.n == n) {
            Some(k) => k,
            None => {
                self.drawn.push(self.boot.index_sets(n));
                self.drawn.len() - 1
            }
        };
        &self.drawn[k]
    }

    /// [`Bootstrap::mean`].
    pub fn mean(&mut self, values: &[f64]) -> Option<Interval> {
        let boot = self.boot;
        boot.mean_over(values, self.sets(values.len()))
    }

    /// [`Bootstrap::first_place`].
    pub fn first_place(&mut self, values: &[Vec<f64>], higher_is_better: bool) -> Vec<f64> {
        let seeds = values.first().map_or(0, Vec::len);
        first_place_over(values, higher_is_better, self.sets(seeds))
    }
}

/// A bootstrap's resample index sets ([`Bootstrap::index_sets`]), in one buffer: ten
/// thousand small vectors cost more to allocate than to draw.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IndexSets {
    n: usize,
    resamples: usize,
    flat: Vec<usize>,
}

impl IndexSets {
    /// The sets in draw order, `n` indices each.
    pub fn iter(&self) -> impl Iterator<Item = &[usize]> {
        let n = self.n;
        (0..self.resamples).map(move |r| &self.flat[r * n..(r + 1) * n])
    }

    /// Number of sets (the bootstrap's resamples).
    pub fn len(&self) -> usize {
        self.resamples
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.resamples == 0
    }
}

/// A uniform index below `n` (rejection sampling, so every index is equally likely).
fn below(rng: &mut impl RngCore, n: usize) -> usize {
    let n = n as u64;
    let zone = u64::MAX - u64::MAX % n;
    loop {
        let x = rng.next_u64();
        if x < zone {
            return (x % n) as usize;
        }
    }
}

/// The arithmetic mean, `None` when empty.
pub fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

/// The `p` quantile of sorted values, linear between order statistics (NumPy's default).
///
/// ```
/// use glider_core::pipeline::stats::quantile;
/// assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.5);
/// assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.25), 1.75);
/// ```
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + f * (next - sorted[i]),
        None => sorted[i],
    }
}

/// Kendall's τ-b between two samples of equal length, tie-corrected (SciPy's `kendalltau`
/// default); `None` when either sample is constant or they are shorter than two.
///
/// ```
/// use glider_core::pipeline::stats::kendall_tau_b;
/// assert_eq!(kendall_tau_b(&[1.0, 2.0, 3.0], &[10.0, 20.0, 30.0]), Some(1.0));
/// assert_eq!(kendall_tau_b(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
/// assert_eq!(kendall_tau_b(&[1.0, 1.0], &[1.0, 2.0]), None);
/// ```
pub fn kendall_tau_b(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    let (mut concordant, mut discordant, mut ties_x, mut ties_y) = (0i64, 0i64, 0i64, 0i64);
    for i in 0..n {
        for j in i + 1..n {
            let (dx, dy) = (x[i] - x[j], y[i] - y[j]);
            match (dx == 0.0, dy == 0.0) {
                (true, true) => {}
                (true, false) => ties_x += 1,
                (false, true) => ties_y += 1,
                (false, false) if (dx > 0.0) == (dy > 0.0) => concordant += 1,
                (false, false) => discordant += 1,
            }
        }
    }
    let denominator = (((concordant + discordant + ties_x) * (concordant + discordant + ties_y)) as f64).sqrt();
    (denominator > 0.0).then(|| (concordant - discordant) as f64 / denominator)
}

/// The share of pairs where `a` beats `b` (`higher_is_better` says which way), ties
/// counting half; `None` without pairs.
///
/// ```
/// use glider_core::pipeline::stats::win_rate;
/// assert_eq!(win_rate(&[3.0, 1.0, 2.0], &[2.0, 2.0, 2.0], true), Some(0.5));
/// ```
pub fn win_rate(a: &[f64], b: &[f64], higher_is_better: bool) -> Option<f64> {
    let n = a.len().min(b.len());
    let score: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| match x.partial_cmp(y) {
            Some(core::cmp::Ordering::Equal) | None => 0.5,
            Some(core::cmp::Ordering::Greater) if higher_is_better => 1.0,
            Some(core::cmp::Ordering::Less) if !higher_is_better => 1.0,
            Some(_) => 0.0,
        })
        .sum();
    (n > 0).then(|| score / n as f64)
}

impl Bootstrap {
    /// For a table `values[planner][seed]` with no gaps: each planner's bootstrap
    /// probability of ranking first by its mean (seeds resampled jointly, as the pairing
    /// requires; a tie for first shares the resample equally), in the table's order.
    ///
    /// ```
    /// use glider_core::pipeline::stats::Bootstrap;
    /// let table = vec![vec![1.0, 1.1, 0.9, 1.0], vec![0.2, 0.3, 0.1, 0.2]];
    /// assert_eq!(Bootstrap::default().first_place(&table, true), vec![1.0, 0.0]);
    /// ```
    pub fn first_place(&self, values: &[Vec<f64>], higher_is_better: bool) -> Vec<f64> {
        let seeds = values.first().map_or(0, Vec::len);
        first_place_over(values, higher_is_better, &self.index_sets(seeds))
    }
}

/// [`Bootstrap::first_place`] over sets already drawn for the table's seeds.
fn first_place_over(values: &[Vec<f64>], higher_is_better: bool, sets: &IndexSets) -> Vec<f64> {
    let seeds = values.first().map_or(0, Vec::len);
    let mut wins = vec![0.0; values.len()];
    if seeds == 0 {
        return wins;
    }
    for set in sets.iter() {
        let means: Vec<f64> = values
            .iter()
            .map(|row| set.iter().map(|&i| row[i]).sum::<f64>() / seeds as f64)
            .collect();
        let better = |m: f64, than: f64| if higher_is_better { m > than } else { m < than };
        let best = means[1..]
            .iter()
            .fold(means[0], |b, &m| if better(m, b) { m } else { b });
        let tied = means.iter().filter(|&&m| m == best).count() as f64;
        for (w, m) in wins.iter_mut().zip(&means) {
            if *m == best {
                *w += 1.0 / tied;
            }
        }
    }
    wins.iter().map(|w| w / sets.len() as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_of_a_mean_approaches_the_normal_one() {
        // 400 values, uniform on [0, 1) from a fixed stream: the percentile interval of the
        // mean approaches mean ± 1.96 σ/√n (the central limit theorem), within a few percent.
        let mut r = rng::stream(9, Purpose::Generator);
        let xs: Vec<f64> = (0..400).map(|_| rng::uniform(&mut r)).collect();
        let m = mean(&xs).unwrap();
        let sd = (xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (xs.len() - 1) as f64).sqrt();
        let half = 1.959964 * sd / (xs.len() as f64).sqrt();
        let ci = Bootstrap::default().mean(&xs).unwrap();
        assert!(
            ((ci.hi - ci.lo) / (2.0 * half) - 1.0).abs() < 0.05,
            "{ci:?} against ±{half}"
        );
        assert!((0.5 * (ci.lo + ci.hi) - m).abs() < 0.1 * half, "{ci:?} centred on {m}");
    }

    #[test]
    fn the_bootstrap_is_seeded() {
        let xs = [0.3, 0.1, 0.4, 0.1, 0.5, 0.9];
        let a = Bootstrap::default().mean(&xs).unwrap();
        assert_eq!(a, Bootstrap::default().mean(&xs).unwrap());
        // Another seed draws other resamples (its interval may still coincide: with six
        // values the resampled means take few distinct values).
        let other = Bootstrap {
            seed: 2,
            ..Bootstrap::default()
        };
        assert_ne!(other.index_sets(6), Bootstrap::default().index_sets(6));
    }

    #[test]
    fn tau_b_corrects_for_ties_as_the_formula_says() {
        // x has one tied pair, y none: n0 = 6 pairs, n1 = 1, n2 = 0; by hand, the other five
        // pairs are concordant and none discordant, so τ-b = 5 / √((6 − 1)(6 − 0)).
        let (x, y) = ([1.0, 2.0, 2.0, 3.0], [1.0, 3.0, 2.0, 4.0]);
        let want = 5.0 / 30.0f64.sqrt();
        assert!((kendall_tau_b(&x, &y).unwrap() - want).abs() < 1e-15);
    }

    #[test]
    fn a_clear_winner_ranks_first_in_every_resample_and_a_coin_toss_shares() {
        let boot = Bootstrap {
            resamples: 2000,
            ..Bootstrap::default()
        };
        let same = vec![vec![1.0, 2.0, 3.0], vec![1.0, 2.0, 3.0]];
        assert_eq!(boot.first_place(&same, true), vec![0.5, 0.5]);
        let lower = vec![vec![5.0, 6.0], vec![1.0, 2.0]];
        assert_eq!(boot.first_place(&lower, false), vec![0.0, 1.0]);
    }

    /// A resampler that keeps its index sets gives the bootstrap's own intervals, sizes
    /// interleaved (each size drawn once, from the start of the stream, as the bootstrap
    /// draws it).
    #[test]
    fn a_resampler_gives_the_bootstraps_intervals() {
        let boot = Bootstrap {
            resamples: 400,
            ..Bootstrap::default()
        };
        let mut r = Resampler::new(boot);
        let samples: [&[f64]; 4] = [&[1.0, 4.0, 2.0], &[0.5, 0.25, 8.0, 3.0, 1.0], &[3.0, 1.0, 2.0], &[]];
        for values in samples.iter().chain(samples.iter()) {
            assert_eq!(r.mean(values), boot.mean(values));
        }
        let table = vec![vec![1.0, 0.2, 0.9], vec![0.8, 0.9, 0.1], vec![0.5, 0.5, 0.5]];
        for higher in [true, false] {
            assert_eq!(r.first_place(&table, higher), boot.first_place(&table, higher));
        }
        assert_eq!(r.drawn.len(), 3);
    }
}
