//! The blackboard: typed entries, one board per SubTree instance, remapping,
//! `_autoremap`, private `_` keys and `@` root keys (spec §10, §13).
//!
//! All boards of a tree share one entry arena. Every key a tree mentions
//! statically (ports, scripts) is resolved to an entry slot when the tree is
//! built, so ticking never hashes a key.

use std::collections::HashMap;
use std::time::Duration;

use crate::value::{PortValue, TypeTag, Value};

/// Index of an entry in the tree's entry arena.
pub(crate) type Slot = u32;

#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub key: Box<str>,
    pub value: Option<Value>,
    /// Locked type; `None` for a generic entry.
    pub ty: Option<TypeTag>,
    pub exists: bool,
    /// Incremented on every write.
    pub seq: u64,
    /// Clock time of the last write.
    pub stamp: Duration,
}

#[derive(Debug, Default)]
pub(crate) struct Board {
    pub parent: Option<u32>,
    pub remap: HashMap<String, String>,
    pub autoremap: bool,
    /// Resolution cache: key → slot (local entries and resolved aliases).
    pub names: HashMap<String, Slot>,
}

/// Why a blackboard access failed (turned into [`crate::PortError`] or a
/// script error by the caller).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BbError {
    NotFound,
    Empty,
    Convert(String),
    TypeLocked { entry: &'static str, value: String },
}

/// Who writes an entry (decides type locking, spec §10.6).
#[derive(Clone, Copy)]
pub(crate) enum Writer {
    /// A port of this type (locks a generic entry unless string/any).
    Typed(TypeTag),
    /// A script or an untyped setter: stores as is in a generic entry,
    /// converts into a typed one.
    Untyped,
}

/// All boards of one tree.
#[derive(Debug, Default)]
pub struct Blackboards {
    pub(crate) entries: Vec<Entry>,
    pub(crate) boards: Vec<Board>,
}

pub(crate) const ROOT: u32 = 0;

impl Blackboards {
    pub(crate) fn new() -> Self {
        Blackboards {
            entries: Vec::new(),
            boards: vec![Board::default()],
        }
    }

    pub(crate) fn add_board(
        &mut self,
        parent: u32,
        remap: HashMap<String, String>,
        autoremap: bool,
    ) -> u32 {
        self.boards.push(Board {
            parent: Some(parent),
            remap,
            autoremap,
            names: HashMap::new(),
        });
        (self.boards.len() - 1) as u32
    }

    /// Creates a local entry on `board` (SubTree literal ports).
    pub(crate) fn create_local(&mut self, board: u32, key: &str, value: Value) -> Slot {
        let slot = self.new_slot(key);
        let e = &mut self.entries[slot as usize];
        e.exists = true;
        e.value = Some(value);
        e.seq = 1;
        self.boards[board as usize]
            .names
            .insert(key.to_string(), slot);
        slot
    }

    fn new_slot(&mut self, key: &str) -> Slot {
        self.entries.push(Entry {
            key: key.into(),
            value: None,
            ty: None,
            exists: false,
            seq: 0,
            stamp: Duration::ZERO,
        });
        (self.entries.len() - 1) as Slot
    }

    /// Resolves `key` as seen from `board` to an entry slot, allocating the
    /// slot (not the entry: `exists` stays false) when it is new.
    pub(crate) fn resolve(&mut self, board: u32, key: &str) -> Slot {
        if let Some(k) = key.strip_prefix('@') {
            return self.resolve(ROOT, k);
        }
        if let Some(&s) = self.boards[board as usize].names.get(key) {
            return s;
        }
        let b = &self.boards[board as usize];
        let target = if let Some(ext) = b.remap.get(key) {
            let ext = ext.clone();
            let parent = b.parent.unwrap_or(ROOT);
            Some(self.resolve(parent, &ext))
        } else if b.autoremap && !key.starts_with('_') {
            b.parent.map(|p| self.resolve(p, key))
        } else {
            None
        };
        let slot = match target {
            Some(s) => s,
            None => self.new_slot(key),
        };
        self.boards[board as usize]
            .names
            .insert(key.to_string(), slot);
        slot
    }

