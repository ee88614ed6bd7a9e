//! The [`Factory`]: the registry of node types (built-ins and application
//! leaves) and the single registration table of the built-in nodes.

use std::collections::HashMap;
use std::rc::Rc;

use crate::build::{self, NodeSite};
use crate::document::Document;
use crate::error::{BuildError, BuildErrorKind, NodeError};
use crate::leaf::{
    Condition, ConditionAdaptor, FnAction, FnCondition, StatefulAction, StatefulAdaptor,
    SyncAction, SyncAdaptor,
};
use crate::manifest::{Manifest, NodeKind, NodeModel};
use crate::node::{Behavior, LeafCtx};
use crate::nodes::{controls as c, decorators as d, leaves as l};
use crate::port::NodeDecl;
use crate::status::NodeStatus;
use crate::tree::Tree;
use crate::value::{PortValue, TypeTag};
use crate::{BuildOptions, Mode};

/// What an application constructor learns about the instance it creates.
#[derive(Debug, Clone, Copy)]
pub struct NodeInit<'a> {
    /// Registration ID.
    pub id: &'a str,
    /// Instance name (`name` attribute, else the ID).
    pub name: &'a str,
    /// BT.CPP-style full path.
    pub path: &'a str,
    /// Definition path (edit-language format).
    pub def_path: &'a str,
}

/// FNV-1a: a fast hasher for the short, trusted keys of the registry.
#[derive(Default, Clone, Copy)]
pub(crate) struct Fnv(u64);

impl std::hash::Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        let mut h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        for b in bytes {
            h ^= *b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        self.0 = h;
    }
}

/// A map keyed by short names.
pub(crate) type NameMap<V> = HashMap<String, V, std::hash::BuildHasherDefault<Fnv>>;

