//! Canonical JSON written straight from `Serialize`: the bytes `serde_json::to_value`
//! followed by a sorted-key writer gives, without building the `Value` tree.
//!
//! A pack holds about 10^5 numbers; the tree (a `Value` per number, then a `String` per
//! number to write it) was over half of what a digest cost, and the page digests every
//! experiment it builds. Leaves go through `serde_json`'s own formatting (`itoa`, `zmij`,
//! its string escaping) and follow `serde_json::value::Serializer`'s rules: `f32` as its
//! `f64`, non-finite floats as `null`, `u128`/`i128` only within 64 bits, enums externally
//! tagged, map keys as `serde_json`'s map-key serializer writes them, a repeated key
//! keeping its last value. Objects are buffered per level and written in key order; asked
//! to (`CanonicalText`), the writer records where the entries of the top two object levels
//! land. No library writes sorted-key JSON from `Serialize` with `serde_json`'s exact
//! number and escape rules, which the digests of every committed golden depend on, so this
//! is ours; the tests check it against that tree-based reference.

use serde::ser::{self, Serialize};

use super::CanonicalError;

type Result<T> = core::result::Result<T, CanonicalError>;

impl ser::Error for CanonicalError {
    fn custom<T: core::fmt::Display>(msg: T) -> Self {
        CanonicalError(msg.to_string())
    }
}

/// A JSON value through `serde_json`'s serializer (numbers, strings): its exact bytes.
fn leaf(out: &mut Vec<u8>, value: &(impl Serialize + ?Sized)) -> Result<()> {
    serde_json::to_writer(out, value).map_err(|e| CanonicalError(e.to_string()))
}

/// Where one object entry's value landed in the text: the key of the object it is an entry
/// of when that object is itself a top-level entry (`None` at the top level), its key, and
/// the value's byte range.
pub(super) type Span = (Option<String>, String, core::ops::Range<usize>);

/// Writes one value canonically to `out`.
pub(super) struct Writer<'a> {
    pub(super) out: &'a mut Vec<u8>,
    /// Where to record the entries of this value, if it is an object, and whether also
    /// those of the objects among them (one level down).
    pub(super) spans: Option<(&'a mut Vec<Span>, bool)>,
}

impl<'a> Writer<'a> {
    pub(super) fn new(out: &'a mut Vec<u8>) -> Self {
        Self { out, spans: None }
    }
}

impl<'a> ser::Serializer for Writer<'a> {
    type Ok = ();
    type Error = CanonicalError;
    type SerializeSeq = Seq<'a>;
    type SerializeTuple = Seq<'a>;
    type SerializeTupleStruct = Seq<'a>;
    type SerializeTupleVariant = Seq<'a>;
    type SerializeMap = Object<'a>;
    type SerializeStruct = Object<'a>;
    type SerializeStructVariant = Object<'a>;

