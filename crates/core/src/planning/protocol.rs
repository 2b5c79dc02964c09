//! The outside-planner protocol, `glider-range-planner/1`: the messages the range sends a
//! planner and the checks on its answers, independent of how they travel (a process's
//! stdin/stdout in the CLI; a worker's messages in the page). One JSON object per line.
//!
//! 1. The range sends `{"type":"hello","protocol":"glider-range-planner/1"}`; the planner
//!    answers `{"type":"hello","name":…,"version":…,"capabilities":["plan"]}`.
//! 2. The range sends `{"type":"plan","view_path":…,"gliders":[…],"seed":…}` (the sealed
//!    view, [`crate::planning::sealed`], as a file); the planner answers
//!    `{"type":"plan","plans":[{"glider_id":…,"waypoints":[{"lon_deg":…,"lat_deg":…}]}]}`,
//!    one plan per glider in the order asked; `acceptance_radius_m` and `dwell_s` may be
//!    given per waypoint, else the mission's defaults apply.
//!
//! 3. For closed-loop planners (capability `surfacing`), at every scheduled surfacing of
//!    every glider the range sends `{"type":"surfacing",…}` ([`surfacing_request`]: the
//!    glider's fixes, dead reckoning, depth-averaged current, own observations, time left)
//!    and the planner answers `{"type":"keep"}` or `{"type":"replace","waypoints":[…]}`.
//!
//! Waypoints are quantized to [`WAYPOINT_RESOLUTION_DEG`] here, at the boundary, so that
//! last-bit differences between a planner's maths libraries (CPython, Pyodide, JavaScript
//! engines) cannot change a fingerprint. Every refusal is a [`ProtocolError`] naming the
//! call and the field. docs/planner-protocol.md is the user's description.

use serde::{Deserialize, Serialize};

use crate::planning::replan::{Reply, Surfacing};
use crate::vehicle::mission::{MissionSpec, WaypointDefaults};
use crate::vehicle::plan::{FleetPlan, Plan, PlanProvenance, Waypoint, WaypointInput};

/// Protocol name and version.
pub const PROTOCOL: &str = "glider-range-planner/1";
/// Waypoints are rounded to this many degrees (about 1 cm).
pub const WAYPOINT_RESOLUTION_DEG: f64 = 1e-7;
/// The capabilities a `hello` may list: `plan` (every planner) and `surfacing` (closed loop).
pub const CAPABILITIES: [&str; 2] = ["plan", "surfacing"];
/// Largest answer accepted (bytes).
pub const MAX_MESSAGE_BYTES: usize = 64 << 20;
/// Most waypoints accepted per glider.
pub const MAX_WAYPOINTS: usize = 10_000;

/// Why an answer was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProtocolError {
    /// Not one JSON object of the expected shape.
    #[error("the planner's answer to `{call}` is not valid: {reason}")]
    Malformed {
        /// The call answered (`hello`, `plan`).
        call: &'static str,
        /// What the JSON reader said.
        reason: String,
    },
    /// A field has a value the protocol does not allow.
    #[error("the planner's answer to `{call}`: `{field}` {reason}")]
    Field {
        /// The call answered.
        call: &'static str,
        /// The field, as a path (`plans[0].waypoints[3].lat_deg`).
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The answer is larger than [`MAX_MESSAGE_BYTES`].
    #[error("the planner's answer to `{call}` is at least {bytes} bytes, over the {MAX_MESSAGE_BYTES}-byte limit")]
    TooLarge {
        /// The call answered.
        call: &'static str,
        /// Its size, or as much of it as was read before the limit stopped the reading.
        bytes: usize,
    },
}

