//! Where in a JSON document a parse error lies, as a path (`mission.clock.horizon_s`,
//! `fleet[1].vehicle.speed_mps`), so that an error names the field its user wrote
//! rather than a line and column of text that a page or a script made for them.
//!
//! Written here rather than taken from `serde_path_to_error`, which gives the same path by
//! wrapping the deserializer: that instantiates every `Deserialize` impl of the value a
//! second time (42 KB of gzip in the page's start-up wasm for the experiment spec alone).
//! This reads the path off the text instead, at the line and column `serde_json` reports:
//! a scan of the JSON up to that point that keeps the open objects' current keys and the
//! open arrays' indices. Inside an internally tagged enum whose tag comes after its fields
//! (a spec written with sorted keys) `serde` reports the enum's end, so the enum (or its
//! last field) is named.

/// The path to the value at `line` and `column` (1-based, as `serde_json::Error` gives
/// them) of the JSON `text`: object keys joined by `.`, array indices as `[k]`. `None` at
/// the top level, or if the position is not inside the text.
///
/// ```
/// use glider_core::foundation::json_path::path_at;
/// let text = r#"{"a": {"b": [1, {"c": true}]}}"#;
/// assert_eq!(path_at(text, 1, 24).as_deref(), Some("a.b[1].c"));
/// ```
pub fn path_at(text: &str, line: usize, column: usize) -> Option<String> {
    path_to(text, offset_of(text, line, column)?)
}

/// [`path_at`] for a byte offset into `text` (a char boundary).
fn path_to(text: &str, offset: usize) -> Option<String> {
    let mut path = String::new();
    for step in steps_to(text, offset) {
        match step {
            Step::Key(Some(key)) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(&key);
            }
            Step::Key(None) => {}
            Step::Index(i) => path.push_str(&format!("[{i}]")),
        }
    }
    (!path.is_empty()).then_some(path)
}

/// The open containers of `text` at byte `offset`, outermost first.
fn steps_to(text: &str, offset: usize) -> Vec<Step> {
    let bytes = &text.as_bytes()[..offset];
    // Each open container: `Some(key)` for an object (its current key once read), or the
    // index of the current element of an array.
    let mut open: Vec<Step> = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        match bytes[k] {
            b'{' => open.push(Step::Key(None)),
            b'[' => open.push(Step::Index(0)),
            b'}' | b']' => {
                open.pop();
            }
            b',' => {
                if let Some(Step::Index(i)) = open.last_mut() {
                    *i += 1;
                } else if let Some(Step::Key(key)) = open.last_mut() {
                    *key = None;
                }
            }
            b'"' => {
                let end = string_end(bytes, k);
                // A string right after `{` or `,` in an object is a key (a value follows `:`).
                if let Some(Step::Key(key @ None)) = open.last_mut() {
                    let raw = &text[k + 1..end.min(bytes.len()).max(k + 1)];
                    *key =
                        Some(serde_json::from_str::<String>(&format!("\"{raw}\"")).unwrap_or_else(|_| raw.to_owned()));
                }
                k = end;
            }
            _ => {}
        }
        k += 1;
    }
    open
}

/// Whether the other members of the object that holds the member ending at `end` (the
/// closing quote of its key) are all among `expected`: the object a serde "unknown field"
/// error, which lists what it expected, is about. `document` is `text` parsed.
fn siblings_fit(text: &str, document: &serde_json::Value, end: usize, name: &str, expected: &[&str]) -> bool {
    let steps = steps_to(text, end);
    // The last step is the member itself; the ones before lead to its object.
    let mut value = Some(document);
    for step in &steps[..steps.len().saturating_sub(1)] {
        value = match step {
            Step::Key(Some(key)) => value.and_then(|v| v.get(key)),
            Step::Index(i) => value.and_then(|v| v.get(*i)),
            Step::Key(None) => None,
        };
    }
    value
        .and_then(serde_json::Value::as_object)
        .is_some_and(|map| map.keys().all(|k| k == name || expected.contains(&k.as_str())))
}

