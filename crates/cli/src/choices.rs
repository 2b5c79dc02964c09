//! Value parsers for the names the commands take from a fixed list, built from the lists
//! in the core: the built-in planners (with their descriptions in `--help`), dive presets
//! and flight tiers. A wrong name is refused by clap with the accepted ones listed.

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
