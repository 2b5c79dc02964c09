//! The scientific fingerprint: SHA-256 over a canonical byte stream of a result's inputs,
//! plan and outputs.
//!
//! Stream, in order:
//! 1. `glider-range-fingerprint/1\n`;
//! 2. the canonical JSON ([`crate::foundation::canonical`]) of `{episode, mission, planner, plan,
//!    metrics, runs: [{glider_id, summary}]}` and `\n`;
//! 3. per glider, in fleet order: `states\n` and its output states in full, `track\n`
//!    and the kinematic part of every integration-step state, `events\n` and its events;
//! 4. `observations\n` and every observation.
//!
//! A full state is its kinematic part — `t_s, lon_deg, lat_deg, depth_m, heading_deg` as
//! little-endian IEEE-754 bits, the phase and status codes (one byte each, see
//! [`phase_code`] and [`status_code`]) and the waypoint index as a little-endian u64 —
//! followed by `altitude_m, current_u_mps, current_v_mps`, each a 0 byte (absent) or a 1
//! byte and the bits, and `in_shallow` as a byte. Those last four are functions of the
//! kinematic state and the frozen inputs, so the dense track contributes its kinematic
//! part only. An observation is the glider's index in the fleet (u32 LE),
//! `t_s, lon_deg, lat_deg, depth_m`, `value` as an optional float, `qc_flag` and the QC
//! code (one byte each). Events are encoded by kind (a byte) and their numbers; a
//! `replan_failed` event by its kind and `timed_out` only, not its reason's text.
//!
//! The bulk records are hashed as bits rather than as decimal text because formatting
//! ten thousand states as JSON costs several times the mission itself; bits are exactly
//! what the decimal artifacts round-trip to, so [`super::MissionResult::from_artifacts`]
//! recomputes the same fingerprint from the files.

use serde::Serialize;

use crate::foundation::canonical::{CanonicalError, Sha256Stream, to_canonical_json};
use crate::science::observe::{Observation, QcReason};
use crate::vehicle::engine::{DivePhase, Event, EventKind, State, VehicleStatus};

/// Byte code of a dive phase in the fingerprint stream.
pub fn phase_code(p: DivePhase) -> u8 {
    match p {
        DivePhase::Surface => 0,
        DivePhase::Descending => 1,
        DivePhase::Climbing => 2,
    }
}

/// Byte code of a vehicle status in the fingerprint stream.
pub fn status_code(s: VehicleStatus) -> u8 {
    match s {
        VehicleStatus::Underway => 0,
        VehicleStatus::Dwelling => 1,
        VehicleStatus::Homing => 2,
        VehicleStatus::Recovered => 3,
        VehicleStatus::Grounded => 4,
        VehicleStatus::OnLand => 5,
        VehicleStatus::InNoGo => 6,
        VehicleStatus::OutOfDomain => 7,
        VehicleStatus::HorizonReached => 8,
        VehicleStatus::Stranded => 9,
    }
}

fn qc_code(q: QcReason) -> u8 {
    match q {
        QcReason::Pass => 0,
        QcReason::AboveSensorDepth => 1,
        QcReason::OutOfDomain => 2,
        QcReason::OutOfRange => 3,
    }
}

/// Incremental fingerprint. Records are encoded into a buffer and hashed in one call per
/// section: per-value hasher calls cost more than the hashing itself.
pub struct Fingerprint {
    hash: Sha256Stream,
    buf: Vec<u8>,
}

impl Fingerprint {
    /// Starts a stream with the format tag and the canonical JSON head.
    pub fn new(head: &impl Serialize) -> Result<Self, CanonicalError> {
        let mut hash = Sha256Stream::new();
        hash.update(b"glider-range-fingerprint/1\n");
        hash.update(to_canonical_json(head)?.as_bytes());
        hash.update(b"\n");
        Ok(Self { hash, buf: Vec::new() })
    }

    /// A section tag such as `states`.
    pub fn section(&mut self, name: &str) {
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.push(b'\n');
    }

