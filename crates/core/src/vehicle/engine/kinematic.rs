//! The kinematic step loop for one glider: steering, the sawtooth dive controller with
//! look-ahead clearance, RK4 advection, waypoint acceptance and dwell, recovery, and
//! the checks that end a run. The loop pauses at every scheduled surfacing
//! ([`Glider::advance`]) so that a closed-loop planner may replace the remaining
//! waypoints ([`Glider::replan`]); an open-loop run simply resumes.

use super::flight::{Command, FlightModel};
use super::surfacing::{DeadReckoned, Fix, SurfacingFix};
use super::{DivePhase, EngineError, Event, EventKind, GliderRun, RunSummary, State, VehicleStatus, World};
use crate::foundation::geo::{LocalMetric, LonLat, deg_from_rad, local_offset_m, wrap_pi, wrap_two_pi};
use crate::vehicle::mission::{DivePolicy, GliderSpec};
use crate::vehicle::plan::{Plan, PlanError, Waypoint};
use crate::world::bathymetry::PointClass;
use crate::world::currents::CurrentField;

/// Look-ahead points at the ends of the next steps, where the seabed binds first.
const LOOKAHEAD_NEAR_STEPS: usize = 3;
/// Upper bound on look-ahead samples per step.
const LOOKAHEAD_MAX_SAMPLES: usize = 24;

/// One glider's run in progress.
pub(super) struct Glider<'a, C: CurrentField> {
    world: World<'a, C>,
    spec: &'a GliderSpec,
    dive: &'a DivePolicy,
    /// The waypoints being flown (the plan, with any replacements) and their working form.
    waypoints: Vec<Waypoint>,
    targets: Vec<(LonLat, f64, f64)>,
    recovery: LonLat,
    turn_rate_rad_s: f64,
    cell_m: f64,
    /// The flight model of a flight tier; `None` flies the kinematic tier.
    flight: Option<FlightModel>,
    /// Climb rate the clearance look-ahead assumes (m/s).
    climb_rate_mps: f64,
    // Dynamic state.
    pos: LonLat,
    /// The local metric at `pos`, refreshed whenever the position moves.
    metric: LocalMetric,
    /// Seabed depth at `pos`, refreshed by `check_position` after every move.
    seabed_m: Option<f64>,
    depth_m: f64,
    heading_rad: f64,
    t_s: f64,
    phase: DivePhase,
    surface_left_s: f64,
    submerged_since_s: f64,
    status: VehicleStatus,
    active: usize,
    dwell_until_s: f64,
    recovery_pending: bool,
    summary: RunSummary,
    events: Vec<Event>,
    // The step loop, resumable at surfacings.
    track: Vec<State>,
    steps_done: usize,
    steps: usize,
    started: bool,
    /// The step just taken ended a dive at a scheduled surfacing.
    arrived: bool,
    // What the glider itself knows: its last fix before diving and its dead reckoning
    // (through-water displacement, east and north metres) since.
    dive_fix: Fix,
    dr_m: [f64; 2],
    dead_reckoned: Vec<DeadReckoned>,
    output_stride: usize,
}

/// Runs one glider on its plan.
pub fn run_glider<C: CurrentField>(
    world: World<'_, C>,
    spec: &GliderSpec,
    plan: &Plan,
) -> Result<GliderRun, EngineError> {
    let mut glider = Glider::new(world, spec, plan)?;
    while glider.advance().is_some() {}
    Ok(glider.finish())
}

/// A plan's waypoints in the engine's working form.
fn working_targets(glider: &str, waypoints: &[Waypoint]) -> Result<Vec<(LonLat, f64, f64)>, PlanError> {
    waypoints
        .iter()
        .enumerate()
        .map(|(index, w)| {
            let p = w.point().to_lonlat("waypoint").map_err(|e| PlanError::BadWaypoint {
                glider: glider.to_owned(),
                index,
                reason: e.to_string(),
            })?;
            Ok((p, w.acceptance_radius_m, w.dwell_s))
        })
        .collect()
}

