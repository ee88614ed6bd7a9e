//! Values stored on the blackboard and the [`PortValue`] conversion trait.
//!
//! Built-in port types are the integers, `f64`/`f32`, `bool`, `String`,
//! [`NodeStatus`] and `Vec<i32|i64|f64|bool|String>` (`;`-separated or
//! `json:[…]`). Application crates make their own types usable on ports by
//! implementing [`PortValue`] (a type name and a string conversion):
//!
//! ```
//! use srdrone_bt::PortValue;
//!
//! #[derive(Debug, Clone, PartialEq)]
//! struct Position3D { x: f64, y: f64, z: f64 }
//!
//! impl PortValue for Position3D {
//!     const TYPE_NAME: &'static str = "Position3D";
//!     fn parse_port(text: &str) -> Result<Self, String> {
//!         let v: Vec<f64> = text
//!             .split(';')
//!             .map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}")))
//!             .collect::<Result<_, _>>()?;
//!         match v[..] {
//!             [x, y, z] => Ok(Position3D { x, y, z }),
//!             _ => Err(format!("expected x;y;z, got {} parts", v.len())),
//!         }
//!     }
//!     fn to_port_string(&self) -> String {
//!         format!("{};{};{}", self.x, self.y, self.z)
//!     }
//! }
//! assert_eq!(Position3D::parse_port("1;2;1.5").unwrap().z, 1.5);
//! ```

use std::any::{Any, TypeId};
use std::fmt;
use std::rc::Rc;

use crate::status::NodeStatus;

/// A value held by a blackboard entry (or produced by a script).
#[derive(Clone)]
pub enum Value {
    /// Any integer type (range-checked on read).
    Int(i64),
    /// `f64` / `f32`.
    Double(f64),
    /// `bool`.
    Bool(bool),
    /// `std::string`.
    Str(String),
    /// Any other [`PortValue`] type.
    Custom(Rc<dyn CustomValue>),
}

impl fmt::Debug for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Int(i) => write!(f, "Int({i})"),
            Value::Double(d) => write!(f, "Double({d})"),
            Value::Bool(b) => write!(f, "Bool({b})"),
            Value::Str(s) => write!(f, "Str({s:?})"),
            Value::Custom(c) => write!(f, "{}({:?})", c.type_name(), c.to_text()),
        }
    }
}

impl PartialEq for Value {
    fn eq(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Double(a), Value::Double(b)) => a == b,
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::Custom(a), Value::Custom(b)) => {
                a.type_name() == b.type_name() && a.to_text() == b.to_text()
            }
            _ => false,
        }
    }
}

impl Value {
    /// The value as text (numbers in their shortest form).
    pub fn to_text(&self) -> String {
        match self {
            Value::Int(i) => i.to_string(),
            Value::Double(d) => format_double(*d),
            Value::Bool(b) => b.to_string(),
            Value::Str(s) => s.clone(),
            Value::Custom(c) => c.to_text(),
        }
    }

    /// A type name for messages (`int`, `double`, `bool`, `std::string`, …).
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Int(_) => "int",
            Value::Double(_) => "double",
            Value::Bool(_) => "bool",
            Value::Str(_) => "std::string",
            Value::Custom(c) => c.type_name(),
        }
    }

    /// The value as JSON (custom types as their port string).
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Int(i) => serde_json::Value::from(*i),
            Value::Double(d) => serde_json::Number::from_f64(*d)
                .map(serde_json::Value::Number)
                .unwrap_or_else(|| serde_json::Value::String(format_double(*d))),
            Value::Bool(b) => serde_json::Value::Bool(*b),
            Value::Str(s) => serde_json::Value::String(s.clone()),
            Value::Custom(c) => serde_json::Value::String(c.to_text()),
        }
    }

    /// A number for scripts (`Int`, `Double`, `Bool` as 1/0).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Int(i) => Some(*i as f64),
            Value::Double(d) => Some(*d),
            Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
            _ => None,
        }
    }

    /// Reads the value as `T` (string entries are parsed).
    pub fn get<T: PortValue>(&self) -> Result<T, String> {
        T::from_value(self, false)
    }
}

