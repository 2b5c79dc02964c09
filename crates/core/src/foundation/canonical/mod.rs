//! Canonical JSON and digests, so the same data always has the same bytes and checksum.
//!
//! Canonical form: object keys sorted by byte order at every level, no insignificant
//! whitespace, integers in decimal, floats in the shortest decimal that round-trips
//! (as `serde_json` writes them, e.g. `0.42`, `216000.0`, `1e-7`, `1e+22`), strings with
//! `serde_json`'s escaping. Non-finite floats never reach the encoder: artifact types use
//! `Option` where a value may be undefined. Keys are sorted here rather than relying on `serde_json`'s map type, so a dependency
//! that enables `preserve_order` cannot change the bytes. The bytes are those of
//! `serde_json::to_value` written with sorted keys; `writer` produces them without the
//! `Value` tree.

use serde::Serialize;
use sha2::{Digest, Sha256};

mod members;
mod writer;

pub use members::CanonicalText;

/// Errors producing canonical JSON.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot encode as canonical JSON: {0}")]
pub struct CanonicalError(pub String);

/// Canonical JSON text of any serializable value.
///
/// ```
/// use glider_core::foundation::canonical::to_canonical_json;
/// let v = serde_json::json!({"b": 1, "a": [0.42, 216000.0]});
/// assert_eq!(to_canonical_json(&v).unwrap(), r#"{"a":[0.42,216000.0],"b":1}"#);
/// ```
pub fn to_canonical_json<T: Serialize + ?Sized>(value: &T) -> Result<String, CanonicalError> {
    let mut out = Vec::new();
    value.serialize(writer::Writer::new(&mut out))?;
    String::from_utf8(out).map_err(|e| CanonicalError(e.to_string()))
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
    let mut s = Sha256Stream::new();
    s.update(bytes);
    s.finish()
}

