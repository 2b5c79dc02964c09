//! Current-aware routing against Zermelo's time-optimal solution in a linear shear
//! u(y) = k·y, v = 0 (y north, metres, in the local frame at the origin).
//!
//! For a vehicle of speed V, Zermelo's heading law in this flow is tan θ(t) = tan θ₀ − k·t
//! (θ from east), which integrates in closed form with s = tan θ, from (0, y₀):
//!   y(t) = y₀ − (V/k)(√(1+s²) − √(1+s₀²)),
//!   x(t) = −(V/k)(asinh s − asinh s₀) + k·y₀·t + (V/k)[G(s) − G(s₀) − √(1+s₀²)(s − s₀)],
//!   G(σ) = (σ√(1+σ²) + asinh σ)/2,
//! and the optimal time T solves x(T) = X, y(T) = Y for (s₀, T).

use glider_core::foundation::geo::{GeoPoint, LocalFrame};
use glider_core::planning::planners::{AStar, AStarKind, Planner};
use glider_core::vehicle::engine::EventKind;
use glider_core::vehicle::mission::DivePolicy;
use glider_core::world::currents::AnalyticCurrent;
use glider_tests::{Synthetic, mission};

const C: GeoPoint = GeoPoint::new(-88.0, 29.0);

fn g(s: f64) -> f64 {
    0.5 * (s * (1.0 + s * s).sqrt() + s.asinh())
}

/// Position after time `t` from (0, y₀) with initial s₀ = tan θ₀.
fn zermelo(v: f64, k: f64, y0: f64, s0: f64, t: f64) -> (f64, f64) {
    let s = s0 - k * t;
    let r0 = (1.0 + s0 * s0).sqrt();
    let y = y0 - (v / k) * ((1.0 + s * s).sqrt() - r0);
    let x = -(v / k) * (s.asinh() - s0.asinh()) + k * y0 * t + (v / k) * (g(s) - g(s0) - r0 * (s - s0));
    (x, y)
}

/// Newton on (s₀, T) from (0, y₀) to the target (X, Y), started from a northward heading
/// (the family of solutions that climbs into the helping current).
fn optimal_time(v: f64, k: f64, y0: f64, target: (f64, f64)) -> (f64, f64) {
    let (mut s0, mut t) = (1.0, (target.0.hypot(target.1 - y0)) / v);
    for _ in 0..100 {
        let f = |s0: f64, t: f64| {
            let (x, y) = zermelo(v, k, y0, s0, t);
            (x - target.0, y - target.1)
        };
        let (fx, fy) = f(s0, t);
        if fx.hypot(fy) < 1e-9 {
            break;
        }
        let (hs, ht) = (1e-7, 1e-3);
        let (ax, ay) = f(s0 + hs, t);
        let (bx, by) = f(s0, t + ht);
        let j = [[(ax - fx) / hs, (bx - fx) / ht], [(ay - fy) / hs, (by - fy) / ht]];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        s0 -= (j[1][1] * fx - j[0][1] * fy) / det;
        t -= (-j[1][0] * fx + j[0][0] * fy) / det;
    }
    (s0, t)
}

#[test]
fn closed_form_matches_integrating_the_heading_law() {
    let (v, k) = (0.42, 1e-5);
    let (y0, target) = (-15_000.0, (60_000.0, -15_000.0));
    let (s0, t_opt) = optimal_time(v, k, y0, target);
    // RK4 on dx/dt = V cos θ + k y, dy/dt = V sin θ with tan θ = s₀ − k t.
    let (mut x, mut y, dt) = (0.0f64, y0, 1.0);
    let rate = |t: f64, y: f64| {
        let th = (s0 - k * t).atan();
        (v * th.cos() + k * y, v * th.sin())
    };
    let steps = (t_opt / dt) as usize;
    for n in 0..steps {
        let t = n as f64 * dt;
        let (a, b) = rate(t, y);
        let (c, d) = rate(t + dt / 2.0, y + dt / 2.0 * b);
        let (e, f) = rate(t + dt / 2.0, y + dt / 2.0 * d);
        let (gx, gy) = rate(t + dt, y + dt * f);
        x += dt / 6.0 * (a + 2.0 * c + 2.0 * e + gx);
        y += dt / 6.0 * (b + 2.0 * d + 2.0 * f + gy);
    }
    let rest = t_opt - steps as f64 * dt;
    let (a, b) = rate(steps as f64 * dt, y);
    x += rest * a;
    y += rest * b;
    assert!((x - target.0).abs() < 1.0 && (y - target.1).abs() < 1.0, "({x}, {y})");
    // The optimal path beats the straight line against the current (60 km at V − 0.15).
    assert!(t_opt < 60_000.0 / (v - 0.15));
}

