//! From the syntax tree to the checked [`Model`]: sections, names, families,
//! loops, elements and the structural checks (every coordinate connected and
//! with inertia, every input used). All errors of a declaration are collected
//! and returned together.
//!
//! This file holds the entry point, the sections and the declarations
//! (parameters, coordinates, inputs). Submodules: `lower` gives expressions
//! their meaning, `budget` bounds the loops before any is expanded,
//! `elements`, `outputs` and `structure` (connectivity, inertia, used
//! inputs, parameter roles) extend the same `Checker`, and `stand_in` is
//! what a declaration with errors still defines.

use std::collections::{BTreeSet, HashMap, HashSet};

use quote::ToTokens;
use syn::{Expr, Ident, Lit};

use crate::errors::Errors;
use crate::model::{Constraint, Declared, Element, Model, Output, Param, ParamValue, Role, Var};
use crate::parse::{self, DofKind, ElementItem, InputKind, ModelDecl, Section};
use crate::symbolic::{Poly, Symbol};
use lower::{Context, Entity, Lowerer, Scope};

/// Upper bound on family sizes and on the iterations of one loop, to keep expansion bounded.
const MAX_MEMBERS: i64 = 100_000;

/// A declaration with errors: the errors, and the stand-in model that is
/// generated in its place so that later uses do not fail as well.
pub struct Failed {
    pub errors: syn::Error,
    pub stand_in: Model,
}

/// Checks one declaration.
pub fn check(decl: &ModelDecl) -> Result<Model, Box<Failed>> {
    let mut cx = Checker {
        defaults_ok: true,
        ..Checker::default()
    };
    let sections = cx.sections(decl);
    for p in sections.params.iter().copied() {
        cx.param(p);
    }
    let mut dof_mass = Vec::new();
    for d in sections.dofs.iter().copied() {
        cx.dof(d, &mut dof_mass);
    }
    for i in sections.inputs.iter().copied() {
        cx.input(i);
    }
    cx.declare_outputs(&sections.outputs, &mut HashMap::new(), &[]);
    cx.loop_budget(&sections.elements, &sections.outputs);
    // the names an element item with errors mentions: its inputs count as
    // used, so that unused inputs are reported in this same pass
    let mut mentioned = BTreeSet::new();
    for item in &sections.elements {
        let before = cx.errors.count();
        cx.items(std::slice::from_ref(*item));
        if cx.over_budget || cx.errors.count() > before {
            mentions(item, &mut mentioned);
        }
    }
    // connectivity and inertia are only meaningful once every element is understood
    if cx.errors.count() == 0 {
        cx.structure(&dof_mass);
    }
    cx.inputs_used(&mentioned);
    let mut outputs = Vec::new();
    cx.output_items(&sections.outputs, &mut outputs, &mut BTreeSet::new());
    cx.assign_roles(&dof_mass, &outputs);
    let errors = std::mem::take(&mut cx.errors);
    if let Err(errors) = errors.finish() {
        let stand_in = cx.into_model(decl, Vec::new(), outputs).stand_in();
        return Err(Box::new(Failed { errors, stand_in }));
    }
    Ok(cx.into_model(decl, dof_mass, outputs))
}

#[derive(Default)]
struct Sections<'a> {
    params: Vec<&'a parse::ParamDecl>,
    dofs: Vec<&'a parse::DofDecl>,
    inputs: Vec<&'a parse::InputDecl>,
    elements: Vec<&'a ElementItem>,
    outputs: Vec<&'a parse::OutputItem>,
}

#[derive(Default)]
struct Checker {
    errors: Errors,
    scope: Scope,
    params: Vec<Param>,
    coords: Vec<Var>,
    disp_inputs: Vec<Var>,
    force_inputs: Vec<Var>,
    elements: Vec<Element>,
    /// Multi-term coefficients, for `validate()` (see [`Constraint`]).
    constraints: Vec<Constraint>,
    seen_constraints: HashSet<Poly>,
    /// Declarations of families so far: coordinates and inputs remember theirs.
    families: usize,
    /// Every default parsed: coefficients can be evaluated at the defaults.
    defaults_ok: bool,
    /// The loops would exceed their budget: none is expanded.
    over_budget: bool,
    declared: Vec<Declared>,
}

