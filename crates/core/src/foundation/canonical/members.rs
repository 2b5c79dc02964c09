//! Canonical text that knows where its members lie, so the digest of a part of a value
//! (a pack's bathymetry, its environment without the sealed reference) comes from the
//! bytes already written for the whole instead of serialising that part again.
//!
//! The canonical writer is compositional: a member's bytes inside its parent are exactly
//! its own canonical JSON, and an object's text is `{`, its entries `"key":value` in key
//! order joined by `,`, and `}`. So a member's digest is the SHA-256 of its range, and
//! the digest of an object with only some of its entries is the SHA-256 of those entries
//! written between braces. The page's object card digests every part of the experiment it
//! builds; before this it serialised the pack a second time for them.

use serde::Serialize;

use super::writer::{Span, Writer};
use super::{CanonicalError, Sha256Stream, sha256_hex};

/// A value's canonical JSON with the byte range of every entry of its top-level object and
/// of the objects among those entries.
///
/// ```
/// use glider_core::foundation::canonical::{CanonicalText, digest};
/// let v = serde_json::json!({"b": {"y": 2, "x": [1.5]}, "a": 1});
/// let text = CanonicalText::of(&v).unwrap();
/// assert_eq!(text.as_str(), r#"{"a":1,"b":{"x":[1.5],"y":2}}"#);
/// assert_eq!(text.member_digest("b"), Some(digest(&v["b"]).unwrap()));
/// let only_x = serde_json::json!({"x": [1.5]});
/// assert_eq!(text.digest_only("b", &["x"]), Some(digest(&only_x).unwrap()));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CanonicalText {
    text: String,
    spans: Vec<Span>,
}

impl CanonicalText {
    /// Writes `value` canonically, recording where its members lie.
    pub fn of<T: Serialize + ?Sized>(value: &T) -> Result<Self, CanonicalError> {
        let mut out = Vec::new();
        let mut spans = Vec::new();
        value.serialize(Writer {
            out: &mut out,
            spans: Some((&mut spans, true)),
        })?;
        let text = String::from_utf8(out).map_err(|e| CanonicalError(e.to_string()))?;
        Ok(Self { text, spans })
    }

    /// The whole canonical text (what [`super::to_canonical_json`] gives).
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// `sha256:<hex>` of the whole text (what [`super::digest`] gives).
    pub fn digest(&self) -> String {
        sha256_hex(self.text.as_bytes())
    }

    /// The canonical text of top-level member `key`, if the value is an object that has it.
    pub fn member(&self, key: &str) -> Option<&str> {
        let (_, _, r) = self.spans.iter().find(|(outer, k, _)| outer.is_none() && k == key)?;
        self.text.get(r.clone())
    }

    /// The digest of top-level member `key` (what [`super::digest`] of that member gives).
    pub fn member_digest(&self, key: &str) -> Option<String> {
        self.member(key).map(|m| sha256_hex(m.as_bytes()))
    }