/// The most bytes handed to `sha2` in one call. `sha2` compresses every whole block of
/// one update in a single call, and a browser runs a wasm function in its baseline tier
/// until it is called again after tiering up: one 1 MB update ran a pack's whole digest in
/// the slow tier (the page's first build, 60 -> 30 ms in node once hashed in pieces).
const PIECE: usize = 16 * 1024;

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
        for piece in bytes.chunks(PIECE) {
            self.0.update(piece);
        }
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

    use serde_json::Value;
    /// The reference: `serde_json::to_value`, then its tree written with sorted keys.
    fn reference<T: Serialize>(value: &T) -> String {
        let mut out = Vec::new();
        write_value(&serde_json::to_value(value).unwrap(), &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn write_value(v: &Value, out: &mut Vec<u8>) -> std::io::Result<()> {
        use std::io::Write;
        match v {
            Value::Null => out.extend_from_slice(b"null"),
            Value::Bool(b) => out.extend_from_slice(if *b { b"true" } else { b"false" }),
            // Written in place through `serde_json`'s own formatting and escaping, rather than
            // a `String` made for every number and string.
            Value::Number(n) => write!(out, "{n}")?,
            Value::String(s) => serde_json::to_writer(&mut *out, s)?,
            Value::Array(a) => {
                out.push(b'[');
                for (k, item) in a.iter().enumerate() {
                    if k > 0 {
                        out.push(b',');
                    }
                    write_value(item, out)?;
                }
                out.push(b']');
            }
            Value::Object(m) => {
                let mut entries: Vec<(&String, &Value)> = m.iter().collect();
                entries.sort_unstable_by(|a, b| a.0.cmp(b.0));
                out.push(b'{');
                for (k, (key, value)) in entries.into_iter().enumerate() {
                    if k > 0 {
                        out.push(b',');
                    }
                    serde_json::to_writer(&mut *out, key)?;
                    out.push(b':');
                    write_value(value, out)?;
                }
                out.push(b'}');
            }
        }
        Ok(())
    }

    #[derive(Serialize)]
    #[serde(tag = "kind", rename_all = "snake_case")]
    enum Tagged {
        Plain { z: f64, a: Option<f32> },
        Other { list: Vec<u8> },
    }

    #[derive(Serialize)]
    enum External {
        Unit,
        New(i128),
        Pair(u8, char),
        Shape { w: f32, h: f32 },
    }

    #[derive(Serialize)]
    struct Inner {
        b: bool,
        #[serde(skip_serializing_if = "Option::is_none")]
        skipped: Option<u8>,
    }

    #[derive(Serialize)]
    struct Everything {
        zeta: Vec<f32>,
        alpha: String,
        tagged: Vec<Tagged>,
        external: Vec<External>,
        by_number: std::collections::BTreeMap<u32, &'static str>,
        by_text: std::collections::HashMap<String, Vec<Option<f64>>>,
        #[serde(flatten)]
        inner: Inner,
        unit: (),
        tuple: (i8, u64, f64),
        bytes: Value,
        nothing: Option<Inner>,
    }

    #[test]
    fn the_streaming_writer_gives_the_tree_writers_bytes() {
        let mut by_text = std::collections::HashMap::new();
        for k in ["é", "b\"q", "\u{1}ctl", "a"] {
            by_text.insert(
                k.to_owned(),
                vec![Some(0.1), None, Some(f64::NAN), Some(-0.0), Some(1e300)],
            );
        }
        let value = Everything {
            zeta: vec![
                0.1,
                -0.0,
                f32::NAN,
                f32::INFINITY,
                3.4e38,
                1e-45,
                f32::from_bits(0x43ec_ba00),
                216_000.0,
            ],
            alpha: "tab\t, quote \" and \u{7f} and ✓".into(),
            tagged: vec![
                Tagged::Plain { z: 1.5, a: Some(0.25) },
                Tagged::Other { list: vec![1, 2] },
            ],
            external: vec![
                External::Unit,
                External::New(-5),
                External::New(1 << 63),
                External::Pair(7, '\n'),
                External::Shape { w: 1.0, h: 2.5 },
            ],
            by_number: [(10, "ten"), (2, "two")].into_iter().collect(),
            by_text,
            inner: Inner { b: true, skipped: None },
            unit: (),
            tuple: (-8, u64::MAX, 2.0),
            bytes: serde_json::json!({"z": [1, {"y": null, "x": "w"}], "a": 1e-7}),
            nothing: None,
        };
        assert_eq!(to_canonical_json(&value).unwrap(), reference(&value));
        assert!(to_canonical_json(&External::New(i128::MAX)).is_err());
    }

    #[test]
    fn a_repeated_key_keeps_its_last_value_as_the_tree_does() {
        #[derive(Serialize)]
        struct Twice {
            k: u8,
            #[serde(flatten)]
            rest: std::collections::BTreeMap<&'static str, u8>,
        }
        let v = Twice {
            k: 1,
            rest: [("k", 2), ("a", 3)].into_iter().collect(),
        };
        assert_eq!(to_canonical_json(&v).unwrap(), reference(&v));
        assert_eq!(to_canonical_json(&v).unwrap(), r#"{"a":3,"k":2}"#);
    }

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

    #[test]
    fn a_digest_hashed_in_pieces_is_the_digest_of_the_whole_text() {
        // FIPS 180-2's long example: SHA-256 of a million `a`, fed in uneven pieces, and
        // in one call (which `sha256_hex` cuts into pieces of its own).
        let mut s = Sha256Stream::new();
        for piece in vec![b'a'; 1_000_000].chunks(16_383) {
            s.update(piece);
        }
        assert_eq!(
            s.finish(),
            "sha256:cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"
        );
        assert_eq!(
            sha256_hex(&[b'a'; 1_000_000]),
            "sha256:cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"
        );
        // `digest`: a value whose text spans many of digest's pieces, with a partial one at the end.
        let v: Vec<f32> = (0..20_000).map(|k| k as f32 * 0.37).collect();
        let text = to_canonical_json(&v).unwrap();
        assert!(text.len() > 5 * PIECE && !text.len().is_multiple_of(PIECE));
        assert_eq!(digest(&v).unwrap(), sha256_hex(text.as_bytes()));
    }
}
