//! Structural checks (every coordinate connected and with inertia, every
//! input used) and the roles of the parameters, from what each element kind
//! says of itself.

use std::collections::BTreeSet;

use super::Checker;
use crate::linear::Signal;
use crate::model::{Output, Role, Var};
use crate::symbolic::Poly;

/// Which declaration a variable comes from: one report per declaration, not per family member.
fn declaration(index: usize, v: &Var) -> (bool, usize) {
    match v.family {
        Some((family, _)) => (true, family),
        None => (false, index),
    }
}

impl Checker {
    /// Every coordinate connected and with inertia (meaningful only once
    /// every element is understood).
    pub(super) fn structure(&mut self, dof_mass: &[Option<Poly>]) {
        let mut connected = BTreeSet::new();
        let mut inertia: BTreeSet<usize> = dof_mass
            .iter()
            .enumerate()
            .filter(|(_, m)| m.is_some())
            .map(|(i, _)| i)
            .collect();
        for e in &self.elements {
            for s in e.deflection.keys() {
                if let Signal::Q(i) = s {
                    if e.kind.connects() {
                        connected.insert(*i);
                    }
                    if e.kind.gives_inertia() {
                        inertia.insert(*i);
                    }
                }
            }
        }
        let mut reported = BTreeSet::new();
        for (i, c) in self.coords.iter().enumerate() {
            let decl = declaration(i, c);
            if !connected.contains(&i) && reported.insert((decl, 0)) {
                self.errors.at_span(
                    c.span,
                    format!("coordinate `{}` is not connected by any element", c.name),
                );
            }
            if !inertia.contains(&i) && reported.insert((decl, 1)) {
                self.errors.at_span(
                    c.span,
                    format!("coordinate `{}` has no inertia: declare it with `mass(..)` or `inertia(..)`, or put a point mass on it", c.name),
                );
            }
        }
    }

    /// One report per input declaration that no element uses. An input is
    /// used by the ports and force arguments of the elements understood,
    /// and, whole, by any mention in an element item that had errors
    /// (`mentioned`, its names): so this check runs beside the name checks
    /// without reporting an input whose element failed for another reason.
    pub(super) fn inputs_used(&mut self, mentioned: &BTreeSet<String>) {
        let mut used_w = BTreeSet::new();
        let mut used_u = BTreeSet::new();
        for e in &self.elements {
            used_w.extend(e.deflection.keys().filter_map(|s| match s {
                Signal::W(i) => Some(*i),
                _ => None,
            }));
            used_u.extend(e.kind.force_input());
        }
        for (list, used, kind) in [
            (&self.disp_inputs, used_w, "displacement"),
            (&self.force_inputs, used_u, "force"),
        ] {
            let mut reported = BTreeSet::new();
            for (i, v) in list.iter().enumerate() {
                if !used.contains(&i)
                    && !mentioned.contains(&v.base)
                    && reported.insert(declaration(i, v))
                {
                    self.errors.at_span(
                        v.span,
                        format!("{kind} input `{}` is not used by any element", v.name),
                    );
                }
            }
        }
    }

    /// Parameters in masses, stiffnesses and dampings must be positive; the rest finite.
    pub(super) fn assign_roles(&mut self, dof_mass: &[Option<Poly>], outputs: &[Output]) {
        let mut divisors = BTreeSet::new();
        let ports = self
            .elements
            .iter()
            .map(|e| &e.deflection)
            .chain(outputs.iter().map(|o| &o.expr));
        for p in ports.flat_map(|l| l.values()) {
            divisors.extend(
                p.symbols()
                    .filter(|(_, pow)| *pow < 0)
                    .map(|(s, _)| s.param),
            );
        }
        for i in divisors {
            self.params[i].role = Role::NonZero;
        }
        let mut positive = BTreeSet::new();
        let mut mark = |p: &Poly| {
            for (s, _) in p.symbols() {
                positive.insert(s.param);
            }
        };
        dof_mass.iter().flatten().for_each(&mut mark);
        for e in &self.elements {
            e.kind.coefficients().into_iter().for_each(&mut mark);
        }
        // symbols index the declared parameters
        for i in positive {
            self.params[i].role = Role::Positive;
        }
    }
}