/// Formats a double in its shortest round-trip form (`3` for 3.0).
pub fn format_double(d: f64) -> String {
    format!("{d}")
}

/// A value of an application type stored in a [`Value::Custom`].
/// Implemented for every [`PortValue`].
pub trait CustomValue: Any {
    /// The type's port type name.
    fn type_name(&self) -> &'static str;
    /// The value as port text.
    fn to_text(&self) -> String;
    /// For downcasting.
    fn as_any(&self) -> &dyn Any;
}

impl<T: PortValue> CustomValue for T {
    fn type_name(&self) -> &'static str {
        T::TYPE_NAME
    }
    fn to_text(&self) -> String {
        self.to_port_string()
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// How a port type is represented in a [`Value`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// [`Value::Int`].
    Int,
    /// [`Value::Double`].
    Double,
    /// [`Value::Bool`].
    Bool,
    /// [`Value::Str`].
    Str,
    /// [`Value::Custom`].
    Custom,
    /// Any value (generic / `AnyTypeAllowed` ports).
    Any,
}

/// A type that can travel through ports: it has a type name (as written in
/// the manifest) and a conversion from and to port text.
pub trait PortValue: Clone + fmt::Debug + 'static {
    /// Type name for the manifest (`int`, `double`, `Position3D`, …).
    const TYPE_NAME: &'static str;
    /// How the type is held in a [`Value`]; [`ValueKind::Custom`] for
    /// application types.
    const KIND: ValueKind = ValueKind::Custom;

    /// Parses port text (an XML literal or a string blackboard entry).
    fn parse_port(text: &str) -> Result<Self, String>;

    /// Parses port text in `compat` mode. Numbers override this to accept
    /// trailing garbage as BT.CPP does (quirk Q9); the default is
    /// [`PortValue::parse_port`].
    fn parse_port_lenient(text: &str) -> Result<Self, String> {
        Self::parse_port(text)
    }

    /// Port text of the value (inverse of [`PortValue::parse_port`]).
    fn to_port_string(&self) -> String;

    /// Wraps the value (override only for built-in representations).
    fn into_value(self) -> Value {
        Value::Custom(Rc::new(self))
    }

    /// Reads a value: the same type, or a string that parses.
    fn from_value(value: &Value, lenient: bool) -> Result<Self, String> {
        match value {
            Value::Custom(c) => c.as_any().downcast_ref::<Self>().cloned().ok_or_else(|| {
                format!("entry holds a {}, not a {}", c.type_name(), Self::TYPE_NAME)
            }),
            Value::Str(s) => parse_with::<Self>(s, lenient),
            other => Err(format!(
                "entry holds a {}, not a {}",
                other.type_name(),
                Self::TYPE_NAME
            )),
        }
    }
}

pub(crate) fn parse_with<T: PortValue>(s: &str, lenient: bool) -> Result<T, String> {
    if lenient {
        T::parse_port_lenient(s)
    } else {
        T::parse_port(s)
    }
}

/// Run-time type information of a port type: name, identity and converters.
#[derive(Clone, Copy)]
pub struct TypeTag {
    pub(crate) name: &'static str,
    pub(crate) id: TypeId,
    pub(crate) kind: ValueKind,
    pub(crate) parse: fn(&str, bool) -> Result<Value, String>,
    pub(crate) convert: fn(&Value, bool) -> Result<Value, String>,
}

impl fmt::Debug for TypeTag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

impl TypeTag {
    /// The tag of `T`.
    pub fn of<T: PortValue>() -> TypeTag {
        TypeTag {
            name: T::TYPE_NAME,
            id: TypeId::of::<T>(),
            kind: T::KIND,
            parse: |s, l| parse_with::<T>(s, l).map(T::into_value),
            convert: |v, l| T::from_value(v, l).map(T::into_value),
        }
    }

