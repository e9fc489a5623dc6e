//! Elements: loops unrolled, arguments, connections, ports and labels. What
//! each kind takes and means comes from [`crate::element`].

use quote::ToTokens;
use syn::{Expr, Ident};

use super::lower::{Context, Entity, LabelTarget};
use super::{Checker, MAX_MEMBERS};
use crate::element::{Arg, ArgValue, ElementKind, Placement, Spec};
use crate::errors::suggestion;
use crate::linear::{Affine, Linear, Signal};
use crate::model::{Element, Site};
use crate::parse::{self, Connection, ElementItem};
use crate::symbolic::{OVERFLOW, Overflow};

impl Checker {
    pub(super) fn items(&mut self, items: &[ElementItem]) {
        for item in items {
            match item {
                ElementItem::Element(e) => self.element(e),
                ElementItem::For(l) => self.for_loop(l),
            }
        }
    }

    /// The first and last iteration of a loop, after checking its bounds.
    fn loop_range(&mut self, var: &Ident, range: &Expr) -> Option<(i64, i64)> {
        let Expr::Range(range) = range else {
            self.errors.at(
                range,
                "loop bounds: expected a range `start..end` or `start..=end`",
            );
            return None;
        };
        let (Some(start), Some(end)) = (range.start.as_deref(), range.end.as_deref()) else {
            self.errors.at(
                range,
                "loop bounds: the range needs both a start and an end",
            );
            return None;
        };
        let what = format!("loop over `{var}`");
        let start = self
            .lowerer(Context::Coefficient, what.clone())
            .integer(start);
        let end = self.lowerer(Context::Coefficient, what).integer(end);
        let (start, end) = (start?, end?);
        // `start..=end` is `start..end + 1`; computed in `i128` so that no
        // bound the `i64` indices accept can overflow the count
        let end_exclusive = match range.limits {
            syn::RangeLimits::Closed(_) => i128::from(end) + 1,
            syn::RangeLimits::HalfOpen(_) => i128::from(end),
        };
        let count = end_exclusive - i128::from(start);
        if count <= 0 {
            self.errors.at(
                range,
                format!("loop bounds: empty range {start}..{end_exclusive}"),
            );
            return None;
        }
        if count > i128::from(MAX_MEMBERS) {
            self.errors.at(
                range,
                format!("loop bounds: more than {MAX_MEMBERS} iterations"),
            );
            return None;
        }
        let last = i64::try_from(end_exclusive - 1)
            .expect("a nonempty range's last iteration lies in `start..=end`, so it is an `i64`");
        Some((start, last))
    }

    /// Runs `body` once per iteration of the loop over `var`, with `var`
    /// bound. Stops at the first iteration with an error (one report per
    /// mistake, not one per iteration). The budget of all loops was checked
    /// before (`budget`); past it, no loop runs.
    pub(super) fn unroll(&mut self, var: &Ident, range: &Expr, mut body: impl FnMut(&mut Self)) {
        if self.over_budget || !self.fresh_loop_variable(var) {
            return;
        }
        let Some((first, last)) = self.loop_range(var, range) else {
            return;
        };
        let name = var.to_string();
        for i in first..=last {
            let before = self.errors.count();
            self.scope.loop_vars.push((name.clone(), i));
            body(self);
            self.scope.loop_vars.pop();
            if self.errors.count() > before {
                break;
            }
        }
    }

    /// A loop variable must not hide a declared name or an outer loop's
    /// variable: `k` in the body would silently mean the loop's integer.
    fn fresh_loop_variable(&mut self, var: &Ident) -> bool {
        let name = var.to_string();
        let shadowed = if let Some(entity) = self.scope.names.get(&name) {
            entity.describe()
        } else if self.scope.loop_vars.iter().any(|(n, _)| *n == name) {
            "the variable of an enclosing loop"
        } else {
            return true;
        };
        self.errors.at(
            var,
            format!("loop variable `{name}` shadows {shadowed} of the same name; rename the loop variable"),
        );
        false
    }

    fn for_loop(&mut self, l: &parse::ForLoop) {
        self.unroll(&l.header.var, &l.header.range, |cx| cx.items(&l.body));
    }