/// Every identifier written in `item` (arguments, ports, loop bounds).
fn mentions(item: &ElementItem, names: &mut BTreeSet<String>) {
    fn idents(tokens: proc_macro2::TokenStream, names: &mut BTreeSet<String>) {
        for tree in tokens {
            match tree {
                proc_macro2::TokenTree::Ident(i) => {
                    names.insert(i.to_string());
                }
                proc_macro2::TokenTree::Group(g) => idents(g.stream(), names),
                _ => {}
            }
        }
    }
    let expr = |e: &Expr, names: &mut BTreeSet<String>| idents(e.to_token_stream(), names);
    match item {
        ElementItem::Element(e) => {
            for a in &e.args {
                expr(a, names);
            }
            match &e.connection {
                parse::Connection::Between(a, b) => {
                    expr(a, names);
                    expr(b, names);
                }
                parse::Connection::On(a) | parse::Connection::At(_, a) => expr(a, names),
            }
        }
        ElementItem::For(l) => {
            expr(&l.header.range, names);
            for inner in &l.body {
                mentions(inner, names);
            }
        }
    }
}

/// The text of the doc comments among `attrs`, joined into one line.
fn doc_text(attrs: &[syn::Attribute]) -> String {
    let lines: Vec<String> = attrs
        .iter()
        .filter(|a| a.path().is_ident("doc"))
        .filter_map(|a| match &a.meta {
            syn::Meta::NameValue(nv) => match &nv.value {
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }) => Some(s.value().trim().to_string()),
                _ => None,
            },
            _ => None,
        })
        .collect();
    lines.join(" ").trim().to_string()
}

impl Checker {
    /// The variables of a declaration `name` or `name[len]`; a family's
    /// members remember their declaration, for one report per declaration.
    fn vars(&mut self, name: &Ident, len: Option<usize>) -> Vec<Var> {
        let (base, span) = (name.to_string(), name.span());
        let var = |name, family| Var {
            name,
            base: base.clone(),
            family,
            span,
        };
        let Some(n) = len else {
            return vec![var(base.clone(), None)];
        };
        let family = self.families;
        self.families += 1;
        (0..n)
            .map(|i| var(format!("{base}[{i}]"), Some((family, i))))
            .collect()
    }