    /// The type name.
    pub fn name(&self) -> &'static str {
        self.name
    }

    pub(crate) fn is_string(&self) -> bool {
        self.id == TypeId::of::<String>()
    }

    pub(crate) fn is_any(&self) -> bool {
        self.kind == ValueKind::Any
    }

    /// True when `v` already has exactly this representation (no conversion).
    pub(crate) fn holds(&self, v: &Value) -> bool {
        match (self.kind, v) {
            (ValueKind::Int, Value::Int(_)) => self.id == TypeId::of::<i64>(),
            (ValueKind::Double, Value::Double(_)) => true,
            (ValueKind::Bool, Value::Bool(_)) => true,
            (ValueKind::Str, Value::Str(_)) => true,
            (ValueKind::Custom, Value::Custom(c)) => c.as_any().type_id() == self.id,
            (ValueKind::Any, _) => true,
            _ => false,
        }
    }
}

/// The tag of a built-in type name as written in manifests, if known.
pub(crate) fn builtin_tag(name: &str) -> Option<TypeTag> {
    Some(match name {
        "int" | "int32_t" | "i32" => TypeTag::of::<i32>(),
        "int64_t" | "long" | "i64" => TypeTag::of::<i64>(),
        "unsigned int" | "uint32_t" | "u32" => TypeTag::of::<u32>(),
        "uint64_t" | "unsigned long" | "u64" => TypeTag::of::<u64>(),
        "uint8_t" | "u8" => TypeTag::of::<u8>(),
        "uint16_t" | "u16" => TypeTag::of::<u16>(),
        "int8_t" | "i8" => TypeTag::of::<i8>(),
        "int16_t" | "i16" => TypeTag::of::<i16>(),
        "size_t" | "usize" => TypeTag::of::<usize>(),
        "double" | "f64" => TypeTag::of::<f64>(),
        "float" | "f32" => TypeTag::of::<f32>(),
        "bool" => TypeTag::of::<bool>(),
        "std::string" | "string" | "String" => TypeTag::of::<String>(),
        "BT::NodeStatus" | "NodeStatus" => TypeTag::of::<NodeStatus>(),
        "std::vector<int>" => TypeTag::of::<Vec<i32>>(),
        "std::vector<int64_t>" => TypeTag::of::<Vec<i64>>(),
        "std::vector<double>" => TypeTag::of::<Vec<f64>>(),
        "std::vector<bool>" => TypeTag::of::<Vec<bool>>(),
        "std::vector<std::string>" => TypeTag::of::<Vec<String>>(),
        _ => return None,
    })
}

fn lenient_int_prefix(s: &str) -> &str {
    let t = s.trim_start();
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
        i += 1;
    }
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    &t[..i]
}

fn lenient_float_prefix(s: &str) -> &str {
    let t = s.trim_start();
    // the longest prefix that parses as a float
    let mut best = 0;
    for (i, _) in t
        .char_indices()
        .skip(1)
        .chain(std::iter::once((t.len(), ' ')))
    {
        if t[..i].parse::<f64>().is_ok() {
            best = i;
        }
        if i > 64 {
            break;
        }
    }
    &t[..best]
}