impl<'a, C: CurrentField> Glider<'a, C> {
    /// Prepares a glider at its deployment point, on the surface, before its first dive.
    pub(super) fn new(world: World<'a, C>, spec: &'a GliderSpec, plan: &Plan) -> Result<Self, EngineError> {
        if plan.glider_id != spec.id {
            return Err(PlanError::FleetMismatch(format!(
                "plan for `{}` given to glider `{}`",
                plan.glider_id, spec.id
            ))
            .into());
        }
        if plan.waypoints.is_empty() {
            return Err(PlanError::Empty {
                glider: spec.id.clone(),
            }
            .into());
        }
        let working = spec
            .working()
            .map_err(|source| crate::vehicle::mission::MissionError::BadPoint {
                field: format!("glider {}", spec.id),
                source,
            })?;
        let targets = working_targets(&spec.id, &plan.waypoints)?;
        let g = world.bathymetry.geometry();
        let cell_m = 111_000.0 * g.lat.step.min(g.lon.step);
        let (dx, dy) = local_offset_m(working.deployment, targets[0].0);
        let flight = spec.vehicle.flight.as_ref().and_then(FlightModel::new);
        let climb_rate_mps = flight
            .as_ref()
            .map_or(spec.dive.climb_rate_mps, FlightModel::climb_rate_mps);
        let clock = &world.mission.clock;
        let steps = (clock.horizon_s / clock.integration_dt_s).round() as usize;
        Ok(Glider {
            world,
            spec,
            dive: &spec.dive,
            waypoints: plan.waypoints.clone(),
            targets,
            recovery: working.recovery,
            turn_rate_rad_s: working.max_turn_rate_rad_s,
            cell_m,
            flight,
            climb_rate_mps,
            pos: working.deployment,
            metric: LocalMetric::new(working.deployment.lat_rad),
            seabed_m: world.bathymetry.depth_at(working.deployment),
            depth_m: 0.0,
            heading_rad: wrap_two_pi(libm::atan2(dx, dy)),
            t_s: 0.0,
            phase: DivePhase::Surface,
            // Deployment counts as a surfacing: GPS fix and checks before the first dive.
            surface_left_s: spec.dive.surface_duration_s,
            submerged_since_s: 0.0,
            status: VehicleStatus::Underway,
            active: 0,
            dwell_until_s: 0.0,
            recovery_pending: false,
            summary: RunSummary {
                status: VehicleStatus::Underway,
                completed: false,
                recovered: false,
                recovery_time_s: None,
                end_time_s: 0.0,
                executed_distance_m: 0.0,
                through_water_distance_m: 0.0,
                dives: 0,
                hard_violations: 0,
                clearance_violations: 0,
                min_altitude_m: None,
                shallow_time_s: 0.0,
                waypoints_reached: 0,
                pump_work_j: None,
            },
            events: Vec::new(),
            track: Vec::with_capacity(steps + 1),
            steps_done: 0,
            steps,
            started: false,
            arrived: false,
            dive_fix: Fix::at(0.0, working.deployment),
            dr_m: [0.0, 0.0],
            dead_reckoned: Vec::new(),
            output_stride: (clock.output_dt_s / clock.integration_dt_s).round().max(1.0) as usize,
        })
    }

