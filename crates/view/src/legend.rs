//! The legend: what every colour in the frame means, with numbers a student can read.
//!
//! One [`ColourBar`] per colour-coded layer that shows (the seabed or the field draped on
//! it, a curtain, the track when it is coloured by depth or time, the observations), each
//! with a title that carries the unit and "nice" tick values (1, 2 or 5 × 10ⁿ, from
//! [`nice_ticks`]); a [`RunKey`] per run (the colour of its plan, and of its track when the
//! track is coloured by run); and the scale bar. The ranges here are the ones
//! [`crate::geometry`] and the shaders colour with, so the key cannot disagree with the
//! picture. The page draws these as HTML beside the canvas; natively the renderer draws
//! the ramps, their tick marks and the scale bar into the frame (`ViewSettings::frame_legend`).

use crate::camera::{Camera, FOV_Y_RAD};
use crate::colormap::Colormap;
use crate::geometry::{RUN_COLOURS, observation_range, track_depth_range, value_range};
use crate::scene::Scene;
use crate::settings::{FieldMode, TrackColour, ViewSettings};

/// The most ticks a bar carries: six short labels fit under a 180-pixel bar.
pub const MAX_TICKS: usize = 6;
/// A bar's length in label characters (180 px at about 7 px a digit): longer labels
/// ("-1000") get fewer ticks, so neighbours never run into each other.
pub const BAR_CHARS: f64 = 26.0;

/// A scale bar: a round length and its size on screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaleBar {
    /// Length it stands for, metres (1, 2 or 5 × 10ⁿ).
    pub metres: f64,
    /// Its length on screen, pixels.
    pub pixels: f32,
}

/// The largest round length that fits in a quarter of the width at the target's distance.
///
/// ```
/// use glider_view::{camera::Camera, legend::scale_bar};
/// let cam = Camera::framing(glam::Vec3::ZERO, [50_000.0, 50_000.0]);
/// let bar = scale_bar(&cam, 800, 600);
/// let lead = bar.metres / 10f64.powi(bar.metres.log10().floor() as i32);
/// assert!([1.0, 2.0, 5.0].iter().any(|m| (lead - m).abs() < 1e-9));
/// assert!(bar.pixels > 800.0 / 10.0 && bar.pixels <= 800.0 / 4.0);
/// ```
pub fn scale_bar(camera: &Camera, width: u32, height: u32) -> ScaleBar {
    let px_per_m = height as f64 / (2.0 * (FOV_Y_RAD as f64 / 2.0).tan()) / camera.distance_m.max(1.0) as f64;
    let max_m = width as f64 / 4.0 / px_per_m;
    let metres = nice_floor(max_m);
    ScaleBar {
        metres,
        pixels: (metres * px_per_m) as f32,
    }
}

/// The largest 1, 2 or 5 × 10ⁿ not above `x` (> 0).
fn nice_floor(x: f64) -> f64 {
    let decade = 10f64.powf(x.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * decade)
        .find(|m| *m <= x)
        .unwrap_or(decade)
}

/// How many multiples of `step` lie in `lo..=hi` (a hair of rounding allowed at the ends).
fn count(lo: f64, hi: f64, step: f64) -> i64 {
    (hi / step + 1e-9).floor() as i64 - (lo / step - 1e-9).ceil() as i64 + 1
}

/// The tick step for `lo..hi` (lo < hi): the smallest 1, 2 or 5 × 10ⁿ that leaves at most
/// `max_ticks` ticks (at least 2), so the ticks are as dense as the bar allows.
pub fn nice_step(lo: f64, hi: f64, max_ticks: usize) -> f64 {
    let max = max_ticks.max(2) as i64;
    let decade = 10f64.powf(((hi - lo) / (max - 1) as f64).log10().floor());
    [1.0, 2.0, 5.0, 10.0, 20.0]
        .iter()
        .map(|m| m * decade)
        .find(|step| count(lo, hi, *step) <= max)
        .unwrap_or(20.0 * decade)
}