    fn lowerer(&mut self, context: Context, what: String) -> Lowerer<'_> {
        Lowerer {
            scope: &self.scope,
            context,
            what,
            errors: &mut self.errors,
        }
    }

    fn sections<'a>(&mut self, decl: &'a ModelDecl) -> Sections<'a> {
        let mut out = Sections::default();
        let mut seen: HashMap<&'static str, ()> = HashMap::new();
        for section in &decl.sections {
            match section {
                Section::Params(_, v) => out.params.extend(v),
                Section::Dofs(_, v) => out.dofs.extend(v),
                Section::Inputs(_, v) => out.inputs.extend(v),
                Section::Elements(_, v) => out.elements.extend(v),
                Section::Outputs(_, v) => out.outputs.extend(v),
            }
            let (name, span) = section.keyword();
            if seen.insert(name, ()).is_some() {
                self.errors.at_span(
                    span,
                    format!("duplicate section `{name}`: merge the two into one"),
                );
            }
        }
        if decl.sections.is_empty() {
            self.errors.at(
                &decl.name,
                format!(
                    "model `{}` is empty: declare at least `dofs` and `elements`",
                    decl.name
                ),
            );
            return out;
        }
        for required in ["dofs", "elements"] {
            if !seen.contains_key(required) {
                self.errors.at(
                    &decl.name,
                    format!("model `{}`: missing section `{required}`", decl.name),
                );
            }
        }
        if seen.contains_key("dofs") && out.dofs.is_empty() {
            self.errors.at(
                &decl.name,
                format!("model `{}` has no coordinates", decl.name),
            );
        }
        out
    }

    fn declare(&mut self, name: &Ident, entity: Entity) -> bool {
        let key = name.to_string();
        if let Some(previous) = self.scope.names.get(&key) {
            let previous = previous.describe();
            self.errors.at(
                name,
                format!("duplicate name `{key}`: already declared as {previous}"),
            );
            return false;
        }
        self.scope.names.insert(key, entity);
        true
    }

    /// The value of a default, or the message for why it has none; `expected`
    /// says what a default may be where this one stands.
    fn default_value(expr: &Expr, expected: &str) -> Result<f64, String> {
        let (negative, inner) = match expr {
            Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => (true, &*u.expr),
            other => (false, other),
        };
        let value = match inner {
            Expr::Lit(syn::ExprLit {
                lit: Lit::Float(f), ..
            }) => f.base10_parse::<f64>().ok(),
            Expr::Lit(syn::ExprLit {
                lit: Lit::Int(i), ..
            }) => i.base10_parse::<f64>().ok(),
            _ => None,
        }
        .ok_or_else(|| format!("non-numeric default, expected {expected}"))?;
        // `1e400` parses to infinity, which has no literal to generate
        if !value.is_finite() {
            return Err("default out of the range of `f64`".to_string());
        }
        // `1e-400` parses to zero and `1e-310` to a subnormal: either is a
        // different number than the one written
        if value == 0.0 && has_nonzero_digit(inner) {
            return Err("default underflows to zero in `f64`".to_string());
        }
        if value != 0.0 && !value.is_normal() {
            return Err("default is subnormal in `f64` and loses its precision".to_string());
        }
        Ok(if negative { -value } else { value })
    }

    fn param(&mut self, decl: &parse::ParamDecl) {
        let name = &decl.name;
        let value = match &decl.value {
            Expr::Array(arr) => {
                let values: Vec<Result<f64, String>> = arr
                    .elems
                    .iter()
                    .map(|e| Self::default_value(e, "a number"))
                    .collect();
                let bad = arr
                    .elems
                    .iter()
                    .zip(&values)
                    .find_map(|(e, v)| v.as_ref().err().map(|m| (e, m)));
                if let Some((bad, message)) = bad {
                    self.errors
                        .at(bad, format!("parameter `{name}`: {message}"));
                    self.defaults_ok = false;
                    // keep the shape so later uses are checked as array uses
                    Some(ParamValue::Array(vec![0.0; values.len()]))
                } else if values.is_empty() {
                    self.errors
                        .at(arr, format!("parameter `{name}`: empty array"));
                    None
                } else {
                    Some(ParamValue::Array(values.into_iter().flatten().collect()))
                }
            }
            other => match Self::default_value(other, "a number or an array of numbers") {
                Ok(v) => Some(ParamValue::Scalar(v)),
                Err(message) => {
                    self.errors
                        .at(other, format!("parameter `{name}`: {message}"));
                    None
                }
            },
        };
        // a default with an error still declares the parameter (its uses are
        // checked, the stand-in has its field); nothing is evaluated at it
        let value = value.unwrap_or_else(|| {
            self.defaults_ok = false;
            ParamValue::Scalar(0.0)
        });
        let len = match &value {
            ParamValue::Scalar(_) => None,
            ParamValue::Array(v) => Some(v.len()),
        };
        let index = self.params.len();
        if self.declare(&decl.name, Entity::Param { index, len }) {
            self.params.push(Param {
                attrs: decl.attrs.clone(),
                name: decl.name.clone(),
                value,
                role: Role::Finite,
            });
        }
    }

    fn family_size(&mut self, name: &Ident, family: Option<&Expr>) -> Option<Option<usize>> {
        let Some(size) = family else {
            return Some(None);
        };
        let what = format!("family `{name}`");
        let n = self.lowerer(Context::Coefficient, what).integer(size)?;
        if !(1..=MAX_MEMBERS).contains(&n) {
            self.errors.at(
                size,
                format!("family `{name}`: size must be between 1 and {MAX_MEMBERS}"),
            );
            return None;
        }
        usize::try_from(n).ok().map(Some)
    }

    fn dof(&mut self, decl: &parse::DofDecl, dof_mass: &mut Vec<Option<Poly>>) {
        let Some(len) = self.family_size(&decl.name, decl.family.as_ref()) else {
            return;
        };
        let first = self.coords.len();
        if !self.declare(&decl.name, Entity::Coord { first, len }) {
            return;
        }
        let what = format!("dof `{}`", decl.name);
        let masses: Vec<Option<Poly>> = match &decl.kind {
            DofKind::Coordinate => vec![None; len.unwrap_or(1)],
            DofKind::Mass(e) | DofKind::Inertia(e) => self.dof_coefficient(e, len, what),
        };
        self.remember("coordinate", &decl.name, len, &decl.docs);
        let vars = self.vars(&decl.name, len);
        self.coords.extend(vars);
        dof_mass.extend(masses);
    }

    /// The mass of each member; an array parameter of the family's length gives each its own.
    fn dof_coefficient(&mut self, e: &Expr, len: Option<usize>, what: String) -> Vec<Option<Poly>> {
        let members = len.unwrap_or(1);
        if let (Some(n), Expr::Path(p)) = (len, e)
            && let Some(ident) = p.path.get_ident()
            && let Some(Entity::Param {
                index,
                len: Some(m),
            }) = self.scope.names.get(&ident.to_string()).copied()
        {
            if m == n {
                return (0..n)
                    .map(|i| {
                        Some(Poly::symbol(Symbol {
                            param: index,
                            index: Some(i),
                        }))
                    })
                    .collect();
            }
            self.errors.at(
                e,
                format!("{what}: array parameter `{ident}` has length {m}, the family {n}"),
            );
            return vec![None; n];
        }
        let poly = self.coefficient(e, what);
        vec![poly; members]
    }

    /// Whether every coefficient of `lin` is finite at the defaults (a
    /// divisor whose default is zero is not); true when the defaults did not
    /// all parse, which is reported on its own.
    fn finite_at_defaults(&self, lin: &crate::linear::Linear) -> bool {
        let params = &self.params;
        !self.defaults_ok
            || lin
                .values()
                .all(|p| p.eval(|s| crate::model::default_of(params, s)).is_finite())
    }

    /// A coefficient: a parameter expression that must be positive. A sign
    /// fixed by its form (`-k`, `0`) is an error; so is a value at the
    /// defaults that is not positive (`m1 - m2` with `m1 < m2`). A sum is
    /// kept for `validate()`, since the signs of its parameters do not fix its own.
    fn coefficient(&mut self, e: &Expr, what: String) -> Option<Poly> {
        let lin = self.lowerer(Context::Coefficient, what.clone()).lower(e)?;
        let poly = lin.constant;
        let negative = match poly.as_term() {
            Some((_, c)) => c.is_negative(),
            None => poly.is_zero(),
        };
        if negative {
            self.errors
                .at(e, format!("{what}: coefficient must be positive"));
            return None;
        }
        if self.defaults_ok {
            let params = &self.params;
            let value = poly.eval(|s| crate::model::default_of(params, s));
            if !value.is_finite() {
                self.errors.at(
                    e,
                    format!("{what}: coefficient is not finite at the defaults"),
                );
                return None;
            }
            if value <= 0.0 {
                self.errors.at(
                    e,
                    format!("{what}: coefficient must be positive, it is {value} at the defaults"),
                );
                return None;
            }
        }
        if poly.terms().count() > 1 && self.seen_constraints.insert(poly.clone()) {
            self.constraints.push(Constraint { expr: poly.clone() });
        }
        Some(poly)
    }

    fn input(&mut self, decl: &parse::InputDecl) {
        let Some(len) = self.family_size(&decl.name, decl.family.as_ref()) else {
            return;
        };
        let list = match decl.kind {
            InputKind::Displacement => &self.disp_inputs,
            InputKind::Force => &self.force_inputs,
        };
        let first = list.len();
        let entity = match decl.kind {
            InputKind::Displacement => Entity::DispInput { first, len },
            InputKind::Force => Entity::ForceInput { first, len },
        };
        if !self.declare(&decl.name, entity) {
            return;
        }
        let kind = match decl.kind {
            InputKind::Displacement => "displacement input",
            InputKind::Force => "force input",
        };
        self.remember(kind, &decl.name, len, &decl.docs);
        let vars = self.vars(&decl.name, len);
        match decl.kind {
            InputKind::Displacement => self.disp_inputs.extend(vars),
            InputKind::Force => self.force_inputs.extend(vars),
        }
    }

    fn remember(
        &mut self,
        kind: &'static str,
        name: &Ident,
        len: Option<usize>,
        docs: &[syn::Attribute],
    ) {
        let name = match len {
            Some(n) => format!("{name}[{n}]"),
            None => name.to_string(),
        };
        self.declared.push(Declared {
            kind,
            name,
            doc: doc_text(docs),
        });
    }
}

