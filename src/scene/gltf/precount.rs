//! The top-level arrays of a glTF file's JSON counted before it is parsed: parsing builds
//! every object (hundreds of bytes for `{}`, three bytes in the file), so a file of a million
//! empty nodes would take gigabytes before `check_counts` saw it. This pass keeps nothing but
//! the counts and stops at the first array over its cap.

use std::fmt;

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};

use super::{GltfError, MAX_COUNTS};

/// The JSON text of a `.gltf` file or of a GLB's first chunk (none: not JSON at all, left to
/// the parser to refuse).
fn json_of(bytes: &[u8]) -> Option<&[u8]> {
    if !bytes.starts_with(b"glTF") {
        return Some(bytes);
    }
    let length = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    (bytes.get(16..20)? == b"JSON").then(|| bytes.get(20..20usize.checked_add(length)?))?
}

/// Refuses a file any of whose top-level arrays (`nodes`, `materials`, ...) holds more
/// entries than [`MAX_COUNTS`] allows, before the document is built.
pub(super) fn precount(bytes: &[u8], file: &str) -> Result<(), GltfError> {
    let Some(json) = json_of(bytes) else { return Ok(()) };
    let mut deserializer = serde_json::Deserializer::from_slice(json);
    match de::Deserializer::deserialize_map(&mut deserializer, Root) {
        Err(e) => match Over::from_message(&e.to_string()) {
            Some(over) => Err(GltfError::Invalid {
                file: file.to_string(),
                object: format!("`{}`", over.key),
                problem: format!("more than {} of them, the most lightshow loads", over.cap),
            }),
            // Malformed JSON: the parser says where.
            None => Ok(()),
        },
        Ok(()) => Ok(()),
    }
}

/// An array over its cap, carried through serde's error as text.
struct Over {
    key: String,
    cap: usize,
}

const MARK: &str = "lightshow-precount-over:";

impl Over {
    fn message(key: &str, cap: usize) -> String {
        format!("{MARK}{key}:{cap}")
    }
    fn from_message(message: &str) -> Option<Self> {
        let rest = &message[message.find(MARK)? + MARK.len()..];
        let (key, cap) = rest.split_once(':')?;
        let cap = cap.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()?;
        Some(Self {
            key: key.to_string(),
            cap,
        })
    }
}

struct Root;

impl<'de> Visitor<'de> for Root {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a glTF JSON object")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<std::borrow::Cow<'de, str>>()? {
            match MAX_COUNTS.iter().find(|(name, _)| *name == key) {
                Some(&(name, cap)) => map.next_value_seed(Counted { name, cap })?,
                None => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(())
    }
}

/// One top-level array, counted up to its cap.
struct Counted {
    name: &'static str,
    cap: usize,
}

impl<'de> DeserializeSeed<'de> for Counted {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Counted {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "the `{}` array", self.name)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut count = 0usize;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            count += 1;
            if count > self.cap {
                return Err(de::Error::custom(Over::message(self.name, self.cap)));
            }
        }
        Ok(())
    }
    // Not an array: the parser's validation will say so.
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while map.next_entry::<IgnoredAny, IgnoredAny>()?.is_some() {}
        Ok(())
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E: de::Error>(self) -> Result<(), E> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_array_over_its_cap_is_refused_before_parsing() {
        let cap = MAX_COUNTS.iter().find(|(n, _)| *n == "nodes").unwrap().1;
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"nodes":[{}{{}}]}}"#,
            "{},".repeat(cap)
        );
        let e = precount(json.as_bytes(), "many.gltf").unwrap_err().to_string();
        assert!(
            e.contains("`nodes`") && e.contains(&format!("more than {cap}")),
            "{e}"
        );
        let ok = format!(r#"{{"nodes":[{}{{}}],"x":[1,2]}}"#, "{},".repeat(9));
        assert!(precount(ok.as_bytes(), "few.gltf").is_ok());
        // Not JSON, or not an object: left to the parser.
        assert!(precount(b"nonsense", "x.gltf").is_ok());
        assert!(precount(b"[1,2]", "x.gltf").is_ok());
    }
}