    /// Flies until the next scheduled surfacing, which it returns, or until the run ends
    /// (`None`; then call [`Glider::finish`]).
    pub(super) fn advance(&mut self) -> Option<SurfacingFix> {
        let dt = self.world.mission.clock.integration_dt_s;
        if !self.started {
            self.started = true;
            self.check_position();
            self.update_waypoints();
        }
        while self.steps_done < self.steps {
            if self.status.is_terminal() {
                break;
            }
            let c0 = self.world.currents.velocity(self.pos, self.depth_m, self.t_s);
            self.track.push(self.state(c0.ok()));
            let Ok(c0) = c0 else {
                self.terminate(
                    VehicleStatus::OutOfDomain,
                    c0.err().map(|e| e.to_string()).unwrap_or_default(),
                );
                break;
            };
            self.arrived = false;
            self.step(dt, c0);
            if self.status.is_terminal() {
                break;
            }
            self.steps_done += 1;
            // Times are multiples of dt exactly, so output and observation instants align.
            self.t_s = self.steps_done as f64 * dt;
            self.check_position();
            self.update_waypoints();
            if self.depth_m > 0.0 && self.steps_done.is_multiple_of(self.output_stride) {
                let p = self.dead_reckoned_position();
                self.dead_reckoned.push(DeadReckoned::at(self.t_s, p, self.depth_m));
            }
            if self.arrived && !self.status.is_terminal() {
                return Some(self.surfacing_fix());
            }
        }
        None
    }

    /// Ends the run: the horizon status if nothing ended it, the final state, the summary.
    pub(super) fn finish(mut self) -> GliderRun {
        if !self.status.is_terminal() {
            self.terminate(VehicleStatus::HorizonReached, String::new());
        }
        let c_end = self.world.currents.velocity(self.pos, self.depth_m, self.t_s).ok();
        let end = self.state(c_end);
        self.track.push(end);
        self.summary.status = self.status;
        self.summary.end_time_s = self.t_s;
        self.summary.pump_work_j = self.flight.as_ref().map(FlightModel::pump_work_j);
        let clock = &self.world.mission.clock;
        GliderRun {
            glider_id: self.spec.id.clone(),
            states: output_states(&self.track, clock.output_dt_s, self.world.mission.output_states()),
            track: self.track,
            events: self.events,
            summary: self.summary,
        }
    }

    /// The integration-step states flown so far.
    pub(super) fn track(&self) -> &[State] {
        &self.track
    }

    /// Replaces the waypoints not yet reached (from the active one on) with the glider's
    /// position, as a waypoint already reached, and then `waypoints`: the new leg starts
    /// where the glider is, so the plan-versus-track measure follows what it was told.
    /// Recorded as an [`EventKind::Replanned`] event. An empty list sends it home.
    pub(super) fn replan(&mut self, waypoints: &[Waypoint]) -> Result<(), PlanError> {
        let targets = working_targets(&self.spec.id, waypoints)?;
        let from = self.active.min(self.targets.len());
        let here = self.state(None);
        let at = Waypoint {
            lon_deg: here.lon_deg,
            lat_deg: here.lat_deg,
            acceptance_radius_m: self.world.mission.waypoints.acceptance_radius_m,
            dwell_s: 0.0,
        };
        self.targets.truncate(from);
        self.targets.push((self.pos, at.acceptance_radius_m, 0.0));
        self.targets.extend(targets);
        self.waypoints.truncate(from);
        self.waypoints.push(at);
        self.waypoints.extend_from_slice(waypoints);
        self.active = from + 1;
        self.event(EventKind::Replanned {
            from_index: from,
            at,
            waypoints: waypoints.to_vec(),
        });
        if self.active < self.targets.len() {
            self.status = VehicleStatus::Underway;
            self.summary.completed = false;
        } else if self.status != VehicleStatus::Homing {
            self.status = VehicleStatus::Homing;
            self.summary.completed = true;
            self.event(EventKind::PlanComplete);
        }
        Ok(())
    }

    /// Records that the planner's answer at this surfacing was refused or never came; the
    /// glider keeps its waypoints.
    pub(super) fn replan_failed(&mut self, reason: String, timed_out: bool) {
        self.event(EventKind::ReplanFailed { reason, timed_out });
    }

    fn dead_reckoned_position(&self) -> LonLat {
        let p0 = self.dive_fix.position();
        let (e, n) = LocalMetric::new(p0.lat_rad).at(p0.lat_rad);
        LonLat::new(p0.lon_rad + self.dr_m[0] / e, p0.lat_rad + self.dr_m[1] / n)
    }

