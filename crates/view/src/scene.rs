//! What the view draws: a [`Scene`] of frozen inputs and outputs (the mission depth grid,
//! field slices, plans, executed tracks and observations), as plain arrays with degrees at
//! this I/O edge, plus the local metric frame the renderer draws in.
//!
//! The scene is a copy: the view reads it and never writes back, so nothing the view does
//! reaches an episode, an artifact or a fingerprint.

use crate::ViewError;

/// Largest terrain grid the view accepts, per side (a 4096² grid is the benchmark case).
pub const MAX_TERRAIN_SIDE: usize = 8192;

/// A regular lon/lat grid of nodes, south-west first, row-major with x (east) fastest.
#[derive(Clone, Debug, PartialEq)]
pub struct GridGeometry {
    /// Longitude of the first node, degrees east.
    pub lon0_deg: f64,
    /// Latitude of the first node, degrees north.
    pub lat0_deg: f64,
    /// Node spacing in longitude, degrees.
    pub dlon_deg: f64,
    /// Node spacing in latitude, degrees.
    pub dlat_deg: f64,
    /// Nodes along x (east).
    pub nx: usize,
    /// Nodes along y (north).
    pub ny: usize,
}

impl GridGeometry {
    fn check(&self, what: &'static str, values: usize) -> Result<(), ViewError> {
        let finite = [self.lon0_deg, self.lat0_deg, self.dlon_deg, self.dlat_deg]
            .iter()
            .all(|v| v.is_finite());
        if !finite || self.dlon_deg <= 0.0 || self.dlat_deg <= 0.0 || self.lat0_deg.abs() > 90.0 {
            return Err(ViewError::BadGeometry(what));
        }
        if self.nx < 2 || self.ny < 2 || self.nx > MAX_TERRAIN_SIDE || self.ny > MAX_TERRAIN_SIDE {
            return Err(ViewError::GridSize {
                what,
                nx: self.nx,
                ny: self.ny,
                max: MAX_TERRAIN_SIDE,
            });
        }
        if values != self.nx * self.ny {
            return Err(ViewError::Length {
                what,
                expected: self.nx * self.ny,
                got: values,
            });
        }
        Ok(())
    }
}

/// The seabed: depth positive down in water, negative on land, NaN where unknown.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// Where the nodes are.
    pub grid: GridGeometry,
    /// Seabed depth at each node, metres, positive down.
    pub depth_m: Vec<f32>,
}

/// What a draped or sliced field shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldRole {
    /// The planner-visible sampling value.
    SamplingValue,
    /// The planner-visible prior mean.
    Prior,
    /// The planner-visible prior uncertainty.
    Uncertainty,
    /// The hidden reference: only in a scene made after scoring.
    Reference,
}

/// A science field on its own grid at one time and depth.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldSlice {
    /// Which field this is.
    pub role: FieldRole,
    /// Name and unit for the legend, e.g. "temperature (°C)".
    pub label: String,
    /// Where the nodes are.
    pub grid: GridGeometry,
    /// Depth of the slice, metres.
    pub depth_m: f64,
    /// Time of the slice, seconds since the mission epoch.
    pub t_s: f64,
    /// Values, NaN where undefined (on land).
    pub values: Vec<f32>,
}

/// Current vectors at one time and depth.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CurrentSlice {
    /// Depth of the slice, metres.
    pub depth_m: f64,
    /// Time of the slice, seconds since the mission epoch.
    pub t_s: f64,
    /// (lon_deg, lat_deg, u_mps east, v_mps north) per glyph.
    pub vectors: Vec<[f64; 4]>,
}

/// One point of an executed 4D trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackPoint {
    /// Seconds since the mission epoch.
    pub t_s: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Depth, metres, positive down.
    pub depth_m: f64,
}

/// One observation where it was taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservationPoint {
    /// Where and when.
    pub at: TrackPoint,
    /// Observed value.
    pub value: f64,
}

/// A planned waypoint with its acceptance radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Acceptance radius, metres.
    pub radius_m: f64,
}

/// One glider's run: its plan, executed track, observations, deployment and recovery.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MissionRun {
    /// Legend label, e.g. "direct / glider-1".
    pub label: String,
    /// The plan, in order.
    pub waypoints: Vec<Waypoint>,
    /// The executed, current-advected trajectory, in time order.
    pub track: Vec<TrackPoint>,
    /// Observations along it.
    pub observations: Vec<ObservationPoint>,
    /// Deployment position (lon_deg, lat_deg).
    pub deploy: Option<[f64; 2]>,
    /// Recovery position (lon_deg, lat_deg), when the glider was recovered.
    pub recover: Option<[f64; 2]>,
}

