//! A JSON value read the way a scenario file is read: a key given twice in
//! one object is an error (serde refuses a duplicate field of a scenario;
//! `serde_json::Value` would keep the last one silently). The error names
//! the key by its path from the top, `features[3].properties.name`.

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::fmt;

/// Where a value sits in the document: a chain of keys and indices back to
/// the top, kept on the stack and written out only for an error.
#[derive(Clone, Copy)]
enum Step<'a> {
    Top,
    Key(&'a Step<'a>, &'a str),
    Index(&'a Step<'a>, usize),
}

impl fmt::Display for Step<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Step::Top => Ok(()),
            Step::Key(Step::Top, k) => write!(f, "{k}"),
            Step::Key(up, k) => write!(f, "{up}.{k}"),
            Step::Index(up, i) => write!(f, "{up}[{i}]"),
        }
    }
}

/// Parse `text` as JSON, refusing a key given twice in an object.
pub(super) fn parse(text: &str) -> serde_json::Result<Value> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = Strict(Step::Top).deserialize(&mut de)?;
    de.end()?;
    Ok(value)
}

struct Strict<'a>(Step<'a>);

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        // JSON text holds no NaN or infinity, so this is always a number.
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut list = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        while let Some(v) = seq.next_element_seed(Strict(Step::Index(&self.0, list.len())))? {
            list.push(v);
        }
        Ok(Value::Array(list))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut object = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if object.contains_key(&key) {
                return Err(de::Error::custom(format!(
                    "duplicate key `{}`: a key may be given once in an object",
                    Step::Key(&self.0, &key)
                )));
            }
            let value = map.next_value_seed(Strict(Step::Key(&self.0, &key)))?;
            object.insert(key, value);
        }
        Ok(Value::Object(object))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_twice_is_named_by_its_path_and_values_read_as_serde_json_reads_them() {
        let text =
            r#"{"a": [1, -2, 3.5, "x", null, true, {"b": {}}], "c": {"d": 18446744073709551615}}"#;
        assert_eq!(
            parse(text).unwrap(),
            serde_json::from_str::<Value>(text).unwrap()
        );
        let twice = r#"{"features": [{}, {"properties": {"name": "a", "name": "b"}}]}"#;
        let e = parse(twice).unwrap_err().to_string();
        assert!(
            e.starts_with("duplicate key `features[1].properties.name`"),
            "{e}"
        );
        assert!(e.contains("line 1"), "{e}");
        let top = parse(r#"{"type": 1, "type": 1}"#).unwrap_err().to_string();
        assert!(top.starts_with("duplicate key `type`"), "{top}");
        // The same key in two objects is no duplicate; trailing text is.
        assert!(parse(r#"[{"a": 1}, {"a": 2}]"#).is_ok());
        assert!(parse("{} x").is_err());
    }
}