    /// A port: signals only, and the zero port only where the ground is written as `0`.
    fn port(&mut self, e: &Expr, what: &str) -> Option<Linear> {
        let lin = self.lowerer(Context::Port, what.to_string()).lower(e)?;
        if !lin.constant.is_zero() {
            self.errors.at(e, format!("{what}: a port is a linear combination of coordinates and inputs; it has a constant term"));
            return None;
        }
        if !self.finite_at_defaults(&lin.signals) {
            self.errors.at(
                e,
                format!("{what}: port is not finite at the defaults (a divisor is zero there)"),
            );
            return None;
        }
        if lin.signals.is_empty() && !is_ground(e) {
            self.errors.at(
                e,
                format!(
                    "{what}: port `{}` cancels to zero; write the ground as `0`, or connect the element `on` its other port",
                    e.to_token_stream()
                ),
            );
            return None;
        }
        Some(lin.signals)
    }

    fn element(&mut self, e: &parse::ElementDecl) {
        let kw = e.kind.keyword();
        let what = match &e.label {
            Some(l) => format!("{kw} `{}`", l.name),
            None => kw.to_string(),
        };
        let spec = e.kind.spec();
        if e.args.len() != spec.args.len() {
            let takes = takes(spec.args);
            self.errors
                .at_span(e.args_span, format!("{what}: takes {takes}"));
            return;
        }
        let args: Vec<Option<ArgValue>> = spec
            .args
            .iter()
            .zip(&e.args)
            .map(|(arg, expr)| match arg {
                Arg::Coefficient(_) => self
                    .coefficient(expr, what.clone())
                    .map(ArgValue::Coefficient),
                Arg::ForceInput => self.force_input(expr, &what).map(ArgValue::ForceInput),
            })
            .collect();
        let deflection = self.connection(e, &spec, &what);
        let (Some(args), Some(deflection)) =
            (args.into_iter().collect::<Option<Vec<_>>>(), deflection)
        else {
            return;
        };
        let kind = ElementKind::build(e.kind, args);
        let label = self.label(e, &kind, &deflection, &what);
        let first = e.label.as_ref().map_or(e.kind_span, |l| l.name.span());
        self.elements.push(Element {
            kind,
            deflection,
            site: Site {
                first,
                last: e.semi.span,
            },
            what,
            label,
        });
    }

    fn force_input(&mut self, arg: &Expr, what: &str) -> Option<usize> {
        let base = match arg {
            Expr::Index(ix) => &*ix.expr,
            other => other,
        };
        let name = base.to_token_stream().to_string();
        if !self.scope.names.contains_key(&name) {
            let forces =
                self.scope.names.iter().filter_map(|(n, e)| {
                    matches!(e, Entity::ForceInput { .. }).then_some(n.as_str())
                });
            let hint = suggestion(&name, forces);
            self.errors
                .at(base, format!("{what}: unknown input `{name}`{hint}"));
            return None;
        }
        let lin = {
            let mut lw = self.lowerer(Context::Output, what.to_string());
            // resolve the name without allowing calls: only `u` or `u[i]`
            match arg {
                Expr::Path(_) | Expr::Index(_) => lw.lower(arg),
                _ => {
                    lw.errors.at(arg, format!("{what}: expected a force input"));
                    None
                }
            }
        }?;
        let single = (lin.signals.len() == 1 && lin.constant.is_zero())
            .then(|| lin.signals.iter().next())
            .flatten();
        match single {
            Some((Signal::U(i), _)) => Some(*i),
            Some((Signal::W(_), _)) => {
                self.errors.at(
                    arg,
                    format!(
                        "{what}: `{}` is a displacement input; a force element needs a force input",
                        arg.to_token_stream()
                    ),
                );
                None
            }
            _ => {
                let name = arg.to_token_stream().to_string();
                let is_param = matches!(self.scope.names.get(&name), Some(Entity::Param { .. }));
                let msg = if is_param {
                    format!("{what}: `{name}` is a parameter; a force element needs a force input")
                } else {
                    format!("{what}: `{name}` is not a force input")
                };
                self.errors.at(arg, msg);
                None
            }
        }
    }