    /// The digest of top-level member `key`, an object, with only its entries named in
    /// `keep`: what [`super::digest`] gives of a value serialising as that object with only
    /// those entries. Named, not left out, so that an entry added to the object later never
    /// enters such a digest unseen. `None` if there is no such member, it is not a plain
    /// object (a struct variant's `{"variant":{…}}`, say) or it lacks one of `keep`.
    pub fn digest_only(&self, key: &str, keep: &[&str]) -> Option<String> {
        let whole = self.member(key)?;
        let entries: Vec<(&str, &str)> = self
            .spans
            .iter()
            .filter(|(outer, _, _)| outer.as_deref() == Some(key))
            .map(|(_, k, r)| Some((k.as_str(), self.text.get(r.clone())?)))
            .collect::<Option<_>>()?;
        let mut keys = Vec::with_capacity(entries.len());
        for (k, _) in &entries {
            keys.push(serde_json::to_string(k).ok()?);
        }
        // The entries must make up the member exactly: braces, `"key":value` each, commas.
        let written: usize = keys.iter().zip(&entries).map(|(k, (_, v))| k.len() + 1 + v.len()).sum();
        let commas = entries.len().saturating_sub(1);
        if !whole.starts_with('{') || written + commas + 2 != whole.len() {
            return None;
        }
        if !keep.iter().all(|k| entries.iter().any(|(name, _)| name == k)) {
            return None;
        }
        let mut sha = Sha256Stream::new();
        sha.update(b"{");
        let mut first = true;
        for (k, (name, v)) in keys.iter().zip(&entries) {
            if !keep.contains(name) {
                continue;
            }
            if !first {
                sha.update(b",");
            }
            first = false;
            sha.update(k.as_bytes());
            sha.update(b":");
            sha.update(v.as_bytes());
        }
        sha.update(b"}");
        Some(sha.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::super::{digest, to_canonical_json};
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[derive(Serialize)]
    enum Shape {
        Box { w: f32, h: f32 },
    }

    #[derive(Serialize)]
    struct Inner {
        zeta: Vec<f32>,
        alpha: &'static str,
        #[serde(rename = "quo\"ted")]
        quoted: u8,
        shape: Shape,
    }

    #[derive(Serialize)]
    struct Outer {
        inner: Inner,
        list: Vec<Inner>,
        n: Option<u8>,
        shape: Shape,
        empty: std::collections::BTreeMap<String, u8>,
    }

    fn inner() -> Inner {
        Inner {
            zeta: vec![0.1, f32::NAN, 216_000.0],
            alpha: "a\tb",
            quoted: 7,
            shape: Shape::Box { w: 1.0, h: 2.5 },
        }
    }

    #[test]
    fn members_and_objects_with_some_entries_digest_as_if_serialised_alone() {
        let v = Outer {
            inner: inner(),
            list: vec![inner()],
            n: None,
            shape: Shape::Box { w: 3.0, h: 4.0 },
            empty: Default::default(),
        };
        let text = CanonicalText::of(&v).unwrap();
        assert_eq!(text.as_str(), to_canonical_json(&v).unwrap());
        assert_eq!(text.digest(), digest(&v).unwrap());
        assert_eq!(text.member_digest("inner"), Some(digest(&v.inner).unwrap()));
        assert_eq!(text.member_digest("list"), Some(digest(&v.list).unwrap()));
        assert_eq!(text.member_digest("n"), Some(digest(&v.n).unwrap()));
        assert_eq!(text.member("shape"), Some(r#"{"Box":{"h":4.0,"w":3.0}}"#));
        assert_eq!(text.member("alpha"), None, "only the top level's own members");
        #[derive(Serialize)]
        struct Less {
            alpha: &'static str,
            #[serde(rename = "quo\"ted")]
            quoted: u8,
        }
        let less = Less {
            alpha: "a\tb",
            quoted: 7,
        };
        assert_eq!(
            text.digest_only("inner", &["alpha", "quo\"ted"]),
            Some(digest(&less).unwrap())
        );
        assert_eq!(
            text.digest_only("inner", &["alpha", "quo\"ted", "shape", "zeta"]),
            text.member_digest("inner")
        );
        assert_eq!(
            text.digest_only("inner", &[]),
            Some(digest(&serde_json::json!({})).unwrap())
        );
        assert_eq!(
            text.digest_only("inner", &["alpha", "beta"]),
            None,
            "a kept entry is missing"
        );
        assert_eq!(text.digest_only("empty", &[]), Some(digest(&v.empty).unwrap()));
        // Not plain objects: a struct variant's wrapper, an array, a missing member.
        assert_eq!(text.digest_only("shape", &[]), None);
        assert_eq!(text.digest_only("list", &[]), None);
        assert_eq!(text.digest_only("nope", &[]), None);
    }

    #[test]
    fn members_of_maps_options_newtypes_flattened_and_repeated_entries() {
        #[derive(Serialize)]
        struct Id(Inner);
        #[derive(Serialize)]
        struct Wide {
            by_number: std::collections::BTreeMap<u32, Inner>,
            some: Option<Inner>,
            id: Id,
            k: u8,
            #[serde(flatten)]
            rest: std::collections::BTreeMap<&'static str, u8>,
        }
        let v = Wide {
            by_number: [(10, inner()), (2, inner())].into_iter().collect(),
            some: Some(inner()),
            id: Id(inner()),
            k: 1,
            rest: [("k", 2), ("a\u{1}", 3)].into_iter().collect(),
        };
        let text = CanonicalText::of(&v).unwrap();
        assert_eq!(text.as_str(), to_canonical_json(&v).unwrap());
        assert_eq!(text.member_digest("by_number"), Some(digest(&v.by_number).unwrap()));
        assert_eq!(text.member("k"), Some("2"), "a repeated key keeps its last value");
        assert_eq!(text.member("a\u{1}"), Some("3"));
        for key in ["some", "id"] {
            let alpha_only = digest(&serde_json::json!({"alpha": "a\tb"})).unwrap();
            assert_eq!(text.digest_only(key, &["alpha"]), Some(alpha_only), "{key}");
            assert_eq!(text.member_digest(key), Some(digest(&inner()).unwrap()), "{key}");
        }
        // Map entries with number keys are members under their text.
        let only_ten = std::collections::BTreeMap::from([(10u32, inner())]);
        assert_eq!(text.digest_only("by_number", &["10"]), Some(digest(&only_ten).unwrap()));
    }

    #[test]
    fn a_value_that_is_not_an_object_has_no_members() {
        let text = CanonicalText::of(&[1u8, 2]).unwrap();
        assert_eq!(text.as_str(), "[1,2]");
        assert_eq!(text.member("0"), None);
        // A variant at the top is `{"Box":{…}}`: neither the variant nor its fields are members.
        let text = CanonicalText::of(&Shape::Box { w: 1.0, h: 2.5 }).unwrap();
        assert_eq!(text.as_str(), r#"{"Box":{"h":2.5,"w":1.0}}"#);
        assert_eq!((text.member("w"), text.member("Box")), (None, None));
    }
}
