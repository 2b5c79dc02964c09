//! Names picked from a fixed list — dive presets, flight tiers, planners, OSSE generators,
//! built-in episodes — and the one error a wrong name gets, which lists what would have
//! been accepted, so the CLI, the page and the library all say it the same way.
//!
//! ```
//! use glider_core::foundation::names::UnknownName;
//! let e = UnknownName::new("dive policy", "abyssal", ["fixed", "shallow", "deep"]);
//! assert_eq!(e.to_string(), "unknown dive policy `abyssal`; use fixed, shallow or deep");
//! ```

/// A name that is not in its list.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} `{name}`; use {}", or_list(.choices))]
pub struct UnknownName {
    /// What was being named (`dive policy`, `planner`, …).
    pub kind: &'static str,
    /// The name given.
    pub name: String,
    /// The names that are accepted, in the order lists show them.
    pub choices: Vec<String>,
}

impl UnknownName {
    /// `name` is not one of `choices`.
    pub fn new<S: Into<String>>(kind: &'static str, name: &str, choices: impl IntoIterator<Item = S>) -> Self {
        Self {
            kind,
            name: name.to_owned(),
            choices: choices.into_iter().map(Into::into).collect(),
        }
    }
}

/// `a`, `a or b`, `a, b or c`.
fn or_list(names: &[String]) -> String {
    match names {
        [] => "nothing (the list is empty)".to_owned(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_message_lists_every_choice() {
        assert_eq!(
            UnknownName::new("planner", "teleport", ["direct"]).to_string(),
            "unknown planner `teleport`; use direct"
        );
        assert_eq!(
            UnknownName::new("tier", "x", ["a", "b"]).to_string(),
            "unknown tier `x`; use a or b"
        );
    }
}