impl Checker {
    /// The checked model from what the checker collected.
    pub(super) fn into_model(
        self,
        decl: &ModelDecl,
        dof_mass: Vec<Option<Poly>>,
        outputs: Vec<Output>,
    ) -> Model {
        Model {
            attrs: decl.attrs.clone(),
            vis: decl.vis.clone(),
            name: decl.name.clone(),
            params: self.params,
            coords: self.coords,
            dof_mass,
            disp_inputs: self.disp_inputs,
            force_inputs: self.force_inputs,
            elements: self.elements,
            outputs,
            constraints: self.constraints,
            declared: self.declared,
        }
    }
}

/// Whether a numeric literal (under an optional sign) has a nonzero digit
/// in its mantissa: `1e-400` has, `0.0e5` has not.
fn has_nonzero_digit(literal: &Expr) -> bool {
    let digits = match literal {
        Expr::Lit(syn::ExprLit {
            lit: Lit::Float(f), ..
        }) => f.base10_digits().to_string(),
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(i), ..
        }) => i.base10_digits().to_string(),
        _ => return false,
    };
    let mantissa = match digits.find(['e', 'E']) {
        Some(at) => &digits[..at],
        None => &digits,
    };
    mantissa.chars().any(|c| matches!(c, '1'..='9'))
}

mod budget;
mod elements;
pub mod lower;
mod outputs;
mod stand_in;
mod structure;
#[cfg(test)]
mod tests;