    fn surfacing_fix(&mut self) -> SurfacingFix {
        let dr = self.dead_reckoned_position();
        let arrival = Fix::at(self.t_s, self.pos);
        let dive_s = self.t_s - self.dive_fix.t_s;
        let (ex, ny) = LocalMetric::new(dr.lat_rad).offset_m(dr, self.pos);
        let current = if dive_s > 0.0 {
            [ex / dive_s, ny / dive_s]
        } else {
            [0.0, 0.0]
        };
        SurfacingFix {
            glider_id: self.spec.id.clone(),
            t_s: self.t_s,
            dive_fix: self.dive_fix,
            fix: arrival,
            dead_reckoned: core::mem::take(&mut self.dead_reckoned),
            dead_reckoned_end: Fix::at(self.t_s, dr),
            depth_averaged_current_mps: current,
            active_waypoint: self.active,
            waypoints: self.waypoints.clone(),
            status: self.status,
        }
    }

    fn state(&self, current: Option<[f64; 2]>) -> State {
        let seabed = self.seabed_m;
        State {
            t_s: self.t_s,
            lon_deg: deg_from_rad(self.pos.lon_rad),
            lat_deg: deg_from_rad(self.pos.lat_rad),
            depth_m: self.depth_m,
            heading_deg: deg_from_rad(self.heading_rad),
            altitude_m: seabed.map(|d| d - self.depth_m),
            current_u_mps: current.map(|c| c[0]),
            current_v_mps: current.map(|c| c[1]),
            phase: self.phase,
            status: self.status,
            waypoint: self.active,
            in_shallow: seabed.is_some_and(|d| d < self.world.masks.spec().shallow_threshold_m),
        }
    }

    fn event(&mut self, kind: EventKind) {
        self.events.push(Event { t_s: self.t_s, kind });
    }

    fn terminate(&mut self, status: VehicleStatus, detail: String) {
        self.status = status;
        if status.is_hard_violation() {
            self.summary.hard_violations += 1;
        }
        self.event(EventKind::Terminal { status, detail });
    }

    fn target(&self) -> LonLat {
        self.targets.get(self.active).map_or(self.recovery, |t| t.0)
    }

    /// One integration step of length `dt` starting from the current state, whose
    /// current `c0` the caller has sampled.
    fn step(&mut self, dt: f64, c0: [f64; 2]) {
        // One metric per step: the position moves microradians within it.
        let metric = self.metric;
        // Steering: turn toward the target within the turn-rate limit.
        let (dx, dy) = metric.offset_m(self.pos, self.target());
        if dx != 0.0 || dy != 0.0 {
            let desired = libm::atan2(dx, dy);
            let max_turn = self.turn_rate_rad_s * dt;
            let turn = wrap_pi(desired - self.heading_rad).clamp(-max_turn, max_turn);
            self.heading_rad = wrap_two_pi(self.heading_rad + turn);
        }
        // The controller runs first: a step that starts a dive already glides, one that
        // ends at the surface still does; only a step spent wholly at the surface drifts.
        let z0 = self.depth_m;
        let heading_now = [libm::sin(self.heading_rad), libm::cos(self.heading_rad)];
        let (speed_if_gliding, rates) = self.speeds(dt);
        let z1 = self.next_depth(
            dt,
            [speed_if_gliding * heading_now[0], speed_if_gliding * heading_now[1]],
            c0,
            &metric,
            rates,
        );
        if self.status.is_terminal() {
            return;
        }
        let speed = if z0 > 0.0 || z1 > 0.0 { speed_if_gliding } else { 0.0 };
        let vw = [speed * heading_now[0], speed * heading_now[1]];
        // RK4 on dλ/dt, dφ/dt = metric⁻¹ · (v_w + v_c), depth linear across the step.
        let t0 = self.t_s;
        let currents = self.world.currents;
        let rate = |p: LonLat, c: [f64; 2]| {
            let (e, n) = metric.at(p.lat_rad);
            ((vw[0] + c[0]) / e, (vw[1] + c[1]) / n)
        };
        let sample = |p: LonLat, f: f64| currents.velocity(p, z0 + f * (z1 - z0), t0 + f * dt);
        let p0 = self.pos;
        let k1 = rate(p0, c0);
        let moved = (|| {
            let p1 = LonLat::new(p0.lon_rad + 0.5 * dt * k1.0, p0.lat_rad + 0.5 * dt * k1.1);
            let k2 = rate(p1, sample(p1, 0.5)?);
            let p2 = LonLat::new(p0.lon_rad + 0.5 * dt * k2.0, p0.lat_rad + 0.5 * dt * k2.1);
            let k3 = rate(p2, sample(p2, 0.5)?);
            let p3 = LonLat::new(p0.lon_rad + dt * k3.0, p0.lat_rad + dt * k3.1);
            let k4 = rate(p3, sample(p3, 1.0)?);
            Ok::<_, crate::foundation::grid::SampleError>(LonLat::new(
                p0.lon_rad + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                p0.lat_rad + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
            ))
        })();
        match moved {
            Ok(p) => {
                let (ex, ny) = metric.offset_m(p0, p);
                self.summary.executed_distance_m += (ex * ex + ny * ny).sqrt();
                self.summary.through_water_distance_m += speed * dt;
                self.dr_m[0] += vw[0] * dt;
                self.dr_m[1] += vw[1] * dt;
                self.pos = p;
                self.metric = LocalMetric::new(p.lat_rad);
                self.depth_m = z1;
            }
            Err(e) => self.terminate(VehicleStatus::OutOfDomain, e.to_string()),
        }
    }