/// The path of the value `serde_json`'s error `e` in `text` is about: [`path_at`] at its
/// position, but for a missing field the object that lacks it (the error comes at the
/// object's end: inside it, after its last entry, whose key is then dropped; or just past
/// its `}`, where the path already names it).
///
/// ```
/// use glider_core::foundation::json_path::error_path;
/// #[derive(Debug, serde::Deserialize)]
/// struct Clock { #[allow(dead_code)] horizon_s: f64 }
/// #[derive(Debug, serde::Deserialize)]
/// struct Mission { #[allow(dead_code)] clock: Clock }
/// let text = r#"{"clock": {"horizon": 5}}"#;
/// let e = serde_json::from_str::<Mission>(text).unwrap_err();
/// assert_eq!(error_path(text, &e).as_deref(), Some("clock"));
/// let text = r#"{"clock": {"horizon_s": "long"}}"#;
/// let e = serde_json::from_str::<Mission>(text).unwrap_err();
/// assert_eq!(error_path(text, &e).as_deref(), Some("clock.horizon_s"));
/// ```
pub fn error_path(text: &str, e: &serde_json::Error) -> Option<String> {
    let message = e.to_string();
    let offset = offset_of(text, e.line(), e.column())?;
    // An unknown member is reported where serde noticed it: at its key's closing quote in a
    // struct, or at the end of an internally tagged enum read whole (serde buffers its
    // members). Name the member itself: the key at the position, else the nearest key of
    // that name before it whose object's other members are all ones serde expected there
    // (another member of the same name, valid where it is, may lie between), else the
    // nearest.
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let name = rest.split('`').next().unwrap_or_default();
        let expected: Vec<&str> = rest
            .split_once("expected")
            .map_or("", |(_, list)| list)
            .split('`')
            .skip(1)
            .step_by(2)
            .collect();
        let upto = text[offset..].chars().next().map_or(offset, |c| offset + c.len_utf8());
        let key = format!("\"{name}\"");
        let members: Vec<usize> = text[..upto]
            .rmatch_indices(&key)
            .map(|(at, _)| at + key.len())
            .filter(|&end| text[end..].trim_start().starts_with(':'))
            .collect();
        let member = members
            .first()
            .copied()
            .filter(|&end| end == upto)
            .or_else(|| {
                // Parsed once for every candidate (only on this error's path).
                let document: serde_json::Value = serde_json::from_str(text).ok()?;
                members
                    .iter()
                    .copied()
                    .find(|&end| siblings_fit(text, &document, end, name, &expected))
            })
            .or_else(|| members.first().copied());
        if let Some(path) = member.and_then(|end| path_to(text, end)) {
            return Some(path);
        }
    }
    let path = path_to(text, offset)?;
    let past_end = text[..offset].trim_end().ends_with('}');
    if !message.starts_with("missing field") || past_end {
        return Some(path);
    }
    match path.rfind(['.', '[']) {
        Some(at) if path[at..].starts_with('.') => Some(path[..at].to_owned()),
        Some(_) => Some(path),
        None => None,
    }
}

/// Why [`from_str_strict`] refused a document.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StrictError {
    /// Not JSON, or JSON of the wrong shape; the message starts with the value's path
    /// (`` `mission.clock.horizon_s`: ``) where there is one.
    #[error("{0}")]
    Parse(String),
    /// A member no field takes: a misspelt name that would otherwise be dropped, and the
    /// document used without the change it meant.
    #[error("`{path}` is not a field here ({expected})")]
    UnknownField {
        /// Where (`mission.fleet[0].vehicle.speeed_mps`; the bare name where the document
        /// holds it more than once and `serde` gave no position).
        path: String,
        /// The members that would be taken there, as `serde` lists them (`expected one of
        /// `speed_mps`, …`, `there are no fields`).
        expected: String,
    },
}