macro_rules! int_port {
    ($t:ty, $name:expr) => {
        impl PortValue for $t {
            const TYPE_NAME: &'static str = $name;
            const KIND: ValueKind = ValueKind::Int;
            fn parse_port(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse::<$t>()
                    .map_err(|e| format!("`{text}` is not a valid {}: {e}", $name))
            }
            fn parse_port_lenient(text: &str) -> Result<Self, String> {
                let p = lenient_int_prefix(text);
                p.parse::<$t>()
                    .map_err(|e| format!("`{text}` is not a valid {}: {e}", $name))
            }
            fn to_port_string(&self) -> String {
                self.to_string()
            }
            fn into_value(self) -> Value {
                match i64::try_from(self) {
                    Ok(i) => Value::Int(i),
                    Err(_) => Value::Double(self as f64),
                }
            }
            fn from_value(value: &Value, lenient: bool) -> Result<Self, String> {
                match value {
                    Value::Int(i) => <$t>::try_from(*i)
                        .map_err(|_| format!("value {i} is out of range for {}", $name)),
                    Value::Double(d) => {
                        if d.fract() == 0.0 && *d >= <$t>::MIN as f64 && *d <= <$t>::MAX as f64 {
                            Ok(*d as $t)
                        } else {
                            Err(format!("value {d} is not a valid {}", $name))
                        }
                    }
                    Value::Bool(b) => Ok(*b as $t),
                    Value::Str(s) => parse_with::<$t>(s, lenient),
                    Value::Custom(c) => {
                        Err(format!("entry holds a {}, not a {}", c.type_name(), $name))
                    }
                }
            }
        }
    };
}

int_port!(i8, "int8_t");
int_port!(i16, "int16_t");
int_port!(i32, "int");
int_port!(i64, "int64_t");
int_port!(u8, "uint8_t");
int_port!(u16, "uint16_t");
int_port!(u32, "unsigned int");
int_port!(u64, "uint64_t");
int_port!(usize, "size_t");

macro_rules! float_port {
    ($t:ty, $name:expr) => {
        impl PortValue for $t {
            const TYPE_NAME: &'static str = $name;
            const KIND: ValueKind = ValueKind::Double;
            fn parse_port(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse::<$t>()
                    .map_err(|e| format!("`{text}` is not a valid {}: {e}", $name))
            }
            fn parse_port_lenient(text: &str) -> Result<Self, String> {
                lenient_float_prefix(text)
                    .parse::<$t>()
                    .map_err(|e| format!("`{text}` is not a valid {}: {e}", $name))
            }
            fn to_port_string(&self) -> String {
                format!("{self}")
            }
            fn into_value(self) -> Value {
                Value::Double(self as f64)
            }
            fn from_value(value: &Value, lenient: bool) -> Result<Self, String> {
                match value {
                    Value::Int(i) => Ok(*i as $t),
                    Value::Double(d) => Ok(*d as $t),
                    Value::Bool(b) => Ok(if *b { 1.0 } else { 0.0 }),
                    Value::Str(s) => parse_with::<$t>(s, lenient),
                    Value::Custom(c) => {
                        Err(format!("entry holds a {}, not a {}", c.type_name(), $name))
                    }
                }
            }
        }
    };
}

float_port!(f64, "double");
float_port!(f32, "float");

impl PortValue for bool {
    const TYPE_NAME: &'static str = "bool";
    const KIND: ValueKind = ValueKind::Bool;
    fn parse_port(text: &str) -> Result<Self, String> {
        match text.trim() {
            "1" | "true" | "TRUE" | "True" => Ok(true),
            "0" | "false" | "FALSE" | "False" => Ok(false),
            _ => Err(format!(
                "`{text}` is not a bool (1/0, true/false, TRUE/FALSE, True/False)"
            )),
        }
    }
    fn to_port_string(&self) -> String {
        self.to_string()
    }
    fn into_value(self) -> Value {
        Value::Bool(self)
    }
    fn from_value(value: &Value, lenient: bool) -> Result<Self, String> {
        match value {
            Value::Bool(b) => Ok(*b),
            Value::Int(i) => Ok(*i != 0),
            Value::Double(d) => Ok(*d != 0.0),
            Value::Str(s) => parse_with::<bool>(s, lenient),
            Value::Custom(c) => Err(format!("entry holds a {}, not a bool", c.type_name())),
        }
    }
}

