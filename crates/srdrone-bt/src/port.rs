//! Typed port and node declarations. A [`NodeDecl`] is what an application
//! registers; it produces the plain-data [`NodeModel`] of the manifest and
//! keeps each port's run-time type so that literals are checked when a
//! tree is built.

use crate::manifest::{NodeKind, NodeModel, PortDirection, PortModel};
use crate::value::{builtin_tag, PortValue, TypeTag};

/// Declaration of one port: name, direction, type, and documentation.
#[derive(Debug, Clone)]
pub struct PortDecl {
    pub(crate) model: PortModel,
    pub(crate) tag: Option<TypeTag>,
}

impl PortDecl {
    fn new<T: PortValue>(name: &str, direction: PortDirection) -> PortDecl {
        let tag = TypeTag::of::<T>();
        PortDecl {
            model: PortModel {
                name: name.to_string(),
                direction,
                type_name: T::TYPE_NAME.to_string(),
                description: String::new(),
                default: None,
                unit: None,
                range: None,
                format: None,
            },
            tag: if tag.is_any() { None } else { Some(tag) },
        }
    }

    /// An input port of type `T` (use [`crate::Value`] for a generic port).
    pub fn input<T: PortValue>(name: &str) -> PortDecl {
        Self::new::<T>(name, PortDirection::Input)
    }

    /// An output port of type `T`.
    pub fn output<T: PortValue>(name: &str) -> PortDecl {
        Self::new::<T>(name, PortDirection::Output)
    }

    /// A bidirectional port of type `T`.
    pub fn inout<T: PortValue>(name: &str) -> PortDecl {
        Self::new::<T>(name, PortDirection::InOut)
    }

    /// Sets the description shown to planners.
    pub fn description(mut self, text: &str) -> PortDecl {
        self.model.description = text.to_string();
        self
    }

    /// Sets the default (port text, or `{key}` for outputs).
    pub fn default_value(mut self, text: impl Into<String>) -> PortDecl {
        self.model.default = Some(text.into());
        self
    }

    /// Sets the unit (`m`, `deg`, `m/s`, `ms`, …).
    pub fn unit(mut self, unit: &str) -> PortDecl {
        self.model.unit = Some(unit.to_string());
        self
    }

    /// Sets the inclusive valid range (per component for vector types).
    pub fn range(mut self, min: f64, max: f64) -> PortDecl {
        self.model.range = Some((min, max));
        self
    }

    /// Sets the value format, e.g. `x;y;z`.
    pub fn format(mut self, format: &str) -> PortDecl {
        self.model.format = Some(format.to_string());
        self
    }

    /// The manifest model of the port.
    pub fn model(&self) -> &PortModel {
        &self.model
    }
}

/// Declaration of a node type: ID, kind, description and ports.
#[derive(Debug, Clone)]
pub struct NodeDecl {
    pub(crate) model: NodeModel,
    pub(crate) tags: Vec<Option<TypeTag>>,
}

impl NodeDecl {
    /// A node of the given kind.
    pub fn new(id: &str, kind: NodeKind) -> NodeDecl {
        NodeDecl {
            model: NodeModel {
                id: id.to_string(),
                kind,
                description: String::new(),
                ports: Vec::new(),
                builtin: false,
            },
            tags: Vec::new(),
        }
    }

    /// An action leaf.
    pub fn action(id: &str) -> NodeDecl {
        Self::new(id, NodeKind::Action)
    }

    /// A condition leaf.
    pub fn condition(id: &str) -> NodeDecl {
        Self::new(id, NodeKind::Condition)
    }

    /// Sets the description shown to planners.
    pub fn description(mut self, text: &str) -> NodeDecl {
        self.model.description = text.to_string();
        self
    }

    /// Adds a port.
    pub fn port(mut self, port: PortDecl) -> NodeDecl {
        self.model.ports.push(port.model);
        self.tags.push(port.tag);
        self
    }

    /// The manifest model.
    pub fn model(&self) -> &NodeModel {
        &self.model
    }

    pub(crate) fn builtin(mut self) -> NodeDecl {
        self.model.builtin = true;
        self
    }
}

/// A plain model: port types are looked up among the built-in type names
/// (others are checked only at run time).
impl From<NodeModel> for NodeDecl {
    fn from(model: NodeModel) -> NodeDecl {
        let tags = model
            .ports
            .iter()
            .map(|p| builtin_tag(&p.type_name))
            .collect();
        NodeDecl { model, tags }
    }
}