/// Parses `text` as a `T`, naming the path of a value of the wrong shape and of a member
/// that no field of `T` takes.
///
/// Members are refused by `#[serde(deny_unknown_fields)]` on every struct and tagged enum
/// of the documents read this way (experiment specs, episode packs;
/// `tests/tests/schemas.rs` checks that their schemas allow no other member), not found
/// by wrapping the deserializer (`serde_ignored`), which instantiates `T`'s `Deserialize`
/// code a second time (39 KB gzip in the page's start-up wasm for the spec alone) and
/// cannot see inside internally tagged enums, whose members `serde` buffers first. Their
/// variants with no members are written with empty braces (`Off {}`): `serde` lets a unit
/// variant ignore members beside its tag.
///
/// ```
/// use glider_core::foundation::json_path::{StrictError, from_str_strict};
/// #[derive(Debug, serde::Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct Clock { #[allow(dead_code)] horizon_s: f64 }
/// #[derive(Debug, serde::Deserialize)]
/// struct Mission { #[allow(dead_code)] clocks: Vec<Clock> }
/// let e = from_str_strict::<Mission>(r#"{"clocks": [{"horizon_s": 1}, {"horizon_s": 2, "dt": 1}]}"#);
/// let StrictError::UnknownField { path, expected } = e.unwrap_err() else { panic!() };
/// assert_eq!((path.as_str(), expected.as_str()), ("clocks[1].dt", "expected `horizon_s`"));
/// ```
pub fn from_str_strict<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, StrictError> {
    serde_json::from_str(text).map_err(|e| {
        let path = error_path(text, &e);
        let message = e.to_string();
        let unknown = message.strip_prefix("unknown field `").and_then(|rest| {
            let (name, expected) = rest.split_once("`, ")?;
            let expected = expected.rsplit_once(" at line ").map_or(expected, |(head, _)| head);
            Some((name, expected))
        });
        match (unknown, path) {
            (Some((name, expected)), path) => StrictError::UnknownField {
                path: path.unwrap_or_else(|| name.to_owned()),
                expected: expected.to_owned(),
            },
            (None, Some(path)) => StrictError::Parse(format!("`{path}`: {message}")),
            (None, None) => StrictError::Parse(message),
        }
    })
}

enum Step {
    Key(Option<String>),
    Index(usize),
}

/// The byte offset of the character at 1-based `line` and `column` (a column counts
/// bytes, as `serde_json`'s do), clamped to the text's end. `serde_json` gives the last
/// character it read, which is what ended the bad value (a `}` that shows a field missing,
/// the byte after a number): the scan stops before it, inside the value's container.
fn offset_of(text: &str, line: usize, column: usize) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.checked_sub(1)?)
        .map(str::len)
        .sum();
    let mut at = (start + column.saturating_sub(1)).min(text.len());
    // A column in the middle of a character (from another count of columns) backs off to it.
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    (start <= text.len()).then_some(at)
}

/// The index of the quote that closes the string opening at `open`, or the end.
fn string_end(bytes: &[u8], open: usize) -> usize {
    let mut k = open + 1;
    while k < bytes.len() {
        match bytes[k] {
            b'\\' => k += 2,
            b'"' => return k,
            _ => k += 1,
        }
    }
    bytes.len()
}