    /// Horizontal through-water speed for this step and the (descent, ascent) rates the
    /// controller applies: the vehicle's and dive policy's constants in the kinematic
    /// tier, the flight model's answer to this step's command otherwise. The ascent rate
    /// may be negative in the dynamic tier: just after an inflection the glider is still
    /// sinking.
    fn speeds(&mut self, dt: f64) -> (f64, (f64, f64)) {
        let Some(f) = self.flight.as_mut() else {
            return (
                self.spec.vehicle.speed_mps,
                (self.dive.dive_rate_mps, self.dive.climb_rate_mps),
            );
        };
        let command = match self.phase {
            DivePhase::Descending => Command::Dive,
            DivePhase::Climbing => Command::Climb,
            DivePhase::Surface if self.surface_left_s > 0.0 || self.recovery_pending => Command::Surface,
            DivePhase::Surface => Command::Dive,
        };
        let s = f.advance(command, self.depth_m, dt);
        (s.horizontal_mps, (s.down_mps.max(0.0), -s.down_mps))
    }

    /// Switches a descending glider to climbing: the bottom inflection, where a flight
    /// tier's pump does its work.
    fn begin_climb(&mut self, depth_m: f64) {
        if self.phase == DivePhase::Descending
            && let Some(f) = self.flight.as_mut()
        {
            f.inflect_at_bottom(depth_m);
        }
        self.phase = DivePhase::Climbing;
    }