/// Field values along the track against depth: a vertical curtain.
#[derive(Clone, Debug, PartialEq)]
pub struct Curtain {
    /// Legend label.
    pub label: String,
    /// (lon_deg, lat_deg) of each column, in order along the track.
    pub path: Vec<[f64; 2]>,
    /// Depths of the rows, metres, increasing.
    pub depths_m: Vec<f64>,
    /// Values, `path.len() × depths_m.len()`, column-major (one column per path point).
    pub values: Vec<f32>,
}

/// Everything the view draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The seabed.
    pub terrain: Terrain,
    /// A field to drape on the seabed or show as a slice at its depth.
    pub field: Option<FieldSlice>,
    /// Current vectors.
    pub currents: Option<CurrentSlice>,
    /// Runs, drawn together for comparison.
    pub runs: Vec<MissionRun>,
    /// A vertical curtain along a track.
    pub curtain: Option<Curtain>,
    /// What the observations' values are, with unit, for the legend, e.g.
    /// "observed temperature (°C)".
    pub observed_label: String,
}

impl Scene {
    /// A scene of the terrain alone.
    pub fn new(terrain: Terrain) -> Self {
        Scene {
            terrain,
            field: None,
            currents: None,
            runs: Vec::new(),
            curtain: None,
            observed_label: "observed value".into(),
        }
    }

    /// Checks sizes, geometry and coordinates; the renderer only takes checked scenes.
    ///
    /// ```
    /// use glider_view::scene::{GridGeometry, Scene, Terrain};
    /// let grid = GridGeometry { lon0_deg: -88.0, lat0_deg: 28.0, dlon_deg: 0.01, dlat_deg: 0.01, nx: 3, ny: 2 };
    /// let ok = Scene::new(Terrain { grid: grid.clone(), depth_m: vec![100.0; 6] });
    /// assert!(ok.check().is_ok());
    /// let short = Scene::new(Terrain { grid, depth_m: vec![100.0; 5] });
    /// assert!(short.check().unwrap_err().to_string().contains("terrain"));
    /// ```
    pub fn check(&self) -> Result<(), ViewError> {
        self.terrain.grid.check("terrain", self.terrain.depth_m.len())?;
        if self.terrain.depth_m.iter().all(|d| !d.is_finite()) {
            return Err(ViewError::NoFiniteValues("terrain"));
        }
        if let Some(field) = &self.field {
            field.grid.check("field", field.values.len())?;
        }
        let lonlat_ok = |lon: f64, lat: f64| lon.is_finite() && lat.is_finite() && lat.abs() <= 90.0;
        for run in &self.runs {
            let points = run.track.iter().chain(run.observations.iter().map(|o| &o.at));
            if points
                .clone()
                .any(|p| !lonlat_ok(p.lon_deg, p.lat_deg) || !p.depth_m.is_finite() || !p.t_s.is_finite())
            {
                return Err(ViewError::BadCoordinate(format!("run {}", run.label)));
            }
            if run
                .waypoints
                .iter()
                .any(|w| !lonlat_ok(w.lon_deg, w.lat_deg) || !w.radius_m.is_finite())
            {
                return Err(ViewError::BadCoordinate(format!("run {}", run.label)));
            }
        }
        if let Some(c) = &self.currents
            && c.vectors.iter().any(|v| v.iter().any(|x| !x.is_finite()))
        {
            return Err(ViewError::BadCoordinate("current vectors".into()));
        }
        if let Some(c) = &self.curtain
            && c.values.len() != c.path.len() * c.depths_m.len()
        {
            return Err(ViewError::Length {
                what: "curtain",
                expected: c.path.len() * c.depths_m.len(),
                got: c.values.len(),
            });
        }
        Ok(())
    }

    /// The time span of every track, seconds since the epoch: what the time slider spans.
    pub fn time_span_s(&self) -> Option<(f64, f64)> {
        let times = self.runs.iter().flat_map(|r| r.track.iter().map(|p| p.t_s));
        times.fold(None, |acc, t| match acc {
            None => Some((t, t)),
            Some((a, b)) => Some((a.min(t), b.max(t))),
        })
    }
}