pub(crate) type BuiltinCtor = fn(&mut NodeSite<'_>) -> Result<Box<dyn Behavior>, BuildErrorKind>;
pub(crate) type UserCtor = Box<dyn Fn(&NodeInit<'_>) -> Box<dyn Behavior>>;

pub(crate) enum Ctor {
    Builtin(BuiltinCtor),
    User(UserCtor),
}

pub(crate) struct Registration {
    pub decl: NodeDecl,
    pub ctor: Ctor,
}

/// Registry of node types; builds [`Tree`]s from [`Document`]s.
///
/// Building is pure: the factory keeps no state about documents it built
/// (BT.CPP quirk Q10 does not exist here), so a loop may build any number
/// of trees. Registering an ID that exists replaces it (useful for
/// substituting test doubles, including for built-ins).
pub struct Factory {
    regs: Vec<Registration>,
    index: NameMap<usize>,
    pub(crate) enums: Rc<HashMap<String, i64>>,
    pub(crate) types: HashMap<String, TypeTag>,
    options: BuildOptions,
}

impl Default for Factory {
    fn default() -> Self {
        Self::new()
    }
}

impl Factory {
    /// A factory with every built-in node of BT.CPP 4.10 registered.
    pub fn new() -> Factory {
        let mut f = Factory {
            regs: Vec::new(),
            index: NameMap::default(),
            enums: Rc::new(HashMap::new()),
            types: HashMap::new(),
            options: BuildOptions::default(),
        };
        for (decl, ctor) in builtin_table() {
            f.insert(decl.builtin(), Ctor::Builtin(ctor));
        }
        f
    }

    fn insert(&mut self, decl: NodeDecl, ctor: Ctor) {
        let id = decl.model.id.clone();
        let reg = Registration { decl, ctor };
        match self.index.get(&id) {
            Some(&i) => self.regs[i] = reg,
            None => {
                self.index.insert(id, self.regs.len());
                self.regs.push(reg);
            }
        }
    }

    fn resolve_decl(&self, decl: impl Into<NodeDecl>, kind: NodeKind) -> NodeDecl {
        let mut decl = decl.into();
        decl.model.kind = kind;
        decl.model.builtin = false;
        for (i, p) in decl.model.ports.iter().enumerate() {
            if decl.tags.get(i).copied().flatten().is_none() {
                if let Some(t) = self.types.get(&p.type_name) {
                    decl.tags[i] = Some(*t);
                }
            }
        }
        decl
    }

    /// Sets the options used by [`Factory::build`] (mode, limits).
    pub fn set_options(&mut self, options: BuildOptions) -> &mut Self {
        self.options = options;
        self
    }

    /// Sets only the mode.
    pub fn set_mode(&mut self, mode: Mode) -> &mut Self {
        self.options.mode = mode;
        self
    }

    /// The current build options.
    pub fn options(&self) -> &BuildOptions {
        &self.options
    }

    /// Registers a synchronous action; `make` creates one instance per node.
    pub fn register_sync_action<A, F>(&mut self, decl: impl Into<NodeDecl>, make: F) -> &mut Self
    where
        A: SyncAction,
        F: Fn(&NodeInit<'_>) -> A + 'static,
    {
        let decl = self.resolve_decl(decl, NodeKind::Action);
        self.insert(
            decl,
            Ctor::User(Box::new(move |i| Box::new(SyncAdaptor(make(i))))),
        );
        self
    }

    /// Registers a stateful action (`on_start/on_running/on_halted`).
    pub fn register_stateful_action<A, F>(
        &mut self,
        decl: impl Into<NodeDecl>,
        make: F,
    ) -> &mut Self
    where
        A: StatefulAction,
        F: Fn(&NodeInit<'_>) -> A + 'static,
    {
        let decl = self.resolve_decl(decl, NodeKind::Action);
        self.insert(
            decl,
            Ctor::User(Box::new(move |i| Box::new(StatefulAdaptor(make(i))))),
        );
        self
    }

    /// Registers a condition.
    pub fn register_condition<C, F>(&mut self, decl: impl Into<NodeDecl>, make: F) -> &mut Self
    where
        C: Condition,
        F: Fn(&NodeInit<'_>) -> C + 'static,
    {
        let decl = self.resolve_decl(decl, NodeKind::Condition);
        self.insert(
            decl,
            Ctor::User(Box::new(move |i| Box::new(ConditionAdaptor(make(i))))),
        );
        self
    }

    /// Registers a closure as a synchronous action (the closure is cloned
    /// for every node instance).
    pub fn register_simple_action<F>(&mut self, decl: impl Into<NodeDecl>, f: F) -> &mut Self
    where
        F: FnMut(&mut LeafCtx<'_>) -> Result<NodeStatus, NodeError> + Clone + 'static,
    {
        self.register_sync_action(decl, move |_| FnAction(f.clone()))
    }

    /// Registers a closure as a condition (cloned for every instance).
    pub fn register_simple_condition<F>(&mut self, decl: impl Into<NodeDecl>, f: F) -> &mut Self
    where
        F: FnMut(&mut LeafCtx<'_>) -> Result<bool, NodeError> + Clone + 'static,
    {
        self.register_condition(decl, move |_| FnCondition(f.clone()))
    }

    /// Makes an application port type known by name, so that models given
    /// as plain [`NodeModel`]s (e.g. loaded from JSON) get their literals
    /// checked at build time.
    pub fn register_port_type<T: PortValue>(&mut self) -> &mut Self {
        self.types
            .insert(T::TYPE_NAME.to_string(), TypeTag::of::<T>());
        self
    }

    /// Registers a scripting enum value (`registerScriptingEnum`).
    pub fn register_scripting_enum(&mut self, name: &str, value: i64) -> &mut Self {
        Rc::make_mut(&mut self.enums).insert(name.to_string(), value);
        self
    }

    /// The model of `id`, if registered.
    pub fn model(&self, id: &str) -> Option<&NodeModel> {
        self.index.get(id).map(|&i| &self.regs[i].decl.model)
    }

    /// Every registered model (built-ins first, `builtin = true`).
    pub fn manifest(&self) -> Manifest {
        Manifest {
            nodes: self.regs.iter().map(|r| r.decl.model.clone()).collect(),
        }
    }

    pub(crate) fn registration(&self, id: &str) -> Option<&Registration> {
        self.index.get(id).map(|&i| &self.regs[i])
    }

    pub(crate) fn ids(&self) -> impl Iterator<Item = &str> {
        self.regs.iter().map(|r| r.decl.model.id.as_str())
    }

    /// Builds the tree `tree_id` (or the main tree, spec §14.4) of `doc`
    /// with the factory's options.
    pub fn build(&self, doc: &Document, tree_id: Option<&str>) -> Result<Tree, BuildError> {
        build::build(self, doc, tree_id, &self.options)
    }

    /// Builds with explicit options.
    pub fn build_with(
        &self,
        doc: &Document,
        tree_id: Option<&str>,
        options: &BuildOptions,
    ) -> Result<Tree, BuildError> {
        build::build(self, doc, tree_id, options)
    }

    /// Parses `xml` and builds its main tree (convenience for tests and
    /// examples).
    pub fn build_from_text(&self, xml: &str) -> Result<Tree, crate::LoadError> {
        let doc = crate::parse::parse_str(xml)?;
        Ok(self.build(&doc, None)?)
    }
}

/// The registration table of every built-in node, under its exact BT.CPP
/// 4.10 ID. Aliases (strict mode only): `SequenceStar` →
/// `SequenceWithMemory`, `RetryUntilSuccesful` → `RetryUntilSuccessful`
/// (see `build.rs`).
fn builtin_table() -> Vec<(NodeDecl, BuiltinCtor)> {
    vec![
        // controls
        (c::sequence::decl(), c::sequence::build as BuiltinCtor),
        (c::async_sequence::decl(), c::async_sequence::build),
        (
            c::sequence_with_memory::decl(),
            c::sequence_with_memory::build,
        ),
        (c::fallback::decl(), c::fallback::build),
        (c::async_fallback::decl(), c::async_fallback::build),
        (c::reactive_sequence::decl(), c::reactive_sequence::build),
        (c::reactive_fallback::decl(), c::reactive_fallback::build),
        (c::parallel::decl(), c::parallel::build),
        (c::parallel_all::decl(), c::parallel_all::build),
        (c::if_then_else::decl(), c::if_then_else::build),
        (c::while_do_else::decl(), c::while_do_else::build),
        (c::try_catch::decl(), c::try_catch::build),
        (c::switch::decl::<2>(), c::switch::build::<2>),
        (c::switch::decl::<3>(), c::switch::build::<3>),
        (c::switch::decl::<4>(), c::switch::build::<4>),
        (c::switch::decl::<5>(), c::switch::build::<5>),
        (c::switch::decl::<6>(), c::switch::build::<6>),
        // decorators
        (d::inverter::decl(), d::inverter::build),
        (d::force_success::decl(), d::force_success::build),
        (d::force_failure::decl(), d::force_failure::build),
        (d::repeat::decl(), d::repeat::build),
        (
            d::retry_until_successful::decl(),
            d::retry_until_successful::build,
        ),
        (
            d::keep_running_until_failure::decl(),
            d::keep_running_until_failure::build,
        ),
        (d::delay::decl(), d::delay::build),
        (d::timeout::decl(), d::timeout::build),
        (d::run_once::decl(), d::run_once::build),
        (d::precondition::decl(), d::precondition::build),
        (d::sub_tree::decl(), d::sub_tree::build),
        (d::loop_int::decl(), d::loop_node::build::<i32>),
        (d::loop_bool::decl(), d::loop_node::build::<bool>),
        (d::loop_double::decl(), d::loop_node::build::<f64>),
        (d::loop_string::decl(), d::loop_node::build::<String>),
        (
            d::skip_unless_updated::decl(),
            d::skip_unless_updated::build,
        ),
        (d::wait_value_update::decl(), d::wait_value_update::build),
        // leaves
        (l::always_success::decl(), l::always_success::build),
        (l::always_failure::decl(), l::always_failure::build),
        (l::script::decl(), l::script::build),
        (l::set_blackboard::decl(), l::set_blackboard::build),
        (l::unset_blackboard::decl(), l::unset_blackboard::build),
        (l::sleep::decl(), l::sleep::build),
        (l::was_entry_updated::decl(), l::was_entry_updated::build),
        (l::script_condition::decl(), l::script_condition::build),
    ]
}
