//! The checked model: every name resolved, every loop unrolled, every port a
//! linear form with polynomial coefficients. Spans of the declaration are
//! kept for the code generator (`quote_spanned!`) and the docs.

use proc_macro2::{Punct, Spacing, Span, TokenStream};
use quote::{ToTokens, TokenStreamExt};
use syn::{Attribute, Ident, Visibility};

pub use crate::element::ElementKind;
use crate::linear::Linear;
use crate::symbolic::{Poly, Symbol};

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
    /// The declared name: `u1`, `ywheel`.
    pub base: String,
    /// For a family member: the index of the family's declaration and its member index.
    pub family: Option<(usize, usize)>,
    pub span: Span,
}

/// A stretch of the declaration that an error spans, from its first token to
/// its last (`syn::Error::new_spanned` of it underlines the whole stretch).
#[derive(Debug, Clone, Copy)]
pub struct Site {
    pub first: Span,
    pub last: Span,
}

impl Site {
    /// A stretch of one token.
    pub fn at(span: Span) -> Site {
        Site {
            first: span,
            last: span,
        }
    }

    /// The stretch `tokens` cover.
    pub fn of(tokens: &dyn ToTokens) -> Site {
        let mut spans = tokens.to_token_stream().into_iter().map(|t| t.span());
        let first = spans.next().unwrap_or_else(Span::call_site);
        Site {
            first,
            last: spans.last().unwrap_or(first),
        }
    }
}

impl ToTokens for Site {
    fn to_tokens(&self, tokens: &mut TokenStream) {
        // two placeholder tokens carrying the ends: only their spans are read
        for span in [self.first, self.last] {
            let mut p = Punct::new('~', Spacing::Alone);
            p.set_span(span);
            tokens.append(p);
        }
    }
}

/// An element and where it acts.
pub struct Element {
    pub kind: ElementKind,
    /// The deflection `d = g'q + h'w` (first port minus second); for a point mass, its port.
    pub deflection: Linear,
    /// The element as written, from its label or keyword to its `;`.
    pub site: Site,
    /// The element as messages name it: `spring`, ``spring `tyre` ``.
    pub what: String,
    /// Its label as outputs name it (`tyre`, `tyre[2]`), if it has one.
    pub label: Option<String>,
}

/// An end-stop as the generated code lists it ([`Model::end_stops`]).
pub struct EndStopDecl<'a> {
    pub name: String,
    pub element: &'a Element,
    /// `[k, c, lower, upper]`.
    pub coefficients: [&'a Poly; 4],
}

/// An output: a linear combination of signals.
pub struct Output {
    /// Display name: `travel`, `wheel_travel[3]`.
    pub name: String,
    pub expr: Linear,
    /// The output as written, from its name to the end of its expression.
    pub site: Site,
}

/// A coefficient that must be positive but is an expression rather than one
/// parameter (`m1 - m2`, `k*l`): the parameters' roles do not cover its
/// sign, so the generated `validate()` evaluates it.
pub struct Constraint {
    pub expr: Poly,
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
    /// Coefficient expressions `validate()` checks for sign, each once.
    pub constraints: Vec<Constraint>,
    pub declared: Vec<Declared>,
}

/// The value of symbol `s` of `params` at the declared defaults.
///
/// # Panics
///
/// When `s` is not one of `params` or its shape disagrees with its
/// parameter's: the checker makes symbols only from declared parameters and
/// indexes exactly the array parameters, within their length.
pub fn default_of(params: &[Param], s: Symbol) -> f64 {
    let param = params
        .get(s.param)
        .expect("every symbol refers to a declared parameter");
    match (&param.value, s.index) {
        (ParamValue::Scalar(v), None) => *v,
        (ParamValue::Array(vs), Some(i)) => *vs
            .get(i)
            .expect("array indices are checked against the length"),
        _ => unreachable!("a symbol is indexed exactly when its parameter is an array"),
    }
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

    /// The parameter a symbol refers to.
    ///
    /// # Panics
    ///
    /// When the symbol is not one of this model's: symbols are only made
    /// from the parameters the checker declared.
    pub fn param(&self, s: Symbol) -> &Param {
        self.params
            .get(s.param)
            .expect("every symbol refers to a declared parameter")
    }

    /// Every symbol a matrix entry may depend on, in declaration order: each
    /// scalar parameter, each member of an array parameter (the generated
    /// `PARAMETERS`).
    pub fn parameter_symbols(&self) -> Vec<Symbol> {
        self.params
            .iter()
            .enumerate()
            .flat_map(|(param, p)| match &p.value {
                ParamValue::Scalar(_) => vec![Symbol { param, index: None }],
                ParamValue::Array(vs) => (0..vs.len())
                    .map(|i| Symbol {
                        param,
                        index: Some(i),
                    })
                    .collect(),
            })
            .collect()
    }

    /// The end-stops, in declaration order: each with its name (its label,
    /// or `endstop[i]` for the `i`-th stop when it has none), its element and
    /// its stiffness, damping and lower and upper clearances.
    pub fn end_stops(&self) -> Vec<EndStopDecl<'_>> {
        self.elements
            .iter()
            .filter_map(|e| match &e.kind {
                ElementKind::EndStop { k, c, lower, upper } => Some((e, [k, c, lower, upper])),
                _ => None,
            })
            .enumerate()
            .map(|(i, (element, coefficients))| EndStopDecl {
                name: element
                    .label
                    .clone()
                    .unwrap_or_else(|| format!("endstop[{i}]")),
                element,
                coefficients,
            })
            .collect()
    }

    /// Name of a symbol as written (`ks`, `l[2]`).
    pub fn symbol_name(&self, s: Symbol) -> String {
        let base = &self.param(s).name;
        match s.index {
            Some(i) => format!("{base}[{i}]"),
            None => base.to_string(),
        }
    }
}
