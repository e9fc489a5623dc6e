//! Meaning of expressions: coefficients, ports, outputs and indices.
//!
//! An expression lowers to an [`Affine`] form: a linear combination of
//! signals (coordinates, inputs and their rates) plus a constant, both with
//! polynomial coefficients in the parameters. Products of two signals are
//! rejected here, so everything downstream is linear by construction.

use std::collections::HashMap;

use quote::ToTokens;
use syn::{BinOp, Expr, Ident, Lit, UnOp};

use crate::errors::{Errors, suggestion};
use crate::linear::{Affine, Signal};
use crate::symbolic::{OVERFLOW, Overflow, Poly, Rational, Symbol};

/// The expression of the `i`-th member of a family (or of a scalar, `i == 0`).
type Member = Box<dyn Fn(usize) -> Affine>;

/// What a name in scope refers to. Families record their first member and size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Entity {
    Param { index: usize, len: Option<usize> },
    Coord { first: usize, len: Option<usize> },
    DispInput { first: usize, len: Option<usize> },
    ForceInput { first: usize, len: Option<usize> },
    Output,
    Label,
}

impl Entity {
    pub fn describe(self) -> &'static str {
        match self {
            Entity::Param { .. } => "a parameter",
            Entity::Coord { .. } => "a coordinate",
            Entity::DispInput { .. } => "a displacement input",
            Entity::ForceInput { .. } => "a force input",
            Entity::Output => "an output",
            Entity::Label => "an element label",
        }
    }
}

/// Where an expression stands, which decides what it may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// A mass, stiffness or damping coefficient: parameters and numbers only.
    Coefficient,
    /// A port: coordinates and displacement inputs with parameter coefficients.
    Port,
    /// An output: any signal, `vel`, `acc`, `deflection`, `force`.
    Output,
}

/// A labelled element as outputs see it: its deflection and its force.
#[derive(Clone)]
pub struct LabelTarget {
    pub deflection: Option<Affine>,
    pub force: Option<Affine>,
}

/// Names in scope while lowering.
#[derive(Default)]
pub struct Scope {
    /// Every declared name: parameters, coordinates, inputs, outputs, labels.
    pub names: HashMap<String, Entity>,
    /// The loop variables bound at this point, innermost last, with their values.
    pub loop_vars: Vec<(String, i64)>,
    /// Labels: name -> member index (`None` for a plain label) -> target.
    pub labels: HashMap<String, HashMap<Option<i64>, LabelTarget>>,
}

/// One lowering job: the scope, the context, and a phrase naming the construct for messages.
pub struct Lowerer<'a> {
    pub scope: &'a Scope,
    pub context: Context,
    pub what: String,
    pub errors: &'a mut Errors,
}

/// The identifier an expression consists of (`k`, `vel`), or `""` for
/// anything else, which then matches no name in scope.
fn plain_name(expr: &Expr) -> String {
    match expr {
        Expr::Path(p) if p.qself.is_none() => p
            .path
            .get_ident()
            .map(|i| i.to_string())
            .unwrap_or_default(),
        _ => String::new(),
    }
}