    fn serialize_bool(self, v: bool) -> Result<()> {
        self.out.extend_from_slice(if v { b"true" } else { b"false" });
        Ok(())
    }
    fn serialize_i8(self, v: i8) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_i16(self, v: i16) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_i32(self, v: i32) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_i64(self, v: i64) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_i128(self, v: i128) -> Result<()> {
        match (u64::try_from(v), i64::try_from(v)) {
            (Ok(u), _) => leaf(self.out, &u),
            (_, Ok(i)) => leaf(self.out, &i),
            _ => Err(CanonicalError("number out of range".into())),
        }
    }
    fn serialize_u8(self, v: u8) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_u16(self, v: u16) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_u32(self, v: u32) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_u64(self, v: u64) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_u128(self, v: u128) -> Result<()> {
        let u = u64::try_from(v).map_err(|_| CanonicalError("number out of range".into()))?;
        leaf(self.out, &u)
    }
    fn serialize_f32(self, v: f32) -> Result<()> {
        // `serde_json::Value` holds an f32 as the f64 it converts to.
        leaf(self.out, &f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_char(self, v: char) -> Result<()> {
        leaf(self.out, &v)
    }
    fn serialize_str(self, v: &str) -> Result<()> {
        leaf(self.out, v)
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<()> {
        let mut seq = ser::Serializer::serialize_seq(self, Some(v.len()))?;
        for b in v {
            ser::SerializeSeq::serialize_element(&mut seq, b)?;
        }
        ser::SerializeSeq::end(seq)
    }
    fn serialize_none(self) -> Result<()> {
        self.serialize_unit()
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<()> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<()> {
        self.out.extend_from_slice(b"null");
        Ok(())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<()> {
        self.serialize_unit()
    }
    fn serialize_unit_variant(self, _name: &'static str, _index: u32, variant: &'static str) -> Result<()> {
        leaf(self.out, variant)
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _name: &'static str, value: &T) -> Result<()> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<()> {
        self.out.push(b'{');
        leaf(self.out, variant)?;
        self.out.push(b':');
        value.serialize(Writer::new(&mut *self.out))?;
        self.out.push(b'}');
        Ok(())
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Seq<'a>> {
        self.out.push(b'[');
        Ok(Seq {
            out: self.out,
            first: true,
            variant: false,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Seq<'a>> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _name: &'static str, len: usize) -> Result<Seq<'a>> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Seq<'a>> {
        self.out.push(b'{');
        leaf(self.out, variant)?;
        self.out.extend_from_slice(b":[");
        Ok(Seq {
            out: self.out,
            first: true,
            variant: true,
        })
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Object<'a>> {
        Ok(Object::new(self.out, None, self.spans))
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Object<'a>> {
        Ok(Object::new(self.out, None, self.spans))
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        _index: u32,
        variant: &'static str,
        _len: usize,
    ) -> Result<Object<'a>> {
        // A variant is not a plain object (`{"variant":{…}}`): its fields are not members,
        // as those of newtype and tuple variants are not.
        Ok(Object::new(self.out, Some(variant), None))
    }
}

/// An array (or a tuple variant's `{"variant":[...]}`), written as its elements come.
pub(super) struct Seq<'a> {
    out: &'a mut Vec<u8>,
    first: bool,
    variant: bool,
}

impl Seq<'_> {
    fn element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        if !self.first {
            self.out.push(b',');
        }
        self.first = false;
        value.serialize(Writer::new(&mut *self.out))
    }
    fn close(self) -> Result<()> {
        self.out.extend_from_slice(if self.variant { b"]}" } else { b"]" });
        Ok(())
    }
}

impl ser::SerializeSeq for Seq<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        self.element(value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

impl ser::SerializeTuple for Seq<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        self.element(value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

impl ser::SerializeTupleStruct for Seq<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        self.element(value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

impl ser::SerializeTupleVariant for Seq<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        self.element(value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

/// An object: its entries buffered (each with the spans of its own entries when those are
/// recorded), then written in key order (a struct variant inside `{"variant":...}`).
pub(super) struct Object<'a> {
    out: &'a mut Vec<u8>,
    entries: Vec<(String, Vec<u8>, Vec<Span>)>,
    key: Option<String>,
    variant: Option<&'static str>,
    spans: Option<(&'a mut Vec<Span>, bool)>,
}

impl<'a> Object<'a> {
    fn new(out: &'a mut Vec<u8>, variant: Option<&'static str>, spans: Option<(&'a mut Vec<Span>, bool)>) -> Self {
        Self {
            out,
            entries: Vec::new(),
            key: None,
            variant,
            spans,
        }
    }
    fn entry<T: ?Sized + Serialize>(&mut self, key: String, value: &T) -> Result<()> {
        let mut bytes = Vec::new();
        let mut inner = Vec::new();
        let spans = matches!(self.spans, Some((_, true))).then_some((&mut inner, false));
        value.serialize(Writer { out: &mut bytes, spans })?;
        self.entries.push((key, bytes, inner));
        Ok(())
    }
    fn close(mut self) -> Result<()> {
        // Stable, so of a repeated key the last written stays last: it is the one kept.
        self.entries.sort_by(|a, b| a.0.cmp(&b.0));
        if let Some(v) = self.variant {
            self.out.push(b'{');
            leaf(self.out, v)?;
            self.out.push(b':');
        }
        self.out.push(b'{');
        let mut first = true;
        for (k, (key, bytes, inner)) in self.entries.iter().enumerate() {
            if self.entries.get(k + 1).is_some_and(|next| next.0 == *key) {
                continue;
            }
            if !first {
                self.out.push(b',');
            }
            first = false;
            leaf(self.out, key.as_str())?;
            self.out.push(b':');
            let at = self.out.len();
            self.out.extend_from_slice(bytes);
            if let Some((spans, _)) = &mut self.spans {
                spans.push((None, key.clone(), at..self.out.len()));
                for (_, k, r) in inner {
                    spans.push((Some(key.clone()), k.clone(), at + r.start..at + r.end));
                }
            }
        }
        self.out.push(b'}');
        if self.variant.is_some() {
            self.out.push(b'}');
        }
        Ok(())
    }
}

impl ser::SerializeMap for Object<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Result<()> {
        self.key = Some(map_key(key)?);
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<()> {
        let key = self
            .key
            .take()
            .ok_or_else(|| CanonicalError("a map value without its key".into()))?;
        self.entry(key, value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

impl ser::SerializeStruct for Object<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<()> {
        self.entry(key.to_owned(), value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

impl ser::SerializeStructVariant for Object<'_> {
    type Ok = ();
    type Error = CanonicalError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<()> {
        self.entry(key.to_owned(), value)
    }
    fn end(self) -> Result<()> {
        self.close()
    }
}

/// A map key as `serde_json::to_value` writes it: strings as they are, numbers and
/// booleans as their text; anything else is refused as `serde_json` refuses it.
fn map_key<T: ?Sized + Serialize>(key: &T) -> Result<String> {
    match serde_json::to_value(MapKey(key)) {
        Ok(serde_json::Value::Object(m)) => m
            .into_iter()
            .next()
            .map(|(k, _)| k)
            .ok_or_else(|| CanonicalError("key must be a string".into())),
        Ok(_) => Err(CanonicalError("key must be a string".into())),
        Err(e) => Err(CanonicalError(e.to_string())),
    }
}

/// A one-entry map holding `key`, so `serde_json`'s own map-key rules name it.
struct MapKey<'k, T: ?Sized>(&'k T);

impl<T: ?Sized + Serialize> Serialize for MapKey<'_, T> {
    fn serialize<S: ser::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        use ser::SerializeMap;
        let mut m = s.serialize_map(Some(1))?;
        m.serialize_entry(self.0, &())?;
        m.end()
    }
}
