//! Segmentation: each mode builds the regions it promises, planners stay inside the
//! regions they are given, and the score is reported per segment.

use glider_core::foundation::geo::{GeoPoint, LocalFrame};
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::{self, AStar, AStarKind, Direct};
use glider_core::planning::segments::{PartitionMethod, Region, SegmentSpec};

fn with_segments(spec: SegmentSpec) -> Episode {
    let mut pack = glider_tests::csf().pack().clone();
    pack.segments = spec;
    Episode::from_pack(pack).unwrap()
}

fn cell(ep: &Episode, p: GeoPoint) -> usize {
    let seg = ep.segmentation(ep.mission()).unwrap();
    seg.cell_of(p.to_lonlat("p").unwrap()).unwrap()
}

#[test]
fn off_is_one_segment_scoring_like_the_whole_mission() {
    let r = run_planner(&glider_tests::csf(), &Direct, 1, RunOptions::default()).unwrap();
    assert_eq!(r.segments.len(), 1);
    let s = &r.segments[0];
    assert_eq!(s.lattice_points, r.metrics.science.lattice_points);
    assert_eq!(s.skill, r.metrics.science.skill);
    assert_eq!(s.accepted_observations, r.metrics.dive.accepted_observations);
    assert!((s.track_km - r.metrics.operational.executed_distance_km).abs() < 0.1);
}

#[test]
fn a_corridor_keeps_an_astar_route_inside_it() {
    let base = glider_tests::csf();
    let g = &base.mission().fleet[0];
    let ep = with_segments(SegmentSpec::Corridor {
        line: vec![g.deployment, g.recovery],
        half_width_m: 2500.0,
    });
    let r = run_planner(&ep, &AStar(AStarKind::Bathymetry), 1, RunOptions::default()).unwrap();
    let frame = LocalFrame::new(g.deployment.to_lonlat("d").unwrap());
    let (rx, ry) = frame.to_local(g.recovery.to_lonlat("r").unwrap());
    let len = (rx * rx + ry * ry).sqrt();
    for w in &r.plan.plans[0].waypoints {
        let (x, y) = frame.to_local(w.point().to_lonlat("w").unwrap());
        let off_track = (x * ry - y * rx).abs() / len;
        assert!(
            off_track <= 2500.0 + 800.0,
            "waypoint {off_track:.0} m off the corridor line"
        );
    }
    // Unconstrained, bathymetry A* bends well outside that corridor.
    let free = run_planner(&base, &AStar(AStarKind::Bathymetry), 1, RunOptions::default()).unwrap();
    let widest = free.plan.plans[0]
        .waypoints
        .iter()
        .map(|w| {
            let (x, y) = frame.to_local(w.point().to_lonlat("w").unwrap());
            (x * ry - y * rx).abs() / len
        })
        .fold(0.0, f64::max);
    assert!(widest > 3300.0, "{widest}");
    assert_eq!(r.segments[0].name, "corridor");
    assert!(r.segments[0].track_km > 0.9 * r.metrics.operational.executed_distance_km);
}

#[test]
fn every_route_visits_the_targets() {
    let target = Region {
        name: "mooring".into(),
        polygon: vec![
            GeoPoint::new(-87.58, 29.70),
            GeoPoint::new(-87.52, 29.70),
            GeoPoint::new(-87.52, 29.76),
            GeoPoint::new(-87.58, 29.76),
        ],
    };
    let ep = with_segments(SegmentSpec::Targets { regions: vec![target] });
    for id in ["direct", "science-astar"] {
        let r = run_planner(&ep, planners::by_id(id).unwrap().as_ref(), 1, RunOptions::default()).unwrap();
        let wps = &r.plan.plans[0].waypoints;
        assert!(
            wps.iter()
                .any(|w| (w.lon_deg + 87.55).abs() < 0.011 && (w.lat_deg - 29.73).abs() < 0.011),
            "{id}: {wps:?}"
        );
        let t = r.segments.iter().find(|s| s.name == "mooring").unwrap();
        assert!(t.track_km > 0.0 && t.accepted_observations > 0, "{id}: {t:?}");
        assert!(r.metrics.operational.completed && r.metrics.operational.recovered);
    }
}