    /// The element's deflection (or, placed at a point, its port), connected as its kind demands.
    fn connection(&mut self, e: &parse::ElementDecl, spec: &Spec, what: &str) -> Option<Linear> {
        match (&e.connection, spec.placement) {
            (Connection::At(_, port), Placement::Point { .. }) => {
                let g = self.port_of(port, spec, what)?;
                self.nonempty(port, &g, what, false)
            }
            (Connection::At(token, _), Placement::Ports) => {
                self.errors.at(token, format!("{what}: `at` places a point mass; connect elements `between` two ports or `on` one"));
                None
            }
            (_, Placement::Point { hint }) => {
                self.errors.at_span(e.kind_span, format!("{what}: {hint}"));
                None
            }
            (Connection::On(port), Placement::Ports) => {
                let g = self.port_of(port, spec, what)?;
                self.nonempty(port, &g, what, false)
            }
            (Connection::Between(a, b), Placement::Ports) => {
                let ga = self.port_of(a, spec, what);
                let gb = self.port_of(b, spec, what);
                let (ga, gb) = (ga?, gb?);
                let both = quote::quote!(#a, #b);
                let Ok(d) = Affine::from_linear(ga).add(&Affine::from_linear(gb).neg()) else {
                    self.errors.at(&both, format!("{what}: {OVERFLOW}"));
                    return None;
                };
                self.nonempty(&both, &d.signals, what, true)
            }
        }
    }

    /// A port of an element of this kind: of coordinates only where the kind says so.
    fn port_of(&mut self, port: &Expr, spec: &Spec, what: &str) -> Option<Linear> {
        let g = self.port(port, what)?;
        if let Some(reason) = spec.coordinates_only
            && g.keys().any(|s| !matches!(s, Signal::Q(_)))
        {
            self.errors.at(port, format!("{what}: {reason}"));
            return None;
        }
        Some(g)
    }

    fn nonempty(&mut self, at: &dyn ToTokens, d: &Linear, what: &str, two: bool) -> Option<Linear> {
        if d.keys().any(|s| matches!(s, Signal::Q(_))) {
            return Some(d.clone());
        }
        let msg = if two && d.is_empty() {
            format!("{what}: its two ports are the same")
        } else {
            format!("{what}: connects no coordinate")
        };
        self.errors.at(at, msg);
        None
    }

    fn label(
        &mut self,
        e: &parse::ElementDecl,
        kind: &ElementKind,
        port: &Linear,
        what: &str,
    ) -> Option<String> {
        let label = e.label.as_ref()?;
        let key = match &label.index {
            Some(ix) => Some(
                self.lowerer(Context::Coefficient, format!("label `{}`", label.name))
                    .integer(ix)?,
            ),
            None => None,
        };
        let name = label.name.to_string();
        let first_use = !self.scope.labels.contains_key(&name);
        if first_use && !self.declare(&label.name, Entity::Label) {
            return None;
        }
        let members = self.scope.labels.entry(name.clone()).or_default();
        if members.contains_key(&key)
            || (key.is_some() != members.keys().any(|k| k.is_some()) && !members.is_empty())
        {
            self.errors
                .at(&label.name, format!("duplicate element label `{name}`"));
            return None;
        }
        let d = Affine::from_linear(port.clone());
        let force = match kind.force(&d) {
            Ok(force) => force,
            Err(Overflow) => {
                self.errors
                    .at(&label.name, format!("{what}: {OVERFLOW} in its force"));
                return None;
            }
        };
        let deflection = kind.deflection(&d);
        members.insert(key, LabelTarget { deflection, force });
        Some(match key {
            Some(i) => format!("{name}[{i}]"),
            None => name,
        })
    }
}

/// How many arguments a kind takes, for the message on a wrong count:
/// `one argument`, `2 arguments (stiffness, damping)`.
fn takes(args: &[Arg]) -> String {
    let names: Vec<&str> = args
        .iter()
        .map(|a| match a {
            Arg::Coefficient(quantity) => *quantity,
            Arg::ForceInput => "force input",
        })
        .collect();
    match names.as_slice() {
        [_] => "one argument".to_string(),
        [_, _] => format!("two arguments ({})", names.join(", ")),
        _ => format!("{} arguments ({})", names.len(), names.join(", ")),
    }
}

/// Whether a port is the ground written out: the literal `0` (or `0.0`).
fn is_ground(e: &Expr) -> bool {
    match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_digits().chars().all(|c| c == '0'),
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Float(f),
            ..
        }) => f.base10_parse::<f64>().is_ok_and(|v| v == 0.0),
        Expr::Paren(p) => is_ground(&p.expr),
        Expr::Group(g) => is_ground(&g.expr),
        _ => false,
    }
}