#[test]
fn current_aware_route_against_the_zermelo_optimum() {
    // East along y = -15 km against u = -0.15 m/s; north of y = 0 the shear helps.
    let (v, k) = (0.42, 1e-5);
    let field = AnalyticCurrent::LinearShear {
        center: C,
        u0_mps: 0.0,
        du_dy_per_s: k,
    };
    let w = Synthetic::new(C, 0.01, |_, _| 2000.0, field);
    let frame = LocalFrame::new(C.to_lonlat("c").unwrap());
    let start = frame.from_local(0.0, -15_000.0).to_geo();
    let end = frame.from_local(60_000.0, -15_000.0).to_geo();
    let mut m = mission(start, end, 80.0 * 3600.0, 10.0);
    // Always gliding at V: no surfacing, so the comparison is with a vehicle of speed V.
    m.fleet[0].dive = DivePolicy {
        name: "always submerged".into(),
        target_depth_m: 100.0,
        min_altitude_m: 10.0,
        surface_interval_s: 1e9,
        surface_duration_s: 0.0,
        dive_rate_mps: 0.15,
        climb_rate_mps: 0.15,
    };
    m.waypoints.acceptance_radius_m = 100.0;
    let (_, t_opt) = optimal_time(v, k, -15_000.0, (60_000.0, -15_000.0));

    let episode = w.episode(m.clone());
    let segments = episode.segmentation(&m).unwrap();
    let view = episode.planner_view(&m, &segments);
    let arrival = |plan: &glider_core::vehicle::plan::Plan| {
        let run = w.run(&m, plan);
        let last = plan.waypoints.len() - 1;
        run.events
            .iter()
            .find(|e| e.kind == EventKind::WaypointReached { index: last })
            .map(|e| e.t_s)
            .expect("arrives")
    };
    let straight = glider_tests::plan(&[
        (start.lon_deg, start.lat_deg, 100.0, 0.0),
        (end.lon_deg, end.lat_deg, 100.0, 0.0),
    ]);
    let t_straight = arrival(&straight);
    let t_current = arrival(&AStar(AStarKind::Current).plan(&view, &m.fleet[0], 1).unwrap());
    let t_fastest = arrival(&AStar(AStarKind::Time).plan(&view, &m.fleet[0], 1).unwrap());
    let gap = |t: f64| 100.0 * (t / t_opt - 1.0);
    println!(
        "Zermelo optimum {:.2} h; fastest A* {:.2} h ({:+.1} %); current A* {:.2} h ({:+.1} %); straight line {:.2} h ({:+.1} %)",
        t_opt / 3600.0,
        t_fastest / 3600.0,
        gap(t_fastest),
        t_current / 3600.0,
        gap(t_current),
        t_straight / 3600.0,
        gap(t_straight),
    );
    for t in [t_fastest, t_current, t_straight] {
        // Nothing beats the optimum (beyond the acceptance radius and the frame's 0.1 %).
        assert!(t > t_opt * 0.99 - 100.0 / v, "faster than optimal: {t} < {t_opt}");
    }
    // Penalising adverse current helps; costing time helps more, within 10 % of optimal.
    assert!(t_current < t_straight && t_fastest < t_current);
    assert!(gap(t_fastest) < 10.0, "fastest A* gap {:.1} %", gap(t_fastest));
}