impl PortValue for String {
    const TYPE_NAME: &'static str = "std::string";
    const KIND: ValueKind = ValueKind::Str;
    fn parse_port(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
    fn to_port_string(&self) -> String {
        self.clone()
    }
    fn into_value(self) -> Value {
        Value::Str(self)
    }
    fn from_value(value: &Value, _lenient: bool) -> Result<Self, String> {
        Ok(match value {
            Value::Str(s) => s.clone(),
            other => other.to_text(),
        })
    }
}

impl PortValue for NodeStatus {
    const TYPE_NAME: &'static str = "BT::NodeStatus";
    fn parse_port(text: &str) -> Result<Self, String> {
        text.trim().parse()
    }
    fn to_port_string(&self) -> String {
        self.as_str().to_string()
    }
}

/// A generic (`AnyTypeAllowed`) port reads and writes raw values.
impl PortValue for Value {
    const TYPE_NAME: &'static str = "AnyTypeAllowed";
    const KIND: ValueKind = ValueKind::Any;
    fn parse_port(text: &str) -> Result<Self, String> {
        Ok(Value::Str(text.to_string()))
    }
    fn to_port_string(&self) -> String {
        self.to_text()
    }
    fn into_value(self) -> Value {
        self
    }
    fn from_value(value: &Value, _lenient: bool) -> Result<Self, String> {
        Ok(value.clone())
    }
}

fn parse_list<T: PortValue>(text: &str, lenient: bool) -> Result<Vec<T>, String> {
    if let Some(json) = text.trim_start().strip_prefix("json:") {
        let v: serde_json::Value =
            serde_json::from_str(json).map_err(|e| format!("bad json list: {e}"))?;
        let arr = v
            .as_array()
            .ok_or_else(|| "json: value is not an array".to_string())?;
        return arr
            .iter()
            .map(|e| {
                let s = match e {
                    serde_json::Value::String(s) => s.clone(),
                    other => other.to_string(),
                };
                parse_with::<T>(&s, lenient)
            })
            .collect();
    }
    if text.is_empty() {
        return Ok(Vec::new());
    }
    text.split(';')
        .map(|p| parse_with::<T>(p, lenient))
        .collect()
}

macro_rules! vec_port {
    ($t:ty, $name:expr) => {
        impl PortValue for Vec<$t> {
            const TYPE_NAME: &'static str = $name;
            fn parse_port(text: &str) -> Result<Self, String> {
                parse_list::<$t>(text, false)
            }
            fn parse_port_lenient(text: &str) -> Result<Self, String> {
                parse_list::<$t>(text, true)
            }
            fn to_port_string(&self) -> String {
                self.iter()
                    .map(|v| v.to_port_string())
                    .collect::<Vec<_>>()
                    .join(";")
            }
        }
    };
}

vec_port!(i32, "std::vector<int>");
vec_port!(i64, "std::vector<int64_t>");
vec_port!(f64, "std::vector<double>");
vec_port!(bool, "std::vector<bool>");
vec_port!(String, "std::vector<std::string>");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ints_strict_and_lenient() {
        assert_eq!(i32::parse_port("12").unwrap(), 12);
        assert!(i32::parse_port("12abc").is_err());
        assert_eq!(i32::parse_port_lenient("12abc").unwrap(), 12);
        assert!(u8::from_value(&Value::Int(300), false).is_err());
        assert_eq!(u8::from_value(&Value::Int(200), false).unwrap(), 200);
        assert!(u8::from_value(&Value::Int(-1), false).is_err());
    }

    #[test]
    fn doubles_and_bools() {
        assert_eq!(f64::parse_port_lenient("1.5m").unwrap(), 1.5);
        assert!(f64::parse_port("1.5m").is_err());
        assert!(bool::parse_port("yes").is_err());
        assert!(bool::parse_port("True").unwrap());
    }

    #[test]
    fn lists() {
        assert_eq!(Vec::<i32>::parse_port("1;2;3").unwrap(), vec![1, 2, 3]);
        assert_eq!(
            Vec::<String>::parse_port("json:[\"a\",\"b\"]").unwrap(),
            vec!["a".to_string(), "b".to_string()]
        );
        assert!(Vec::<i32>::parse_port("").unwrap().is_empty());
    }
}