/// What a planner says of itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerHello {
    /// Always `hello`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The planner's name (recorded as the plan's planner).
    pub name: String,
    /// Its version.
    pub version: String,
    /// What it can do: `plan`, and `surfacing` for a closed-loop planner.
    #[serde(default)]
    pub capabilities: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanAnswerOne {
    glider_id: String,
    waypoints: Vec<WaypointInput>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanAnswer {
    #[serde(rename = "type")]
    kind: String,
    plans: Vec<PlanAnswerOne>,
}

/// The `hello` request line.
pub fn hello_request() -> String {
    serde_json::json!({ "type": "hello", "protocol": PROTOCOL }).to_string()
}

/// The `plan` request line for the view at `view_path`.
pub fn plan_request(view_path: &str, gliders: &[String], seed: u64) -> String {
    serde_json::json!({ "type": "plan", "view_path": view_path, "gliders": gliders, "seed": seed }).to_string()
}

fn parse<T: serde::de::DeserializeOwned>(call: &'static str, line: &str) -> Result<T, ProtocolError> {
    if line.len() > MAX_MESSAGE_BYTES {
        return Err(ProtocolError::TooLarge {
            call,
            bytes: line.len(),
        });
    }
    serde_json::from_str(line).map_err(|e| {
        // Show what arrived: a stray debug print or a pretty-printed answer's first line
        // explain themselves.
        let shown: String = line.chars().take(80).collect();
        let more = if line.chars().count() > 80 { "…" } else { "" };
        // Python's `json.dumps` writes NaN and Infinity, which JSON has not: say so.
        let nan = if line.contains("NaN") || line.contains("Infinity") {
            "; JSON has no NaN or Infinity (Python's json.dumps writes them unless allow_nan=False): every number must be finite"
        } else {
            ""
        };
        ProtocolError::Malformed {
            call,
            reason: format!("{e}; the line received was `{shown}{more}` (an answer is one line of JSON){nan}"),
        }
    })
}

fn field(call: &'static str, field: impl Into<String>, reason: impl Into<String>) -> ProtocolError {
    ProtocolError::Field {
        call,
        field: field.into(),
        reason: reason.into(),
    }
}

/// Reads a `hello` answer: a name and version of 1 to 200 characters, and capabilities
/// among [`CAPABILITIES`] (none listed means `plan`).
pub fn parse_hello(line: &str) -> Result<PlannerHello, ProtocolError> {
    let h: PlannerHello = parse("hello", line)?;
    if h.kind != "hello" {
        return Err(field("hello", "type", format!("is `{}`, expected `hello`", h.kind)));
    }
    for (name, value) in [("name", &h.name), ("version", &h.version)] {
        if value.trim().is_empty() || value.len() > 200 {
            return Err(field("hello", name, "must be 1 to 200 characters"));
        }
    }
    // A misspelt `surfacing` would otherwise fly a closed-loop planner open loop, unasked.
    if let Some((i, c)) = h
        .capabilities
        .iter()
        .enumerate()
        .find(|(_, c)| !CAPABILITIES.contains(&c.as_str()))
    {
        return Err(field(
            "hello",
            format!("capabilities[{i}]"),
            format!("is `{c}`; the protocol knows `plan` and `surfacing` (asked at every surfacing: closed loop)"),
        ));
    }
    Ok(h)
}

/// Rounds a coordinate to [`WAYPOINT_RESOLUTION_DEG`].
///
/// ```
/// use glider_core::planning::protocol::quantize_deg;
/// assert_eq!(quantize_deg(-87.123456789), -87.1234568);
/// // Two libraries' last bits agree after quantizing.
/// assert_eq!(quantize_deg(29.5 + 1e-13), quantize_deg(29.5 - 1e-13));
/// ```
pub fn quantize_deg(v: f64) -> f64 {
    let steps = libm::round(v / WAYPOINT_RESOLUTION_DEG);
    // Printing the rounded step count with seven decimals gives the shortest decimal of
    // the grid point, so every platform reads back the same f64.
    format!("{:.7}", steps * WAYPOINT_RESOLUTION_DEG).parse().unwrap_or(v)
}

/// Reads a `plan` answer for `mission`'s fleet: one plan per glider in fleet order, finite
/// coordinates in range, non-negative radii and dwells, at most [`MAX_WAYPOINTS`] each;
/// quantizes the waypoints and records `hello` and `seed` as the plans' provenance.
pub fn parse_plan(
    line: &str,
    mission: &MissionSpec,
    hello: &PlannerHello,
    seed: u64,
) -> Result<FleetPlan, ProtocolError> {
    const CALL: &str = "plan";
    let a: PlanAnswer = parse(CALL, line)?;
    if a.kind != "plan" {
        return Err(field(CALL, "type", format!("is `{}`, expected `plan`", a.kind)));
    }
    if a.plans.len() != mission.fleet.len() {
        return Err(field(
            CALL,
            "plans",
            format!("has {} plans for a fleet of {}", a.plans.len(), mission.fleet.len()),
        ));
    }
    let defaults = &mission.waypoints;
    let mut plans = Vec::with_capacity(a.plans.len());
    for (k, (p, g)) in a.plans.into_iter().zip(&mission.fleet).enumerate() {
        if p.glider_id != g.id {
            return Err(field(
                CALL,
                format!("plans[{k}].glider_id"),
                format!("is `{}`, expected `{}` (fleet order)", p.glider_id, g.id),
            ));
        }
        let waypoints = read_waypoints(CALL, &format!("plans[{k}].waypoints"), p.waypoints, defaults)?;
        plans.push(Plan {
            glider_id: p.glider_id,
            waypoints,
            provenance: PlanProvenance {
                planner: hello.name.clone(),
                version: hello.version.clone(),
                seed,
                params: serde_json::json!({ "protocol": PROTOCOL }),
            },
        });
    }
    Ok(FleetPlan { plans })
}

/// Checks and quantizes the waypoints of an answer; `at` is their field path.
fn read_waypoints(
    call: &'static str,
    at: &str,
    answer: Vec<WaypointInput>,
    defaults: &WaypointDefaults,
) -> Result<Vec<Waypoint>, ProtocolError> {
    if answer.len() > MAX_WAYPOINTS {
        return Err(field(
            call,
            at,
            format!("has {} waypoints, over {MAX_WAYPOINTS}", answer.len()),
        ));
    }
    let mut waypoints = Vec::with_capacity(answer.len());
    for (i, w) in answer.into_iter().enumerate() {
        let at = |name: &str| format!("{at}[{i}].{name}");
        if !(w.lon_deg.is_finite() && (-180.0..=360.0).contains(&w.lon_deg)) {
            return Err(field(call, at("lon_deg"), format!("is {}, not a longitude", w.lon_deg)));
        }
        if !(w.lat_deg.is_finite() && (-90.0..=90.0).contains(&w.lat_deg)) {
            return Err(field(call, at("lat_deg"), format!("is {}, not a latitude", w.lat_deg)));
        }
        let Waypoint {
            acceptance_radius_m: radius,
            dwell_s: dwell,
            ..
        } = w.with_defaults(defaults);
        if !(radius.is_finite() && radius > 0.0) {
            return Err(field(
                call,
                at("acceptance_radius_m"),
                format!("is {radius}, must be positive"),
            ));
        }
        if radius > crate::vehicle::mission::ceilings::ACCEPTANCE_RADIUS_M {
            return Err(field(
                call,
                at("acceptance_radius_m"),
                format!(
                    "is {}, {}",
                    crate::vehicle::mission::given(radius),
                    crate::vehicle::mission::radius_too_large()
                ),
            ));
        }
        if !(dwell.is_finite() && dwell >= 0.0) {
            return Err(field(call, at("dwell_s"), format!("is {dwell}, must be zero or more")));
        }
        waypoints.push(Waypoint {
            lon_deg: quantize_deg(w.lon_deg),
            lat_deg: quantize_deg(w.lat_deg),
            acceptance_radius_m: radius,
            dwell_s: dwell,
        });
    }
    Ok(waypoints)
}

/// The `surfacing` request line: `{"type":"surfacing", …}` with every field of
/// [`Surfacing`].
pub fn surfacing_request(s: &Surfacing) -> String {
    let mut v = serde_json::to_value(s).unwrap_or_default();
    if let Some(o) = v.as_object_mut() {
        o.insert("type".to_owned(), "surfacing".into());
    }
    v.to_string()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfacingAnswer {
    #[serde(rename = "type")]
    kind: String,
    waypoints: Option<Vec<WaypointInput>>,
}

/// Reads the answer to a `surfacing` call: `{"type":"keep"}`, or
/// `{"type":"replace","waypoints":[…]}` (checked and quantized as in a plan; an empty
/// list sends the glider to its recovery point).
///
/// ```
/// use glider_core::planning::{protocol::parse_surfacing, replan::Reply};
/// use glider_core::{foundation::geo::GeoPoint, vehicle::mission::MissionSpec};
/// let m = MissionSpec::reference(GeoPoint::new(-88.0, 29.5), GeoPoint::new(-87.5, 29.2));
/// assert_eq!(parse_surfacing(r#"{"type":"keep"}"#, &m).unwrap(), Reply::Keep);
/// let r = parse_surfacing(r#"{"type":"replace","waypoints":[{"lon_deg":-87.8,"lat_deg":29.4}]}"#, &m);
/// assert!(matches!(r, Ok(Reply::Replace(w)) if w.len() == 1));
/// let e = parse_surfacing(r#"{"type":"replace"}"#, &m).unwrap_err().to_string();
/// assert!(e.contains("`waypoints` is missing"), "{e}");
/// ```
pub fn parse_surfacing(line: &str, mission: &MissionSpec) -> Result<Reply, ProtocolError> {
    const CALL: &str = "surfacing";
    let a: SurfacingAnswer = parse(CALL, line)?;
    match (a.kind.as_str(), a.waypoints) {
        ("keep", None) => Ok(Reply::Keep),
        ("keep", Some(_)) => Err(field(
            CALL,
            "waypoints",
            "is given with `keep`; send `replace` to change them",
        )),
        ("replace", Some(w)) => read_waypoints(CALL, "waypoints", w, &mission.waypoints).map(Reply::Replace),
        ("replace", None) => Err(field(
            CALL,
            "waypoints",
            "is missing; `replace` needs the new waypoints",
        )),
        (other, _) => Err(field(
            CALL,
            "type",
            format!("is `{other}`, expected `keep` or `replace`"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::foundation::geo::GeoPoint;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn hello() -> PlannerHello {
        parse_hello(r#"{"type":"hello","name":"mine","version":"0.1","capabilities":["plan"]}"#).unwrap()
    }

    fn mission() -> MissionSpec {
        MissionSpec::reference(GeoPoint::new(-88.0, 29.5), GeoPoint::new(-87.5, 29.2))
    }

    #[test]
    fn a_plan_answer_becomes_a_quantized_fleet_plan() {
        let m = mission();
        let line = r#"{"type":"plan","plans":[{"glider_id":"g1","waypoints":[{"lon_deg":-87.71234567891,"lat_deg":29.4,"dwell_s":60}]}]}"#;
        let p = parse_plan(line, &m, &hello(), 7).unwrap();
        let w = p.plans[0].waypoints[0];
        assert_eq!((w.lon_deg, w.lat_deg, w.dwell_s), (-87.7123457, 29.4, 60.0));
        assert_eq!(w.acceptance_radius_m, m.waypoints.acceptance_radius_m);
        assert_eq!(
            (p.plans[0].provenance.planner.as_str(), p.plans[0].provenance.seed),
            ("mine", 7)
        );
    }

    #[test]
    fn bad_answers_name_the_call_and_the_field() {
        let m = mission();
        let err = |line: &str| parse_plan(line, &m, &hello(), 1).unwrap_err().to_string();
        let e = err("debug: x = 3");
        assert!(
            e.contains("answer to `plan` is not valid") && e.contains("the line received was `debug: x = 3`"),
            "{e}"
        );
        assert!(err("{").contains("an answer is one line of JSON"));
        assert!(err(r#"{"type":"plan","plans":[]}"#).contains("`plans` has 0 plans for a fleet of 1"));
        assert!(err(r#"{"type":"plan","plans":[{"glider_id":"g9","waypoints":[]}]}"#).contains("plans[0].glider_id"));
        let nan = r#"{"type":"plan","plans":[{"glider_id":"g1","waypoints":[{"lon_deg":-88,"lat_deg":95}]}]}"#;
        assert!(err(nan).contains("plans[0].waypoints[0].lat_deg` is 95"));
        // What Python's json.dumps writes for float("nan"): the refusal says why.
        let e = err(r#"{"type":"plan","plans":[{"glider_id":"g1","waypoints":[{"lon_deg":NaN,"lat_deg":29}]}]}"#);
        assert!(
            e.contains("JSON has no NaN or Infinity") && e.contains("allow_nan=False"),
            "{e}"
        );
        assert!(!err("debug: x = 3").contains("NaN"), "only when the line has one");
        let extra = r#"{"type":"plan","plans":[{"glider_id":"g1","waypoints":[],"note":1}]}"#;
        assert!(err(extra).contains("unknown field `note`"));
        let e = parse_hello(r#"{"type":"hello","name":"","version":"1"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`name` must be 1 to 200 characters"), "{e}");
        let e = parse_hello(r#"{"type":"hello","name":"a","version":"1","capabilities":["plan","surface"]}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`capabilities[1]` is `surface`; the protocol knows"), "{e}");
        let both = r#"{"type":"hello","name":"a","version":"1","capabilities":["surfacing","plan"]}"#;
        assert_eq!(parse_hello(both).unwrap().capabilities, ["surfacing", "plan"]);
        let none = parse_hello(r#"{"type":"hello","name":"a","version":"1"}"#).unwrap();
        assert!(none.capabilities.is_empty(), "an open-loop planner may list none");
    }
}