impl Lowerer<'_> {
    fn err(&mut self, tokens: &dyn ToTokens, message: impl std::fmt::Display) {
        let what = self.what.clone();
        self.errors.at(tokens, format!("{what}: {message}"));
    }

    fn loop_suffix(&self) -> String {
        if self.scope.loop_vars.is_empty() {
            String::new()
        } else {
            let vars: Vec<String> = self
                .scope
                .loop_vars
                .iter()
                .map(|(n, v)| format!("{n} = {v}"))
                .collect();
            format!(" (at {})", vars.join(", "))
        }
    }

    /// Lowers `expr`; `None` after reporting an error.
    pub fn lower(&mut self, expr: &Expr) -> Option<Affine> {
        match expr {
            Expr::Lit(lit) => self
                .literal(&lit.lit)
                .map(|r| Affine::constant(Poly::constant(r))),
            Expr::Paren(p) => self.lower(&p.expr),
            Expr::Group(g) => self.lower(&g.expr),
            Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => self.lower(&u.expr).map(|l| l.neg()),
            Expr::Binary(b) => self.binary(b),
            Expr::Path(_) => self.name(expr, None),
            Expr::Index(ix) => self.name(&ix.expr, Some(&ix.index)),
            Expr::Call(call) => self.call(call),
            _ => {
                self.err(
                    expr,
                    "unsupported expression: expected numbers, names, `+`, `-`, `*`, `/`",
                );
                None
            }
        }
    }

    fn literal(&mut self, lit: &Lit) -> Option<Rational> {
        let text = match lit {
            Lit::Int(i) => i.base10_digits().to_string(),
            Lit::Float(f) => f.base10_digits().to_string(),
            _ => {
                self.err(lit, "expected a number");
                return None;
            }
        };
        let r = Rational::parse_decimal(&text);
        if r.is_none() {
            self.err(lit, "number out of the exactly representable range");
        }
        r
    }

    fn binary(&mut self, b: &syn::ExprBinary) -> Option<Affine> {
        let lhs = self.lower(&b.left);
        let rhs = self.lower(&b.right);
        let (lhs, rhs) = (lhs?, rhs?);
        let result = match b.op {
            BinOp::Add(_) => lhs.add(&rhs),
            BinOp::Sub(_) => lhs.add(&rhs.neg()),
            BinOp::Mul(_) => {
                if !lhs.is_constant() && !rhs.is_constant() {
                    self.err(b, "nonlinear term: product of two coordinates or inputs");
                    return None;
                }
                if lhs.is_constant() {
                    rhs.scale(&lhs.constant)
                } else {
                    lhs.scale(&rhs.constant)
                }
            }
            BinOp::Div(_) => {
                if !rhs.is_constant() {
                    self.err(
                        &b.right,
                        "nonlinear term: division by a coordinate or input",
                    );
                    return None;
                }
                if rhs.constant.is_zero() {
                    self.err(&b.right, "division by zero");
                    return None;
                }
                match Poly::constant(Rational::ONE).div(&rhs.constant) {
                    Ok(Some(recip)) => lhs.scale(&recip),
                    Ok(None) => {
                        self.err(
                            &b.right,
                            "division by a sum is not supported; divide by a product of parameters and numbers",
                        );
                        return None;
                    }
                    Err(e) => Err(e),
                }
            }
            _ => {
                self.err(&b.op, "unsupported operator: expected `+`, `-`, `*` or `/`");
                return None;
            }
        };
        match result {
            Ok(l) => Some(l),
            Err(Overflow) => {
                self.err(b, OVERFLOW);
                None
            }
        }
    }

    /// Evaluates an integer expression of loop variables (an index or a bound).
    pub fn integer(&mut self, expr: &Expr) -> Option<i64> {
        match expr {
            Expr::Lit(syn::ExprLit {
                lit: Lit::Int(i), ..
            }) => match i.base10_parse::<i64>() {
                Ok(v) => Some(v),
                Err(_) => {
                    self.err(i, "integer out of range");
                    None
                }
            },
            Expr::Paren(p) => self.integer(&p.expr),
            Expr::Group(g) => self.integer(&g.expr),
            Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => {
                let v = self.integer(&u.expr)?;
                let negated = v.checked_neg();
                if negated.is_none() {
                    self.err(expr, "integer overflow");
                }
                negated
            }
            Expr::Path(_) => {
                let name = plain_name(expr);
                match self.scope.loop_vars.iter().rev().find(|(n, _)| *n == name) {
                    Some((_, v)) => Some(*v),
                    None => {
                        self.err(expr, format!("`{}` is not a loop variable; an index must be an integer expression of loop variables", expr.to_token_stream()));
                        None
                    }
                }
            }
            Expr::Binary(b) => {
                let l = self.integer(&b.left);
                let r = self.integer(&b.right);
                let (l, r) = (l?, r?);
                let v = match b.op {
                    BinOp::Add(_) => l.checked_add(r),
                    BinOp::Sub(_) => l.checked_sub(r),
                    BinOp::Mul(_) => l.checked_mul(r),
                    _ => {
                        self.err(
                            &b.op,
                            "unsupported operator in an index: expected `+`, `-` or `*`",
                        );
                        return None;
                    }
                };
                if v.is_none() {
                    self.err(expr, "integer overflow");
                }
                v
            }
            _ => {
                self.err(expr, "expected an integer expression of loop variables");
                None
            }
        }
    }

    /// Resolves `base` or `base[index]`.
    fn name(&mut self, base: &Expr, index: Option<&Expr>) -> Option<Affine> {
        let ident = match base {
            Expr::Path(p) if p.qself.is_none() => p.path.get_ident().cloned(),
            _ => None,
        };
        let Some(ident) = ident else {
            self.err(base, "expected a name");
            return None;
        };
        let name = ident.to_string();
        if index.is_none()
            && let Some((_, v)) = self.scope.loop_vars.iter().rev().find(|(n, _)| *n == name)
        {
            return Some(Affine::constant(Poly::constant(Rational::integer(*v))));
        }
        let Some(entity) = self.scope.names.get(&name).copied() else {
            let what = match self.context {
                Context::Coefficient => format!("unknown parameter `{name}`"),
                Context::Port | Context::Output => {
                    format!("unknown name `{name}`: not a coordinate, parameter or input")
                }
            };
            let hint = suggestion(&name, self.names_allowed_here());
            self.err(&ident, format!("{what}{hint}"));
            return None;
        };
        let (len, member) = self.member_of(entity, &ident)?;
        let i = self.member_index(entity, &ident, len, index)?;
        Some(member(i))
    }

    /// The names that may stand in this context: the candidates of a hint.
    fn names_allowed_here(&self) -> Vec<&str> {
        let context = self.context;
        let entities = self.scope.names.iter().filter(move |(_, e)| match e {
            Entity::Param { .. } => true,
            Entity::Coord { .. } | Entity::DispInput { .. } => context != Context::Coefficient,
            Entity::ForceInput { .. } => context == Context::Output,
            Entity::Output | Entity::Label => false,
        });
        let loop_vars = self.scope.loop_vars.iter().map(|(n, _)| n.as_str());
        entities.map(|(n, _)| n.as_str()).chain(loop_vars).collect()
    }

    /// The family size of `entity` and the expression of its `i`-th member
    /// (its only one for a scalar), if `entity` may stand in this context.
    fn member_of(&mut self, entity: Entity, ident: &Ident) -> Option<(Option<usize>, Member)> {
        let context = self.context;
        let resolved: (Option<usize>, Member) = match entity {
            Entity::Param { index: p, len } => (
                len,
                Box::new(move |i| {
                    let index = len.map(|_| i);
                    Affine::constant(Poly::symbol(Symbol { param: p, index }))
                }),
            ),
            Entity::Coord { first, len } if context != Context::Coefficient => {
                (len, Box::new(move |i| Affine::signal(Signal::Q(first + i))))
            }
            Entity::DispInput { first, len } if context != Context::Coefficient => {
                (len, Box::new(move |i| Affine::signal(Signal::W(first + i))))
            }
            Entity::ForceInput { first, len } if context == Context::Output => {
                (len, Box::new(move |i| Affine::signal(Signal::U(first + i))))
            }
            Entity::ForceInput { .. } if context == Context::Port => {
                self.err(ident, format!("`{ident}` is a force input; a port holds coordinates and displacement inputs, apply forces with `force({ident}) on ...`"));
                return None;
            }
            other => {
                let expected = match context {
                    Context::Coefficient => "a parameter",
                    Context::Port => "a coordinate or a displacement input",
                    Context::Output => {
                        "a coordinate, an input or a label inside `deflection(..)`/`force(..)`"
                    }
                };
                self.err(
                    ident,
                    format!("`{ident}` is {}, expected {expected}", other.describe()),
                );
                return None;
            }
        };
        Some(resolved)
    }

    /// Which member `index` selects of a family of `len` (`None`: a scalar,
    /// which must not be indexed), checked against the family's size.
    fn member_index(
        &mut self,
        entity: Entity,
        ident: &Ident,
        len: Option<usize>,
        index: Option<&Expr>,
    ) -> Option<usize> {
        match (len, index) {
            (None, None) => Some(0),
            (Some(_), None) => {
                let kind = if matches!(entity, Entity::Param { .. }) {
                    "array parameter"
                } else {
                    "family"
                };
                self.err(
                    ident,
                    format!("{kind} `{ident}` used without an index: write `{ident}[i]`"),
                );
                None
            }
            (None, Some(ix)) => {
                self.err(
                    ix,
                    format!("`{ident}` is not an array or a family; it cannot be indexed"),
                );
                None
            }
            (Some(n), Some(ix)) => {
                let i = self.integer(ix)?;
                match usize::try_from(i) {
                    Ok(u) if u < n => Some(u),
                    _ => {
                        let suffix = self.loop_suffix();
                        self.err(
                            ix,
                            format!("index {i} out of range for `{ident}` of length {n}{suffix}"),
                        );
                        None
                    }
                }
            }
        }
    }

    fn call(&mut self, call: &syn::ExprCall) -> Option<Affine> {
        let func = plain_name(&call.func);
        if self.context != Context::Output {
            self.err(call, "function calls are only allowed in outputs");
            return None;
        }
        let arg = match call.args.first() {
            Some(arg) if call.args.len() == 1 => arg,
            _ => {
                self.err(call, format!("`{func}` takes exactly one argument"));
                return None;
            }
        };
        match func.as_str() {
            "vel" => {
                let inner = self.lower(arg)?;
                self.differentiate(arg, &inner, "vel")
            }
            "acc" => {
                let inner = self.lower(arg)?;
                let once = self.differentiate(arg, &inner, "acc")?;
                self.differentiate(arg, &once, "acc")
            }
            "deflection" | "force" => self.label(arg, &func),
            _ => {
                self.err(
                    &call.func,
                    format!(
                        "unknown function `{func}`: expected `vel`, `acc`, `deflection` or `force`"
                    ),
                );
                None
            }
        }
    }

    fn differentiate(&mut self, arg: &Expr, lin: &Affine, func: &str) -> Option<Affine> {
        let mut out = Affine::default();
        for (s, p) in &lin.signals {
            let d = match s {
                Signal::Q(i) => Signal::V(*i),
                Signal::V(i) => Signal::A(*i),
                Signal::W(i) => Signal::Wd(*i),
                Signal::A(_) | Signal::Wd(_) | Signal::U(_) => {
                    let what = match s {
                        Signal::U(_) => "a force input has no rate in the model",
                        Signal::Wd(_) => {
                            "the acceleration of a displacement input is not an input of the model"
                        }
                        _ => "third derivatives of coordinates are not available",
                    };
                    self.err(arg, format!("`{func}`: {what}"));
                    return None;
                }
            };
            out.signals.insert(d, p.clone());
        }
        if !lin.constant.is_zero() {
            self.err(
                arg,
                format!("`{func}` of an expression with a constant term"),
            );
            return None;
        }
        Some(out)
    }

    fn label(&mut self, arg: &Expr, func: &str) -> Option<Affine> {
        let (base, index) = match arg {
            Expr::Index(ix) => (&*ix.expr, Some(&*ix.index)),
            other => (other, None),
        };
        let name = plain_name(base);
        let Some(members) = self.scope.labels.get(&name) else {
            let hint = suggestion(&name, self.scope.labels.keys().map(String::as_str));
            self.err(
                base,
                format!("`{func}`: unknown element label `{name}`{hint}"),
            );
            return None;
        };
        let key = match index {
            Some(ix) => Some(self.integer(ix)?),
            None => None,
        };
        let Some(target) = members.get(&key) else {
            let hint = if key.is_some() {
                "no member with this index"
            } else {
                "a label family needs an index"
            };
            self.err(arg, format!("`{func}`: label `{name}`: {hint}"));
            return None;
        };
        let found = if func == "force" {
            target.force.clone()
        } else {
            target.deflection.clone()
        };
        if found.is_none() {
            self.err(arg, format!("`{func}`: element `{name}` has no {func}"));
        }
        found
    }
}
