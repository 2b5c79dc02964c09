//! Passive drifters against the closed forms of Parcels' analytic test flows (the moving
//! eddy and the decaying moving eddy, Fabbroni 2009), with the tolerance Parcels' own
//! tests demand of RK4: relative error ≤ 1e-5.

use glider_core::foundation::geo::{GeoPoint, LonLat, inverse};
use glider_core::vehicle::engine::{
    DrifterStatus, Drifters, FnFlow, Geographic, Planar, Scheme, advect, geographic_velocity,
};
use glider_core::world::currents::{AnalyticCurrent, CurrentField, CurrentModel, CurrentSpec};

const F: f64 = 1e-4;
const U0: f64 = 0.3;
const UG: f64 = 0.04;
const GAMMA: f64 = 1.0 / (2.89 * 86_400.0);
const GAMMA_G: f64 = 1.0 / (28.9 * 86_400.0);

fn model(field: AnalyticCurrent) -> CurrentModel {
    CurrentModel::new(CurrentSpec::Analytic { field }).unwrap()
}

/// Both flows are spatially uniform, so the planar closure samples the model anywhere.
fn planar(m: &CurrentModel) -> FnFlow<impl Fn(f64, f64, f64, f64) -> Option<[f64; 2]> + '_> {
    let anywhere = LonLat::new(0.0, 0.0);
    FnFlow(move |_, _, z, t| m.velocity(anywhere, z, t).ok())
}

fn moving_truth(x0: f64, y0: f64, t: f64) -> (f64, f64) {
    (
        x0 + UG * t + (U0 - UG) / F * (F * t).sin(),
        y0 - (U0 - UG) / F * (1.0 - (F * t).cos()),
    )
}

fn decaying_truth(x0: f64, y0: f64, t: f64) -> (f64, f64) {
    let k = F / (F * F + GAMMA * GAMMA);
    let e = (-GAMMA * t).exp();
    let x = x0
        + UG / GAMMA_G * (1.0 - (-GAMMA_G * t).exp())
        + (U0 - UG) * k * (GAMMA / F + e * ((F * t).sin() - GAMMA / F * (F * t).cos()));
    let y = y0 - (U0 - UG) * k * (1.0 - e * ((F * t).cos() + GAMMA / F * (F * t).sin()));
    (x, y)
}

fn relative_error(got: (f64, f64), want: (f64, f64)) -> f64 {
    ((got.0 - want.0).abs() / want.0.abs()).max((got.1 - want.1).abs() / want.1.abs())
}

#[test]
fn rk4_reproduces_the_moving_eddy() {
    let m = model(AnalyticCurrent::MovingEddy {
        u0_mps: U0,
        ug_mps: UG,
        f_per_s: F,
    });
    let starts = [(10_000.0, 10_000.0), (5_000.0, 30_000.0), (20_000.0, 20_000.0)];
    let mut d = Drifters::new(
        starts.iter().map(|s| s.0).collect(),
        starts.iter().map(|s| s.1).collect(),
        0.0,
    );
    // 24 h in 5-minute steps, the benchmark workload.
    advect(&Planar, &planar(&m), &mut d, 0.0, 300.0, 288, Scheme::Rk4);
    for (k, &(x0, y0)) in starts.iter().enumerate() {
        let err = relative_error((d.x[k], d.y[k]), moving_truth(x0, y0, 86_400.0));
        assert!(err <= 1e-5, "drifter {k}: relative error {err:e}");
        assert_eq!(d.status[k], DrifterStatus::Active);
    }
}

#[test]
fn rk4_reproduces_the_decaying_moving_eddy() {
    let m = model(AnalyticCurrent::DecayingMovingEddy {
        u0_mps: U0,
        ug_mps: UG,
        f_per_s: F,
        gamma_per_s: GAMMA,
        gamma_g_per_s: GAMMA_G,
    });
    let mut d = Drifters::new(vec![10_000.0], vec![10_000.0], 0.0);
    advect(&Planar, &planar(&m), &mut d, 0.0, 300.0, 288, Scheme::Rk4);
    let err = relative_error((d.x[0], d.y[0]), decaying_truth(10_000.0, 10_000.0, 86_400.0));
    assert!(err <= 1e-5, "relative error {err:e}");
}

#[test]
fn euler_is_first_order_and_rk4_fourth_order() {
    let m = model(AnalyticCurrent::MovingEddy {
        u0_mps: U0,
        ug_mps: UG,
        f_per_s: F,
    });
    let error = |scheme, dt: f64| {
        let mut d = Drifters::new(vec![10_000.0], vec![10_000.0], 0.0);
        advect(&Planar, &planar(&m), &mut d, 0.0, dt, (43_200.0 / dt) as usize, scheme);
        let (x, y) = moving_truth(10_000.0, 10_000.0, 43_200.0);
        ((d.x[0] - x).powi(2) + (d.y[0] - y).powi(2)).sqrt()
    };
    // Halving the step divides the error by about 2 for Euler and 16 for RK4.
    let euler = error(Scheme::Euler, 600.0) / error(Scheme::Euler, 300.0);
    let rk4 = error(Scheme::Rk4, 1200.0) / error(Scheme::Rk4, 600.0);
    assert!((euler - 2.0).abs() < 0.1, "Euler ratio {euler}");
    assert!((rk4 - 16.0).abs() < 1.0, "RK4 ratio {rk4}");
}

#[test]
fn geographic_drifters_follow_the_uniform_current_on_the_ellipsoid() {
    let m = model(AnalyticCurrent::Uniform {
        u_mps: 0.1,
        v_mps: 0.05,
    });
    let p = GeoPoint::new(-88.0, 29.0).to_lonlat("p").unwrap();
    let mut d = Drifters::new(vec![p.lon_rad; 3], vec![p.lat_rad; 3], 0.0);
    advect(
        &Geographic,
        &geographic_velocity(&m),
        &mut d,
        0.0,
        60.0,
        60,
        Scheme::Rk4,
    );
    let end = LonLat::new(d.x[0], d.y[0]);
    let s = inverse(p, end).unwrap().distance_m;
    assert!((s - (360.0f64 * 360.0 + 180.0 * 180.0).sqrt()).abs() < 1e-6, "{s}");
}