    /// Deepest depth at the end of this step that keeps the minimum altitude ahead,
    /// given the glider can climb at its climb rate afterwards: the minimum over
    /// look-ahead points s, reached after τ(s), of floor(s) + w·max(τ(s) − dt, 0).
    /// The first points are the ends of the next few steps; beyond them the spacing is a
    /// quarter of a grid cell, out to the distance covered while climbing to the surface.
    fn clearance_ceiling(&self, dt: f64, vw: [f64; 2], c0: [f64; 2], metric: &LocalMetric) -> f64 {
        let bathy = self.world.bathymetry;
        let min_alt = self.dive.min_altitude_m;
        let floor_here = self.seabed_m.unwrap_or(0.0) - min_alt;
        let w = self.climb_rate_mps;
        let vg = [vw[0] + c0[0], vw[1] + c0[1]];
        let speed = (vg[0] * vg[0] + vg[1] * vg[1]).sqrt();
        if speed == 0.0 {
            return floor_here;
        }
        let horizon_s = self.dive.target_depth_m.max(self.depth_m) / w + 2.0 * dt;
        let reach_m = speed * horizon_s;
        let step_m = speed * dt;
        let far_spacing_m = (0.25 * self.cell_m).max(step_m);
        let (e, n) = metric.at(self.pos.lat_rad);
        let mut ceiling = floor_here;
        let mut s = 0.0;
        for k in 1..=LOOKAHEAD_MAX_SAMPLES {
            s += if k <= LOOKAHEAD_NEAR_STEPS {
                step_m
            } else {
                far_spacing_m
            };
            if s > reach_m + step_m {
                break;
            }
            let tau = s / speed;
            let p = LonLat::new(
                self.pos.lon_rad + vg[0] / speed * s / e,
                self.pos.lat_rad + vg[1] / speed * s / n,
            );
            if let Some(d) = bathy.depth_at(p) {
                ceiling = ceiling.min(d - min_alt + w * (tau - dt).max(0.0));
            }
        }
        ceiling
    }

    /// Advances the sawtooth controller by one step and returns the depth at its end.
    fn next_depth(&mut self, dt: f64, vw: [f64; 2], c0: [f64; 2], metric: &LocalMetric, rates: (f64, f64)) -> f64 {
        let d = self.dive;
        let (dive_rate, climb_rate) = rates;
        let z0 = self.depth_m;
        if self.recovery_pending && self.phase != DivePhase::Surface {
            self.begin_climb(z0);
        }
        if self.phase == DivePhase::Surface {
            if self.surface_left_s > 0.0 || self.recovery_pending {
                self.surface_left_s -= dt;
                return 0.0;
            }
            let ceiling = self.clearance_ceiling(dt, vw, c0, metric).min(d.target_depth_m);
            if ceiling < crate::vehicle::mission::MIN_DIVE_DEPTH_M {
                let seabed = self.seabed_m.unwrap_or(0.0);
                self.terminate(
                    VehicleStatus::Stranded,
                    format!(
                        "water too shallow to dive (seabed {seabed:.1} m, minimum altitude {} m)",
                        d.min_altitude_m
                    ),
                );
                return 0.0;
            }
            self.phase = DivePhase::Descending;
            self.submerged_since_s = self.t_s;
            self.summary.dives += 1;
            self.event(EventKind::DiveStart);
            // The last GPS fix before the dive: dead reckoning starts here.
            self.dive_fix = Fix::at(self.t_s, self.pos);
            self.dr_m = [0.0, 0.0];
            self.dead_reckoned.clear();
        }
        match self.phase {
            DivePhase::Descending => {
                let turnaround = self.clearance_ceiling(dt, vw, c0, metric).min(d.target_depth_m);
                let down = z0 + dive_rate * dt;
                if down < turnaround {
                    down
                } else {
                    let z = turnaround.clamp(z0 - climb_rate.abs() * dt, down).max(0.0);
                    self.begin_climb(z);
                    z
                }
            }
            DivePhase::Climbing => {
                let up = (z0 - climb_rate * dt).max(0.0);
                if up <= 0.0 {
                    let due = self.t_s + dt - self.submerged_since_s >= d.surface_interval_s - 1e-9;
                    if due || self.recovery_pending {
                        self.phase = DivePhase::Surface;
                        self.surface_left_s = d.surface_duration_s;
                        self.arrived = !self.recovery_pending;
                    } else {
                        self.phase = DivePhase::Descending;
                        self.summary.dives += 1;
                        self.event(EventKind::DiveStart);
                    }
                }
                up
            }
            DivePhase::Surface => 0.0,
        }
    }