/// The local metric frame the renderer draws in: x east and y north in metres from the
/// terrain's centre (equirectangular at the centre latitude), z up in metres (z = −depth).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    /// Centre longitude, degrees.
    pub lon_c_deg: f64,
    /// Centre latitude, degrees.
    pub lat_c_deg: f64,
    /// Metres per degree of longitude at the centre latitude.
    pub m_per_deg_lon: f64,
    /// Metres per degree of latitude.
    pub m_per_deg_lat: f64,
}

/// Metres per degree on the WGS84 mean sphere (R = 6,371,008.8 m): display only.
const M_PER_DEG: f64 = 6_371_008.8 * std::f64::consts::PI / 180.0;

impl LocalFrame {
    /// The frame centred on `grid`.
    pub fn for_grid(grid: &GridGeometry) -> Self {
        let lon_c_deg = grid.lon0_deg + grid.dlon_deg * (grid.nx - 1) as f64 / 2.0;
        let lat_c_deg = grid.lat0_deg + grid.dlat_deg * (grid.ny - 1) as f64 / 2.0;
        LocalFrame {
            lon_c_deg,
            lat_c_deg,
            m_per_deg_lon: M_PER_DEG * lat_c_deg.to_radians().cos(),
            m_per_deg_lat: M_PER_DEG,
        }
    }

    /// (x east, y north) in metres of a lon/lat.
    pub fn to_xy(&self, lon_deg: f64, lat_deg: f64) -> [f64; 2] {
        [
            (lon_deg - self.lon_c_deg) * self.m_per_deg_lon,
            (lat_deg - self.lat_c_deg) * self.m_per_deg_lat,
        ]
    }

    /// The lon/lat (degrees) of (x, y) metres.
    pub fn to_lonlat(&self, x_m: f64, y_m: f64) -> [f64; 2] {
        [
            self.lon_c_deg + x_m / self.m_per_deg_lon,
            self.lat_c_deg + y_m / self.m_per_deg_lat,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(nx: usize, ny: usize) -> GridGeometry {
        GridGeometry {
            lon0_deg: -88.0,
            lat0_deg: 28.0,
            dlon_deg: 0.01,
            dlat_deg: 0.01,
            nx,
            ny,
        }
    }

    #[test]
    fn local_frame_round_trips_and_is_centred() {
        let g = grid(101, 51);
        let f = LocalFrame::for_grid(&g);
        assert_eq!(f.to_xy(-87.5, 28.25), [0.0, 0.0]);
        let [x, y] = f.to_xy(-87.4, 28.3);
        let [lon, lat] = f.to_lonlat(x, y);
        assert!((lon + 87.4).abs() < 1e-12 && (lat - 28.3).abs() < 1e-12);
        // A degree of latitude is about 111.2 km; of longitude, cos(28.25°) of that.
        assert!((f.m_per_deg_lat - 111_195.1).abs() < 1.0);
        assert!((f.m_per_deg_lon / f.m_per_deg_lat - 28.25f64.to_radians().cos()).abs() < 1e-12);
    }

    #[test]
    fn absurd_or_broken_scenes_are_refused_by_name() {
        let huge = Scene::new(Terrain {
            grid: grid(100_000, 2),
            depth_m: vec![],
        });
        assert!(matches!(huge.check(), Err(ViewError::GridSize { .. })));
        let nan = Scene::new(Terrain {
            grid: grid(2, 2),
            depth_m: vec![f32::NAN; 4],
        });
        assert!(matches!(nan.check(), Err(ViewError::NoFiniteValues("terrain"))));
        let mut bad_track = Scene::new(Terrain {
            grid: grid(2, 2),
            depth_m: vec![10.0; 4],
        });
        bad_track.runs.push(MissionRun {
            label: "r1".into(),
            track: vec![TrackPoint {
                t_s: 0.0,
                lon_deg: f64::NAN,
                lat_deg: 28.0,
                depth_m: 0.0,
            }],
            ..MissionRun::default()
        });
        assert_eq!(
            bad_track.check().unwrap_err().to_string(),
            "run r1 has a NaN or out-of-range coordinate"
        );
        let mut g = grid(2, 2);
        g.dlat_deg = -0.1;
        assert!(matches!(
            Scene::new(Terrain {
                grid: g,
                depth_m: vec![1.0; 4]
            })
            .check(),
            Err(ViewError::BadGeometry("terrain"))
        ));
    }
}