#[test]
fn the_reachable_region_holds_the_route_and_excludes_the_far_corner() {
    let ep = with_segments(SegmentSpec::Reachable {});
    let seg = ep.segmentation(ep.mission()).unwrap();
    let mask = seg.allowed(0).unwrap();
    let g = &ep.mission().fleet[0];
    let mid = GeoPoint::new(
        0.5 * (g.deployment.lon_deg + g.recovery.lon_deg),
        0.5 * (g.deployment.lat_deg + g.recovery.lat_deg),
    );
    for p in [g.deployment, g.recovery, mid] {
        assert!(mask[cell(&ep, p)], "{p:?} should be reachable");
    }
    // The south-west corner is ~80 km from the recovery point the wrong way: no time for it.
    assert!(!mask[cell(&ep, GeoPoint::new(-88.04, 29.11))]);
    // A shorter horizon shrinks the region.
    let mut short = ep.mission().clone();
    short.clock.horizon_s = 50.0 * 3600.0;
    let smaller = ep.segmentation(&short).unwrap();
    let count = |m: &[bool]| m.iter().filter(|&&x| x).count();
    assert!(count(smaller.allowed(0).unwrap()) < count(mask));
    let r = run_planner(&ep, &AStar(AStarKind::Science), 1, RunOptions::default()).unwrap();
    assert!(r.metrics.operational.recovered);
}

#[test]
fn a_voronoi_partition_gives_each_glider_its_own_region() {
    let mut pack = glider_tests::csf().pack().clone();
    let mut second = pack.mission.fleet[0].clone();
    second.id = "g2".into();
    second.deployment = GeoPoint::new(-87.05, 29.95);
    second.recovery = GeoPoint::new(-87.35, 29.30);
    pack.mission.fleet[0].deployment = GeoPoint::new(-87.45, 29.93);
    pack.mission.fleet[0].recovery = GeoPoint::new(-87.75, 29.40);
    pack.mission.fleet.push(second);
    pack.segments = SegmentSpec::Partition {
        method: PartitionMethod::Voronoi,
    };
    let ep = Episode::from_pack(pack).unwrap();
    let seg = ep.segmentation(ep.mission()).unwrap();
    let (a, b) = (seg.allowed(0).unwrap(), seg.allowed(1).unwrap());
    assert!(
        a.iter().zip(b).all(|(x, y)| x != y),
        "regions must be disjoint and cover the grid"
    );
    let r = run_planner(&ep, &AStar(AStarKind::Science), 1, RunOptions::default()).unwrap();
    for (k, plan) in r.plan.plans.iter().enumerate() {
        let mask = seg.allowed(k).unwrap();
        for w in &plan.waypoints[1..plan.waypoints.len() - 1] {
            assert!(mask[cell(&ep, w.point())], "glider {k} left its region at {w:?}");
        }
    }
    assert_eq!(r.segments.len(), 2);
    assert!(r.segments.iter().all(|s| s.accepted_observations > 0));
}

#[test]
fn sectors_tile_the_grid() {
    let ep = with_segments(SegmentSpec::Sectors {
        center: GeoPoint::new(-87.5, 29.8),
        count: 4,
        assign: vec![],
    });
    let seg = ep.segmentation(ep.mission()).unwrap();
    assert_eq!(seg.segments.len(), 4);
    let n = seg.segments[0].mask.len();
    for c in 0..n {
        assert_eq!(seg.segments.iter().filter(|s| s.mask[c]).count(), 1);
    }
    let bad = SegmentSpec::Sectors {
        center: GeoPoint::new(-87.5, 29.8),
        count: 4,
        assign: vec![7],
    };
    let mut pack = glider_tests::csf().pack().clone();
    pack.segments = bad;
    assert!(Episode::from_pack(pack).unwrap_err().to_string().contains("sectors"));
}