    /// Looks a key up without allocating.
    pub(crate) fn lookup(&self, board: u32, key: &str) -> Option<Slot> {
        if let Some(k) = key.strip_prefix('@') {
            return self.lookup(ROOT, k);
        }
        let b = &self.boards[board as usize];
        if let Some(&s) = b.names.get(key) {
            return Some(s);
        }
        if let Some(ext) = b.remap.get(key) {
            return self.lookup(b.parent.unwrap_or(ROOT), ext);
        }
        if b.autoremap && !key.starts_with('_') {
            if let Some(p) = b.parent {
                return self.lookup(p, key);
            }
        }
        None
    }

    /// Declares that a port of type `tag` (None: generic) uses the entry;
    /// the entry exists from now on. Returns the conflicting type name on a
    /// rule-7 violation.
    pub(crate) fn declare(&mut self, slot: Slot, tag: Option<TypeTag>) -> Result<(), &'static str> {
        let e = &mut self.entries[slot as usize];
        e.exists = true;
        let Some(tag) = tag else { return Ok(()) };
        // generic and string ports never lock an entry (a string is the
        // universal donor, and a string reader accepts any value as text)
        if tag.is_any() || tag.is_string() {
            return Ok(());
        }
        match e.ty {
            None => e.ty = Some(tag),
            Some(prev) if prev.id == tag.id => {}
            Some(prev) if prev.is_string() => e.ty = Some(tag),
            Some(_) if tag.is_string() => {}
            Some(prev) => return Err(prev.name),
        }
        Ok(())
    }

    #[inline]
    pub(crate) fn entry(&self, slot: Slot) -> &Entry {
        &self.entries[slot as usize]
    }

    /// Reads the entry as `T`.
    #[inline]
    pub(crate) fn read<T: PortValue>(&self, slot: Slot, lenient: bool) -> Result<T, BbError> {
        let e = &self.entries[slot as usize];
        if !e.exists {
            return Err(BbError::NotFound);
        }
        match &e.value {
            None => Err(BbError::Empty),
            Some(v) => T::from_value(v, lenient).map_err(BbError::Convert),
        }
    }

    /// Writes the entry (creating it), applying the type rules.
    pub(crate) fn write(
        &mut self,
        slot: Slot,
        value: Value,
        writer: Writer,
        lenient: bool,
        now: Duration,
    ) -> Result<(), BbError> {
        let e = &mut self.entries[slot as usize];
        let stored = match (e.ty, writer) {
            (Some(t), _) if t.holds(&value) => value,
            (Some(t), Writer::Typed(w)) if w.id == t.id => value,
            (Some(t), Writer::Typed(w)) => {
                // a string converts into the typed entry; integers between
                // integer types are safe casts; anything else is a type change
                let convertible = w.is_string()
                    || w.is_any()
                    || (w.kind == t.kind && t.kind == crate::value::ValueKind::Int)
                    || matches!(value, Value::Str(_));
                if !convertible {
                    return Err(BbError::TypeLocked {
                        entry: t.name,
                        value: w.name.to_string(),
                    });
                }
                (t.convert)(&value, lenient).map_err(BbError::Convert)?
            }
            (Some(t), Writer::Untyped) => (t.convert)(&value, lenient).map_err(BbError::Convert)?,
            (None, Writer::Typed(w)) => {
                if !w.is_string() && !w.is_any() {
                    e.ty = Some(w);
                }
                value
            }
            (None, Writer::Untyped) => value,
        };
        e.value = Some(stored);
        e.exists = true;
        e.seq += 1;
        e.stamp = now;
        Ok(())
    }

    /// Copies `src` into `dst` including its type (SetBlackboard with a
    /// `{key}` value).
    pub(crate) fn copy_entry(
        &mut self,
        src: Slot,
        dst: Slot,
        now: Duration,
    ) -> Result<(), BbError> {
        let s = &self.entries[src as usize];
        if !s.exists {
            return Err(BbError::NotFound);
        }
        let Some(v) = s.value.clone() else {
            return Err(BbError::Empty);
        };
        let ty = s.ty;
        let writer = match ty {
            Some(t) => Writer::Typed(t),
            None => Writer::Untyped,
        };
        self.write(dst, v, writer, false, now)
    }

    /// Removes an entry (value and type).
    pub(crate) fn unset(&mut self, slot: Slot) {
        let e = &mut self.entries[slot as usize];
        e.exists = false;
        e.value = None;
        e.ty = None;
    }

    /// Entries of the root board that exist and hold a value, by key.
    pub(crate) fn root_entries(&self) -> Vec<(&str, &Value)> {
        let mut out: Vec<(&str, &Value)> = self.boards[ROOT as usize]
            .names
            .iter()
            .filter_map(|(k, &s)| {
                let e = &self.entries[s as usize];
                match (&e.value, e.exists) {
                    (Some(v), true) => Some((k.as_str(), v)),
                    _ => None,
                }
            })
            .collect();
        out.sort_by(|a, b| a.0.cmp(b.0));
        out
    }
}