/// Tick values for a bar from `lo` to `hi` (either order): every multiple of
/// [`nice_step`] between them, ascending, rounded to the step's decimals (0.2 + 0.1 shows
/// as 0.3). Equal ends give that one value; a NaN or infinite end gives none.
///
/// ```
/// use glider_view::legend::nice_ticks;
/// assert_eq!(nice_ticks(0.0, 2072.0, 6), vec![0.0, 500.0, 1000.0, 1500.0, 2000.0]);
/// assert_eq!(nice_ticks(0.0, 100.3, 6), vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]);
/// ```
pub fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        return vec![lo];
    }
    let step = nice_step(lo, hi, max_ticks);
    let scale = 10f64.powi(decimals(step) as i32);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    // `+ 0.0` turns a rounded −0 into 0.
    (first..=last)
        .map(|k| (k as f64 * step * scale).round() / scale + 0.0)
        .collect()
}

/// Decimals a tick label of step `step` needs (0 for steps of 1 and up).
fn decimals(step: f64) -> usize {
    (-step.log10().floor()).max(0.0) as usize
}

/// The labels of `ticks`, all with the decimals their step needs.
///
/// ```
/// use glider_view::legend::{nice_ticks, tick_labels};
/// assert_eq!(tick_labels(&nice_ticks(0.0, 1.0, 6)), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
/// ```
pub fn tick_labels(ticks: &[f64]) -> Vec<String> {
    let step = ticks.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    let d = if step.is_finite() { decimals(step) } else { 0 };
    ticks.iter().map(|v| format!("{v:.d$}")).collect()
}

/// Whether each pair of neighbouring labels fits between their ticks with a character to
/// spare, on a bar [`BAR_CHARS`] long spanning `span`.
fn labels_fit(ticks: &[f64], span: f64) -> bool {
    let labels = tick_labels(ticks);
    ticks.windows(2).zip(labels.windows(2)).all(|(t, l)| {
        let room = BAR_CHARS * (t[1] - t[0]) / span;
        (l[0].len() + l[1].len()) as f64 / 2.0 + 1.0 <= room
    })
}

/// One colour bar: a table from `lo` (left end) to `hi` (right end) and its ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct ColourBar {
    /// Which layer it colours: "seabed", "field", "curtain", "track" or "observations".
    pub layer: &'static str,
    /// What the colours mean, with the unit: "seabed depth (m)".
    pub title: String,
    /// The table.
    pub colormap: Colormap,
    /// Value at the left end.
    pub lo: f64,
    /// Value at the right end.
    pub hi: f64,
    /// Tick values, ascending, between `lo` and `hi`.
    pub ticks: Vec<f64>,
    /// Tick labels, as many as ticks.
    pub labels: Vec<String>,
}

impl ColourBar {
    /// A bar of `layer` over `lo..hi` with its nice ticks: as many as [`MAX_TICKS`], fewer
    /// when their labels would not fit between them.
    pub fn new(layer: &'static str, title: impl Into<String>, colormap: Colormap, lo: f64, hi: f64) -> Self {
        let mut max = MAX_TICKS;
        let ticks = loop {
            let ticks = nice_ticks(lo, hi, max);
            if ticks.len() <= 2 || labels_fit(&ticks, (hi - lo).abs()) {
                break ticks;
            }
            max = ticks.len() - 1;
        };
        ColourBar {
            layer,
            title: title.into(),
            colormap,
            lo,
            hi,
            labels: tick_labels(&ticks),
            ticks,
        }
    }

