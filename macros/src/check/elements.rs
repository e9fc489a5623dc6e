//! Elements: loops unrolled, coefficients, connections, ports and labels.

use super::*;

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
            .lowerer(Place::Coefficient, what.clone())
            .integer(start);
        let end = self.lowerer(Place::Coefficient, what).integer(end);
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
        // a nonempty range's last iteration lies in `start..=end`, so it is an `i64`
        let last = i64::try_from(end_exclusive - 1).ok()?;
        Some((start, last))
    }

    /// Runs `body` once per iteration of the loop over `var`, with `var`
    /// bound. Stops at the first iteration with an error (one report per
    /// mistake, not one per iteration) and when the model's budget of
    /// [`MAX_ITERATIONS`] iterations over all (nested) loops is spent, so a
    /// few nested loops cannot multiply into an expansion that never ends.
    pub(super) fn unroll(&mut self, var: &Ident, range: &Expr, mut body: impl FnMut(&mut Self)) {
        let Some((first, last)) = self.loop_range(var, range) else {
            return;
        };
        let name = var.to_string();
        for i in first..=last {
            if self.iterations >= MAX_ITERATIONS {
                self.errors.at(
                    range,
                    format!(
                        "loop over `{var}`: more than {MAX_ITERATIONS} iterations in all loops of the model"
                    ),
                );
                return;
            }
            self.iterations += 1;
            let before = self.errors.count();
            self.scope.loop_vars.push((name.clone(), i));
            body(self);
            self.scope.loop_vars.pop();
            if self.errors.count() > before {
                break;
            }
        }
    }

    fn for_loop(&mut self, l: &parse::ForLoop) {
        self.unroll(&l.header.var, &l.header.range, |cx| cx.items(&l.body));
    }

    fn port(&mut self, e: &Expr, what: &str) -> Option<Linear> {
        let lin = self.lowerer(Place::Port, what.to_string()).lower(e)?;
        if !lin.constant.is_zero() {
            self.errors.at(e, format!("{what}: a port is a linear combination of coordinates and inputs; it has a constant term"));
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
        let arity = if e.kind == parse::ElementKind::SpringDamper {
            2
        } else {
            1
        };
        if e.args.len() != arity {
            let args = if arity == 2 {
                "two arguments (stiffness, damping)"
            } else {
                "one argument"
            };
            self.errors
                .at_span(e.args_span, format!("{what}: takes {args}"));
            return;
        }
        let kind = self.element_kind(e, &what);
        let port = self.connection(e, &what);
        let (Some(kind), Some(port)) = (kind, port) else {
            return;
        };
        self.label(e, &kind, &port, &what);
        self.elements.push(Element { kind, port });
    }

    fn element_kind(&mut self, e: &parse::ElementDecl, what: &str) -> Option<ElementKind> {
        // the arity was checked by the caller; a mismatch here yields `None` quietly
        Some(match (e.kind, e.args.as_slice()) {
            (parse::ElementKind::Spring, [k]) => {
                ElementKind::Spring(self.coefficient(k, what.to_string())?)
            }
            (parse::ElementKind::Damper, [c]) => {
                ElementKind::Damper(self.coefficient(c, what.to_string())?)
            }
            (parse::ElementKind::Mass, [m]) => {
                ElementKind::PointMass(self.coefficient(m, what.to_string())?)
            }
            (parse::ElementKind::SpringDamper, [k, c]) => {
                let k = self.coefficient(k, what.to_string());
                let c = self.coefficient(c, what.to_string());
                ElementKind::SpringDamper(k?, c?)
            }
            (parse::ElementKind::Force, [u]) => ElementKind::Force(self.force_input(u, what)?),
            _ => return None,
        })
    }

    fn force_input(&mut self, arg: &Expr, what: &str) -> Option<usize> {
        let base = match arg {
            Expr::Index(ix) => &*ix.expr,
            other => other,
        };
        let name = base.to_token_stream().to_string();
        if !self.scope.names.contains_key(&name) {
            self.errors
                .at(base, format!("{what}: unknown input `{name}`"));
            return None;
        }
        let lin = {
            let mut lw = self.lowerer(Place::Output, what.to_string());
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

    fn connection(&mut self, e: &parse::ElementDecl, what: &str) -> Option<Linear> {
        let is_mass = e.kind == parse::ElementKind::Mass;
        match &e.connection {
            Connection::At(token, port) => {
                if !is_mass {
                    self.errors.at(token, format!("{what}: `at` places a point mass; connect elements `between` two ports or `on` one"));
                    return None;
                }
                let g = self.port(port, what)?;
                self.no_inputs_in_point_mass(port, &g, what)?;
                self.nonempty(port, &g, what, false)
            }
            _ if is_mass => {
                self.errors.at_span(
                    e.kind_span,
                    format!(
                        "{what}: a point mass is placed `at` a port: `mass(m) at y + l*theta;`"
                    ),
                );
                None
            }
            Connection::On(port) => {
                let g = self.port(port, what)?;
                self.nonempty(port, &g, what, false)
            }
            Connection::Between(a, b) => {
                let ga = self.port(a, what);
                let gb = self.port(b, what);
                let (ga, gb) = (ga?, gb?);
                let both = quote::quote!(#a, #b);
                let Ok(d) = Lin::from_linear(ga).add(&Lin::from_linear(gb).neg()) else {
                    self.errors.at(&both, format!("{what}: {OVERFLOW}"));
                    return None;
                };
                self.nonempty(&both, &d.signals, what, true)
            }
        }
    }

    fn no_inputs_in_point_mass(&mut self, port: &Expr, g: &Linear, what: &str) -> Option<()> {
        if g.keys().any(|s| !matches!(s, Signal::Q(_))) {
            self.errors.at(
                port,
                format!("{what}: a point mass sits on coordinates only, not on inputs"),
            );
            return None;
        }
        Some(())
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
    ) -> Option<()> {
        let label = e.label.as_ref()?;
        let key = match &label.index {
            Some(ix) => Some(
                self.lowerer(Place::Coefficient, format!("label `{}`", label.name))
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
        let d = Lin::from_linear(port.clone());
        let force = match element_force(kind, &d) {
            Ok(force) => force,
            Err(Overflow) => {
                self.errors
                    .at(&label.name, format!("{what}: {OVERFLOW} in its force"));
                return None;
            }
        };
        let deflection = (!matches!(kind, ElementKind::PointMass(_))).then_some(d);
        members.insert(key, LabelTarget { deflection, force });
        Some(())
    }
}

/// The rate of a deflection: each coordinate and input by its rate.
fn rate(d: &Lin) -> Lin {
    let signals = d
        .signals
        .iter()
        .filter_map(|(s, p)| match s {
            Signal::Q(i) => Some((Signal::V(*i), p.clone())),
            Signal::W(i) => Some((Signal::Wd(*i), p.clone())),
            _ => None,
        })
        .collect();
    Lin::from_linear(signals)
}

/// The force an element with deflection `d` transmits, as `force(label)`
/// gives it; `None` for a point mass, which has no force of its own.
fn element_force(kind: &ElementKind, d: &Lin) -> Result<Option<Lin>, Overflow> {
    Ok(match kind {
        ElementKind::Spring(k) => Some(d.scale(k)?),
        ElementKind::Damper(c) => Some(rate(d).scale(c)?),
        ElementKind::SpringDamper(k, c) => Some(d.scale(k)?.add(&rate(d).scale(c)?)?),
        ElementKind::Force(u) => {
            let mut s = Linear::new();
            s.insert(Signal::U(*u), Poly::constant(Rational::ONE));
            Some(Lin::from_linear(s))
        }
        ElementKind::PointMass(_) => None,
    })
}