    fn f(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_bits().to_le_bytes());
    }

    fn opt(&mut self, v: Option<f64>) {
        match v {
            None => self.buf.push(0),
            Some(x) => {
                self.buf.push(1);
                self.f(x);
            }
        }
    }

    fn flush(&mut self) {
        self.hash.update(&self.buf);
        self.buf.clear();
    }

    fn kinematic(&mut self, s: &State) {
        for v in [s.t_s, s.lon_deg, s.lat_deg, s.depth_m, s.heading_deg] {
            self.f(v);
        }
        self.buf
            .extend_from_slice(&[phase_code(s.phase), status_code(s.status)]);
        self.buf.extend_from_slice(&(s.waypoint as u64).to_le_bytes());
    }

    /// Adds output states in full.
    pub fn states(&mut self, states: &[State]) {
        self.buf.reserve(states.len() * 78);
        for s in states {
            self.kinematic(s);
            for v in [s.altitude_m, s.current_u_mps, s.current_v_mps] {
                self.opt(v);
            }
            self.buf.push(u8::from(s.in_shallow));
        }
        self.flush();
    }

    /// Adds the kinematic part of a dense track.
    pub fn track(&mut self, track: &[State]) {
        self.buf.reserve(track.len() * 50);
        for s in track {
            self.kinematic(s);
        }
        self.flush();
    }

    /// Adds events.
    pub fn events(&mut self, events: &[Event]) {
        for e in events {
            self.f(e.t_s);
            match &e.kind {
                EventKind::WaypointReached { index } => self.indexed(0, *index),
                EventKind::DwellComplete { index } => self.indexed(1, *index),
                EventKind::PlanComplete => self.buf.push(2),
                EventKind::DiveStart => self.buf.push(3),
                EventKind::ClearanceViolation { altitude_m } => {
                    self.buf.push(4);
                    self.f(*altitude_m);
                }
                EventKind::Terminal { status, detail } => {
                    self.buf.extend_from_slice(&[5, status_code(*status)]);
                    self.text(detail);
                }
                EventKind::Replanned {
                    from_index,
                    at,
                    waypoints,
                } => {
                    self.indexed(6, *from_index);
                    self.buf.extend_from_slice(&(waypoints.len() as u64).to_le_bytes());
                    for w in core::iter::once(at).chain(waypoints) {
                        for v in [w.lon_deg, w.lat_deg, w.acceptance_radius_m, w.dwell_s] {
                            self.f(v);
                        }
                    }
                }
                // The reason is diagnostics: one planner failing through two doors (a process
                // that exits, a page worker whose function throws) is told apart in words only.
                EventKind::ReplanFailed { timed_out, .. } => {
                    self.buf.extend_from_slice(&[7, u8::from(*timed_out)]);
                }
            }
        }
        self.flush();
    }

    fn text(&mut self, s: &str) {
        self.buf.extend_from_slice(&(s.len() as u64).to_le_bytes());
        self.buf.extend_from_slice(s.as_bytes());
    }

    fn indexed(&mut self, kind: u8, index: usize) {
        self.buf.push(kind);
        self.buf.extend_from_slice(&(index as u64).to_le_bytes());
    }

    /// Adds observations; `glider_index` maps a glider id to its fleet position.
    pub fn observations(&mut self, obs: &[Observation], glider_index: impl Fn(&str) -> u32) {
        for o in obs {
            self.buf.extend_from_slice(&glider_index(&o.glider_id).to_le_bytes());
            for v in [o.t_s, o.lon_deg, o.lat_deg, o.depth_m] {
                self.f(v);
            }
            self.opt(o.value);
            self.buf.extend_from_slice(&[o.qc_flag, qc_code(o.qc)]);
        }
        self.flush();
    }

    /// `sha256:<hex>` of the stream.
    pub fn finish(mut self) -> String {
        self.flush();
        self.hash.finish()
    }
}
