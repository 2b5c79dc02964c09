//! Value parsers for the names the commands take from a fixed list, built from the lists
//! in the core: the built-in planners (with their descriptions in `--help`), dive presets
//! and flight tiers. A wrong name is refused by clap with the accepted ones listed; so is a
//! planner timeout that is not a positive number of seconds, however it is wrong.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser, ValueParser};
use glider_core::planning::planners;
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::vehicle::mission::DivePreset;

/// A built-in planner id; `--help` lists each with its description.
pub fn planner() -> ValueParser {
    let values = planners::built_in()
        .into_iter()
        .map(|p| PossibleValue::new(p.id()).help(p.description()));
    PossibleValuesParser::new(values).into()
}

/// A dive preset: fixed, shallow or deep.
pub fn dive() -> impl TypedValueParser<Value = DivePreset> {
    PossibleValuesParser::new(DivePreset::ALL.map(DivePreset::name)).try_map(|s| s.parse::<DivePreset>())
}

/// A flight tier: kinematic, steady-flight or dynamic-flight.
pub fn flight() -> impl TypedValueParser<Value = FlightTier> {
    PossibleValuesParser::new(FlightTier::ALL.map(FlightTier::name)).try_map(|s| s.parse::<FlightTier>())
}

/// Longest `--planner-timeout` (s): a day per call is more than any planner needs, and
/// `Duration` cannot hold every `f64`.
pub const MAX_PLANNER_TIMEOUT_S: f64 = 86_400.0;

/// Seconds an outside planner may take per call: positive, at most a day. Used with
/// `allow_negative_numbers`, so `-1` is refused here, in these words, rather than read as an
/// unknown option.
pub fn planner_timeout() -> impl TypedValueParser<Value = f64> {
    clap::builder::StringValueParser::new().try_map(|s: String| match s.trim().parse::<f64>() {
        Ok(t) if t > 0.0 && t <= MAX_PLANNER_TIMEOUT_S => Ok(t),
        _ => Err(format!(
            "must be a positive number of seconds, at most {MAX_PLANNER_TIMEOUT_S} (a day)"
        )),
    })
}