    /// Ends the run on a hard violation and records altitude and shallow exposure.
    fn check_position(&mut self) {
        if self.status.is_terminal() {
            return;
        }
        let world = self.world;
        let seabed = world.bathymetry.depth_at(self.pos);
        self.seabed_m = seabed;
        let class = world.masks.classify_depth(self.pos, seabed);
        let dt = world.mission.clock.integration_dt_s;
        match class {
            PointClass::OutOfDomain => {
                return self.terminate(VehicleStatus::OutOfDomain, "left the bathymetry grid".into());
            }
            PointClass::Land => return self.terminate(VehicleStatus::OnLand, "entered water of zero depth".into()),
            PointClass::NoGo(k) => {
                let name = world.masks.spec().no_go[k].name.clone();
                return self.terminate(VehicleStatus::InNoGo, format!("entered no-go zone `{name}`"));
            }
            PointClass::Shallow if self.t_s > 0.0 => self.summary.shallow_time_s += dt,
            PointClass::Shallow | PointClass::Ocean => {}
        }
        let Some(seabed) = seabed else { return };
        if self.depth_m > 0.0 {
            let altitude = seabed - self.depth_m;
            self.summary.min_altitude_m = Some(self.summary.min_altitude_m.map_or(altitude, |m| m.min(altitude)));
            if altitude <= 0.0 {
                return self.terminate(VehicleStatus::Grounded, format!("seabed at {seabed:.1} m"));
            }
            // A micrometre of slack absorbs the look-ahead's straight-ray prediction of the RK4 step.
            if altitude < self.dive.min_altitude_m - 1e-6 {
                self.summary.clearance_violations += 1;
                self.event(EventKind::ClearanceViolation { altitude_m: altitude });
                self.begin_climb(self.depth_m);
            }
        }
    }

    fn distance_to(&self, p: LonLat) -> f64 {
        let (dx, dy) = self.metric.offset_m(self.pos, p);
        (dx * dx + dy * dy).sqrt()
    }

    /// Waypoint acceptance, dwell, plan completion and recovery.
    fn update_waypoints(&mut self) {
        while !self.status.is_terminal() && self.active < self.targets.len() {
            let (p, radius, dwell) = self.targets[self.active];
            if self.status == VehicleStatus::Dwelling {
                if self.t_s + 1e-9 < self.dwell_until_s {
                    return;
                }
                self.event(EventKind::DwellComplete { index: self.active });
            } else {
                if self.distance_to(p) > radius {
                    return;
                }
                self.event(EventKind::WaypointReached { index: self.active });
                self.summary.waypoints_reached += 1;
                if dwell > 0.0 {
                    self.status = VehicleStatus::Dwelling;
                    self.dwell_until_s = self.t_s + dwell;
                    return;
                }
            }
            self.active += 1;
            self.status = VehicleStatus::Underway;
            if self.active == self.targets.len() {
                self.status = VehicleStatus::Homing;
                self.summary.completed = true;
                self.event(EventKind::PlanComplete);
            }
        }
        if self.status == VehicleStatus::Homing {
            if self.distance_to(self.recovery) <= self.spec.recovery_radius_m {
                self.recovery_pending = true;
            }
            if self.recovery_pending && self.depth_m <= 0.0 {
                self.summary.recovered = true;
                self.summary.recovery_time_s = Some(self.t_s);
                self.terminate(VehicleStatus::Recovered, String::new());
            }
        }
    }
}

/// States at every output instant; after the run ended, the final state repeats with
/// the output instant's time.
fn output_states(track: &[State], output_dt_s: f64, count: usize) -> Vec<State> {
    let last = *track.last().expect("a run records at least one state");
    let dt = if track.len() > 1 {
        track[1].t_s - track[0].t_s
    } else {
        output_dt_s
    };
    let stride = (output_dt_s / dt).round().max(1.0) as usize;
    (0..count)
        .map(|k| {
            let t = k as f64 * output_dt_s;
            match track.get(k * stride) {
                Some(s) if s.t_s <= last.t_s && (s.t_s - t).abs() < 1e-6 => *s,
                _ => State { t_s: t, ..last },
            }
        })
        .collect()
}