/// Mutable access to a tree's root blackboard (before, between or after
/// ticks).
pub struct BlackboardMut<'a> {
    pub(crate) bbs: &'a mut Blackboards,
    pub(crate) now: Duration,
}

/// Why a root blackboard access failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BlackboardError {
    /// No such entry.
    #[error("blackboard entry `{0}` does not exist")]
    NotFound(String),
    /// The entry holds no value.
    #[error("blackboard entry `{0}` has no value")]
    Empty(String),
    /// The value does not convert.
    #[error("blackboard entry `{key}`: {reason}")]
    Convert {
        /// Key.
        key: String,
        /// Why.
        reason: String,
    },
}

fn bb_err(key: &str, e: BbError) -> BlackboardError {
    match e {
        BbError::NotFound => BlackboardError::NotFound(key.to_string()),
        BbError::Empty => BlackboardError::Empty(key.to_string()),
        BbError::Convert(reason) => BlackboardError::Convert {
            key: key.to_string(),
            reason,
        },
        BbError::TypeLocked { entry, value } => BlackboardError::Convert {
            key: key.to_string(),
            reason: format!("entry has type {entry}, cannot store a {value}"),
        },
    }
}

impl BlackboardMut<'_> {
    /// Reads `key` as `T`.
    pub fn get<T: PortValue>(&self, key: &str) -> Result<T, BlackboardError> {
        let slot = self
            .bbs
            .lookup(ROOT, key)
            .ok_or_else(|| BlackboardError::NotFound(key.to_string()))?;
        self.bbs.read::<T>(slot, false).map_err(|e| bb_err(key, e))
    }

    /// The raw value of `key`, if it exists and is set.
    pub fn value(&self, key: &str) -> Option<Value> {
        let slot = self.bbs.lookup(ROOT, key)?;
        let e = self.bbs.entry(slot);
        if e.exists {
            e.value.clone()
        } else {
            None
        }
    }

    /// Writes `key` as `T` (a non-string `T` locks the entry's type).
    pub fn set<T: PortValue>(&mut self, key: &str, value: T) -> Result<(), BlackboardError> {
        let slot = self.bbs.resolve(ROOT, key);
        self.bbs
            .write(
                slot,
                value.into_value(),
                Writer::Typed(TypeTag::of::<T>()),
                false,
                self.now,
            )
            .map_err(|e| bb_err(key, e))
    }

    /// Writes a raw value without locking the entry's type (like a script
    /// assignment: a typed entry converts it).
    pub fn set_value(&mut self, key: &str, value: Value) -> Result<(), BlackboardError> {
        let slot = self.bbs.resolve(ROOT, key);
        self.bbs
            .write(slot, value, Writer::Untyped, false, self.now)
            .map_err(|e| bb_err(key, e))
    }

    /// Removes `key`.
    pub fn unset(&mut self, key: &str) {
        if let Some(slot) = self.bbs.lookup(ROOT, key) {
            self.bbs.unset(slot);
        }
    }

    /// The entry's write counter (0 if it never was written).
    pub fn sequence_id(&self, key: &str) -> u64 {
        self.bbs
            .lookup(ROOT, key)
            .map(|s| self.bbs.entry(s).seq)
            .unwrap_or(0)
    }

    /// All root entries with a value, sorted by key.
    pub fn entries(&self) -> Vec<(String, Value)> {
        self.bbs
            .root_entries()
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect()
    }

    /// The root entries as one JSON object (sorted keys).
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        for (k, v) in self.bbs.root_entries() {
            m.insert(k.to_string(), v.to_json());
        }
        serde_json::Value::Object(m)
    }
}
