//! The checked model: every name resolved, every loop unrolled, every port a
//! linear form with polynomial coefficients. Spans of the declaration are
//! kept for the code generator (`quote_spanned!`) and the docs.

use std::collections::BTreeMap;

use proc_macro2::Span;
use syn::{Attribute, Ident, Visibility};

use crate::symbolic::Poly;

/// What the generated `validate()` demands of a parameter, derived from where it is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Role {
    /// Used only in ports (lever arms, ratios) or not at all: must be finite.
    Finite,
    /// Used as a divisor (`theta/l`) and not as a coefficient: must be finite and nonzero.
    NonZero,
    /// Used as a mass, inertia, stiffness or damping: must be positive and finite.
    Positive,
}

/// A parameter's declared default: a number or an array of numbers.
pub enum ParamValue {
    Scalar(f64),
    Array(Vec<f64>),
}

/// A parameter: a field of the generated struct.
pub struct Param {
    pub attrs: Vec<Attribute>,
    pub name: Ident,
    pub value: ParamValue,
    pub role: Role,
}

/// A coordinate, a displacement input or a force input (families are expanded).
pub struct Var {
    /// Display name: `u1`, `ywheel[3]`.
    pub name: String,
    pub span: Span,
}

/// A signal an output or port may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Signal {
    /// Coordinate `q[i]`.
    Q(usize),
    /// Velocity `q'[i]`.
    V(usize),
    /// Acceleration `q''[i]`.
    A(usize),
    /// Displacement input `w[i]`.
    W(usize),
    /// Rate of a displacement input `w'[i]`.
    Wd(usize),
    /// Force input `u[i]`.
    U(usize),
}

/// A linear combination of signals with polynomial coefficients.
pub type Linear = BTreeMap<Signal, Poly>;

/// An element with its coefficients (a force element: the index of its input).
#[derive(Debug, Clone)]
pub enum ElementKind {
    Spring(Poly),
    Damper(Poly),
    SpringDamper(Poly, Poly),
    Force(usize),
    PointMass(Poly),
}

/// An element and where it acts.
pub struct Element {
    pub kind: ElementKind,
    /// The deflection `d = g'q + h'w` (first port minus second); for a point mass, its port.
    pub port: Linear,
}

/// An output: a linear combination of signals.
pub struct Output {
    /// Display name: `travel`, `wheel_travel[3]`.
    pub name: String,
    pub expr: Linear,
}

/// A declaration as the docs list it: a coordinate, input or output (family) with its doc comment.
pub struct Declared {
    pub kind: &'static str,
    pub name: String,
    pub doc: String,
}

/// A checked declaration, ready to assemble.
pub struct Model {
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
    pub params: Vec<Param>,
    pub coords: Vec<Var>,
    /// Mass or inertia declared on each coordinate (`None` for `coordinate`).
    pub dof_mass: Vec<Option<Poly>>,
    pub disp_inputs: Vec<Var>,
    pub force_inputs: Vec<Var>,
    pub elements: Vec<Element>,
    pub outputs: Vec<Output>,
    pub declared: Vec<Declared>,
}

impl Model {
    pub fn n(&self) -> usize {
        self.coords.len()
    }

    pub fn n_w(&self) -> usize {
        self.disp_inputs.len()
    }

    pub fn n_u(&self) -> usize {
        self.force_inputs.len()
    }

    pub fn n_y(&self) -> usize {
        self.outputs.len()
    }

    /// Name of a symbol as written (`ks`, `l[2]`).
    pub fn symbol_name(&self, s: crate::symbolic::Symbol) -> String {
        let base = self
            .params
            .get(s.param)
            .map(|p| p.name.to_string())
            .unwrap_or_default();
        match s.element {
            Some(i) => format!("{base}[{i}]"),
            None => base,
        }
    }
}
