//! Canonical JSON and digests, so the same data always has the same bytes and checksum.
//!
//! Canonical form: object keys sorted by byte order at every level, no insignificant
//! whitespace, integers in decimal, floats in the shortest decimal that round-trips
//! (`ryu`, as `serde_json` writes them, e.g. `0.42`, `216000.0`, `1e-7`), strings with
//! `serde_json`'s escaping. Non-finite floats never reach the encoder: artifact types use
//! `Option` where a value may be undefined. Keys are sorted here rather than relying on `serde_json`'s map type, so a dependency
//! that enables `preserve_order` cannot change the bytes.

use serde::Serialize;
use serde_json::Value;
use sha2::{Digest, Sha256};

/// Errors producing canonical JSON.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot encode as canonical JSON: {0}")]
pub struct CanonicalError(pub String);

fn write_value(v: &Value, out: &mut String) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => out.push_str(&n.to_string()),
        Value::String(s) => out.push_str(&Value::String(s.clone()).to_string()),
        Value::Array(a) => {
            out.push('[');
            for (k, item) in a.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                write_value(item, out);
            }
            out.push(']');
        }
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort_unstable();
            out.push('{');
            for (k, key) in keys.into_iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(key.clone()).to_string());
                out.push(':');
                write_value(&m[key], out);
            }
            out.push('}');
        }
    }
}

/// Canonical JSON text of any serializable value.
///
/// ```
/// use glider_core::foundation::canonical::to_canonical_json;
/// let v = serde_json::json!({"b": 1, "a": [0.42, 216000.0]});
/// assert_eq!(to_canonical_json(&v).unwrap(), r#"{"a":[0.42,216000.0],"b":1}"#);
/// ```
pub fn to_canonical_json<T: Serialize + ?Sized>(value: &T) -> Result<String, CanonicalError> {
    let v = serde_json::to_value(value).map_err(|e| CanonicalError(e.to_string()))?;
    let mut out = String::new();
    write_value(&v, &mut out);
    Ok(out)
}

/// Canonical JSON followed by a newline, for files.
pub fn to_canonical_file<T: Serialize + ?Sized>(value: &T) -> Result<String, CanonicalError> {
    let mut s = to_canonical_json(value)?;
    s.push('\n');
    Ok(s)
}

/// `sha256:<hex>` of bytes: the one form every checksum of the project takes (artifacts,
/// manifests, packs, provenance of imported files, bundles).
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("sha256:{}", hex::encode(Sha256::digest(bytes)))
}

/// [`sha256_hex`] of data that arrives in pieces (a file read in windows, a fingerprint
/// stream), without holding it whole.
#[derive(Debug, Clone, Default)]
pub struct Sha256Stream(Sha256);

impl Sha256Stream {
    /// An empty stream.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends bytes.
    pub fn update(&mut self, bytes: &[u8]) {
        self.0.update(bytes);
    }

    /// `sha256:<hex>` of everything appended.
    pub fn finish(self) -> String {
        format!("sha256:{}", hex::encode(self.0.finalize()))
    }
}

/// `sha256:<hex>` of a value's canonical JSON.
pub fn digest<T: Serialize + ?Sized>(value: &T) -> Result<String, CanonicalError> {
    Ok(sha256_hex(to_canonical_json(value)?.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn nested_keys_are_sorted_and_floats_round_trip() {
        let v = serde_json::json!({"z": {"y": 0.1, "x": -2.5e-12}, "a": "q\"uote"});
        let s = to_canonical_json(&v).unwrap();
        assert_eq!(s, r#"{"a":"q\"uote","z":{"x":-2.5e-12,"y":0.1}}"#);
        let back: Value = serde_json::from_str(&s).unwrap();
        assert_eq!(to_canonical_json(&back).unwrap(), s);
    }

    #[test]
    fn sha256_matches_the_standard_test_vector() {
        // FIPS 180-2 example: SHA-256("abc").
        assert_eq!(
            sha256_hex(b"abc"),
            "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let mut s = Sha256Stream::new();
        s.update(b"a");
        s.update(b"bc");
        assert_eq!(s.finish(), sha256_hex(b"abc"));
    }
}