#[cfg(test)]
mod tests {
    use super::path_at;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The path `serde_json`'s own error position leads to, for a document that fails to
    /// deserialize as `T`.
    fn path_of<T: serde::de::DeserializeOwned + std::fmt::Debug>(text: &str) -> Option<String> {
        let e = serde_json::from_str::<T>(text).unwrap_err();
        super::error_path(text, &e)
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    #[serde(deny_unknown_fields)]
    struct Clock {
        horizon_s: f64,
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    #[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
    enum Segments {
        Sectors { count: u32 },
        Centered { center: Clock, count: u32 },
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Spec {
        clock: Clock,
        segments: Segments,
        fleet: Vec<Clock>,
    }

    #[test]
    fn serde_jsons_errors_lead_to_the_field() {
        let ok =
            r#"{"clock": {"horizon_s": 1}, "segments": {"mode": "sectors", "count": 2}, "fleet": [{"horizon_s": 2}]}"#;
        let bad = |from: &str, to: &str| ok.replacen(from, to, 1);
        assert_eq!(
            path_of::<Spec>(&bad("1}", "\"long\"}")).as_deref(),
            Some("clock.horizon_s")
        );
        // An internally tagged enum with its tag first is read field by field: the field is
        // named. With the tag last, serde reads the whole object first and reports its end,
        // so the enum (or the last field it read) is named.
        assert_eq!(
            path_of::<Spec>(&bad("\"count\": 2", "\"count\": -3")).as_deref(),
            Some("segments.count")
        );
        let tag_last = bad(
            "\"mode\": \"sectors\", \"count\": 2",
            "\"count\": -3, \"mode\": \"sectors\"",
        );
        let path = path_of::<Spec>(&tag_last).unwrap_or_default();
        assert!(path == "segments" || path == "segments.mode", "{path}");
        assert_eq!(
            path_of::<Spec>(&bad("{\"horizon_s\": 2}", "{\"horizon_s\": 2}, {\"horizon_s\": []}")).as_deref(),
            Some("fleet[1].horizon_s")
        );
        // An unknown member is named itself, in a struct and in a tagged enum read whole.
        assert_eq!(
            path_of::<Spec>(&bad("\"horizon_s\": 1", "\"horizon_s\": 1, \"dt\": 2")).as_deref(),
            Some("clock.dt")
        );
        let unknown_in_enum = bad(
            "\"mode\": \"sectors\", \"count\": 2",
            "\"count\": 2, \"cont\": 3, \"mode\": \"sectors\"",
        );
        assert_eq!(path_of::<Spec>(&unknown_in_enum).as_deref(), Some("segments.cont"));
        // A member valid elsewhere under the same name does not take the blame: neither an
        // earlier one (a struct's error is at the key itself) nor a later one in the same
        // tagged enum (its error is at the enum's end; the object whose other members serde
        // expected is the one).
        let twice = bad("{\"horizon_s\": 2}", "{\"horizon_s\": 2, \"count\": 1}");
        assert_eq!(path_of::<Spec>(&twice).as_deref(), Some("fleet[0].count"));
        let nested = bad(
            "\"mode\": \"sectors\", \"count\": 2",
            "\"center\": {\"horizon_s\": 1, \"count\": 5}, \"count\": 2, \"mode\": \"centered\"",
        );
        assert_eq!(path_of::<Spec>(&nested).as_deref(), Some("segments.center.count"));
        // A missing field is reported at its object's end: the object is named.
        assert_eq!(path_of::<Spec>(&bad(", \"count\": 2", "")).as_deref(), Some("segments"));
        // Keys with escapes and look-alike punctuation inside strings do not mislead it.
        let text = "{\"a\\\"b\": {\"x,]\": [\"}\", {\"q\": \n 7}]}}";
        assert_eq!(path_at(text, 2, 2).as_deref(), Some("a\"b.x,][1].q"));
        assert_eq!(path_at("[1, 2]", 1, 1), None, "the top level has no path");
        assert_eq!(path_at("{}", 9, 1), None, "a line past the end");
        // Any position in any text: a path or none, never a panic.
        let odd = "{\"é\": [\"ü\\\"\", {\"ß\": ∞}], \"";
        for line in 0..3 {
            for column in 0..odd.len() + 3 {
                let _ = path_at(odd, line, column);
            }
        }
        assert_eq!(path_at(odd, 1, 14).as_deref(), Some("é[0]"));
    }
}