    /// Where `value` sits along the bar, 0 (left) to 1 (right).
    pub fn fraction(&self, value: f64) -> f64 {
        if self.hi == self.lo {
            0.5
        } else {
            ((value - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
        }
    }

    /// `n` colours evenly along the bar, left to right (a CSS gradient's stops).
    pub fn stops(&self, n: usize) -> Vec<[u8; 3]> {
        let n = n.max(2);
        (0..n).map(|k| self.colormap.at(k as f32 / (n - 1) as f32)).collect()
    }
}

/// One run in the legend: its label and the colour of its plan (and of its track when the
/// track is coloured by run).
#[derive(Clone, Debug, PartialEq)]
pub struct RunKey {
    /// The run's label.
    pub label: String,
    /// 8-bit RGB.
    pub colour: [u8; 3],
}

/// What the frame's colours mean.
#[derive(Clone, Debug, PartialEq)]
pub struct Legend {
    /// The colour bars, top to bottom: seabed or field, curtain, track, observations.
    pub bars: Vec<ColourBar>,
    /// One entry per run.
    pub runs: Vec<RunKey>,
    /// What colours the tracks.
    pub track_colour: TrackColour,
    /// Whether land shows in its flat colour (beige: the `deep` table has no land).
    pub land: bool,
    /// The scale bar.
    pub scale: ScaleBar,
}

/// The terrain's extremes and the field's range: what the terrain shader colours with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ranges {
    /// Deepest seabed, metres (≥ 1).
    pub max_depth_m: f32,
    /// Highest land, metres (0 without land).
    pub max_land_m: f32,
    /// The field's finite value range.
    pub field: Option<(f32, f32)>,
}

/// The run colour of run `k`, 8-bit.
pub fn run_colour(k: usize) -> [u8; 3] {
    RUN_COLOURS[k % RUN_COLOURS.len()].map(|c| (c * 255.0).round() as u8)
}

/// The colour bars of `scene` as `settings` show it.
pub fn colour_bars(scene: &Scene, settings: &ViewSettings, r: &Ranges) -> Vec<ColourBar> {
    let mut bars = Vec::new();
    let field = scene
        .field
        .as_ref()
        .zip(r.field)
        .filter(|_| settings.field_mode != FieldMode::Off);
    // The seabed shows its own colours unless a field is draped over it.
    if settings.field_mode != FieldMode::Drape || field.is_none() {
        bars.push(if settings.terrain_colormap == Colormap::Topo {
            // topo: the table's middle is sea level, the deepest seabed or highest land its ends.
            let span = r.max_depth_m.max(r.max_land_m) as f64;
            ColourBar::new("seabed", "seabed height (m)", Colormap::Topo, -span, span)
        } else {
            ColourBar::new(
                "seabed",
                "seabed depth (m)",
                settings.terrain_colormap,
                0.0,
                r.max_depth_m as f64,
            )
        });
    }
    if let Some((f, (lo, hi))) = field {
        bars.push(ColourBar::new(
            "field",
            f.label.clone(),
            settings.field_colormap,
            lo as f64,
            hi as f64,
        ));
    }
    if let Some(c) = scene.curtain.as_ref().filter(|_| settings.show_curtain)
        && let Some((lo, hi)) = value_range(c.values.iter().copied())
    {
        bars.push(ColourBar::new(
            "curtain",
            c.label.clone(),
            settings.field_colormap,
            lo as f64,
            hi as f64,
        ));
    }
    if scene.runs.iter().any(|run| run.track.len() >= 2) {
        match settings.track_colour {
            TrackColour::Depth => {
                let (lo, hi) = track_depth_range(scene);
                bars.push(ColourBar::new(
                    "track",
                    "glider depth (m)",
                    crate::geometry::TRACK_DEPTH_MAP,
                    lo,
                    hi,
                ));
            }
            TrackColour::Time => {
                let (lo, hi) = scene.time_span_s().unwrap_or((0.0, 1.0));
                bars.push(ColourBar::new(
                    "track",
                    "mission time (h)",
                    Colormap::Thermal,
                    lo / 3600.0,
                    hi / 3600.0,
                ));
            }
            TrackColour::Run => {}
        }
    }
    if settings.show_observations
        && let Some((lo, hi)) = observation_range(scene)
    {
        bars.push(ColourBar::new(
            "observations",
            scene.observed_label.clone(),
            Colormap::Thermal,
            lo,
            hi,
        ));
    }
    bars
}

/// The whole legend: bars, runs and the scale bar.
pub fn legend(scene: &Scene, settings: &ViewSettings, r: &Ranges, scale: ScaleBar) -> Legend {
    Legend {
        bars: colour_bars(scene, settings, r),
        runs: scene
            .runs
            .iter()
            .enumerate()
            .map(|(k, run)| RunKey {
                label: run.label.clone(),
                colour: run_colour(k),
            })
            .collect(),
        track_colour: settings.track_colour,
        land: r.max_land_m > 0.0 && settings.terrain_colormap != Colormap::Topo,
        scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `v` is m × 10ⁿ with m in {1, 2, 5}.
    fn is_nice(v: f64) -> bool {
        let lead = v / 10f64.powf(v.log10().floor());
        [1.0, 2.0, 5.0, 10.0].iter().any(|m| (lead - m).abs() < 1e-6)
    }

    #[test]
    fn ticks_are_nice_multiples_inside_the_range_and_as_dense_as_allowed() {
        let cases = [
            (0.0, 2072.0),
            (0.0, 100.3),
            (0.0, 1.0),
            (24.31, 27.93),
            (-2100.0, 2100.0),
            (0.0, 60.0),
            (0.013, 0.0171),
            (3.0, 1.0e6),
            (-0.5, -0.2),
        ];
        for (lo, hi) in cases {
            let ticks = nice_ticks(lo, hi, MAX_TICKS);
            assert!(ticks.len() >= 2 && ticks.len() <= MAX_TICKS, "{lo}..{hi}: {ticks:?}");
            assert!(
                ticks.iter().all(|t| *t >= lo - 1e-9 && *t <= hi + 1e-9),
                "{lo}..{hi}: {ticks:?}"
            );
            let step = ticks[1] - ticks[0];
            assert!(is_nice(step), "{lo}..{hi}: step {step}");
            assert!(ticks.windows(2).all(|w| (w[1] - w[0] - step).abs() < step * 1e-6));
            assert!(
                ticks.iter().all(|t| (t / step - (t / step).round()).abs() < 1e-6),
                "multiples of the step"
            );
            // The next finer nice step (5 → 2, 2 → 1, 1 → 0.5) would have given too many ticks.
            let finer = if (step / 10f64.powf(step.log10().floor()) - 5.0).abs() < 1e-6 {
                step / 2.5
            } else {
                step / 2.0
            };
            assert!(
                (hi - lo) / finer > (MAX_TICKS - 1) as f64,
                "{lo}..{hi}: {step} is not the densest"
            );
        }
    }

    #[test]
    fn ticks_of_edge_cases() {
        assert_eq!(nice_ticks(2072.0, 0.0, 6), nice_ticks(0.0, 2072.0, 6), "either order");
        assert_eq!(nice_ticks(5.0, 5.0, 6), vec![5.0]);
        assert!(nice_ticks(f64::NAN, 1.0, 6).is_empty());
        assert!(nice_ticks(0.0, f64::INFINITY, 6).is_empty());
        assert_eq!(nice_ticks(0.1, 0.35, 6), vec![0.1, 0.15, 0.2, 0.25, 0.3, 0.35]);
        assert_eq!(tick_labels(&nice_ticks(0.1, 0.35, 6))[1], "0.15");
        assert_eq!(
            tick_labels(&nice_ticks(-2100.0, 2100.0, 6)),
            ["-2000", "-1000", "0", "1000", "2000"]
        );
        assert_eq!(tick_labels(&[7.0]), ["7"]);
        assert_eq!(nice_ticks(-1.0, 1.0, 6), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert!(
            nice_ticks(-1.0, 1.0, 6)
                .iter()
                .all(|v| !(v.is_sign_negative() && *v == 0.0)),
            "no −0"
        );
    }

    #[test]
    fn a_bar_places_its_ticks_and_colours_along_itself() {
        let bar = ColourBar::new("seabed", "seabed depth (m)", Colormap::Deep, 0.0, 2000.0);
        assert_eq!(bar.labels, ["0", "500", "1000", "1500", "2000"]);
        assert_eq!(bar.fraction(500.0), 0.25);
        let stops = bar.stops(5);
        assert_eq!((stops[0], stops[4]), (Colormap::Deep.at(0.0), Colormap::Deep.at(1.0)));
        let reversed = ColourBar::new("seabed", "height", Colormap::Topo, 100.0, -100.0);
        assert_eq!(reversed.fraction(100.0), 0.0);
        // Five-character labels get fewer ticks than would crowd them.
        let topo = ColourBar::new("seabed", "seabed height (m)", Colormap::Topo, -1300.0, 1300.0);
        assert_eq!(topo.labels, ["-1000", "0", "1000"]);
        let glider = ColourBar::new("track", "glider depth (m)", Colormap::Deep, 0.0, 100.3);
        assert_eq!(glider.labels, ["0", "20", "40", "60", "80", "100"]);
    }

    #[test]
    fn scale_bars_are_round() {
        assert_eq!(nice_floor(7300.0), 5000.0);
        assert_eq!(nice_floor(1999.0), 1000.0);
        assert_eq!(nice_floor(20.0), 20.0);
    }
}
