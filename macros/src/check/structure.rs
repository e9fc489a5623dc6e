//! Structural checks (every coordinate connected and with inertia, every
//! input used) and the roles of the parameters.

use super::*;

impl Checker {
    /// Every coordinate connected and with inertia; every input used.
    pub(super) fn structure(&mut self, dof_mass: &[Option<Poly>]) {
        let mut connected = BTreeSet::new();
        let mut inertia: BTreeSet<usize> = dof_mass
            .iter()
            .enumerate()
            .filter(|(_, m)| m.is_some())
            .map(|(i, _)| i)
            .collect();
        let mut used_w = BTreeSet::new();
        let mut used_u = BTreeSet::new();
        for e in &self.elements {
            for s in e.port.keys() {
                match (s, &e.kind) {
                    (Signal::Q(i), ElementKind::PointMass(_)) => {
                        inertia.insert(*i);
                    }
                    (Signal::Q(i), _) => {
                        connected.insert(*i);
                    }
                    (Signal::W(i), _) => {
                        used_w.insert(*i);
                    }
                    _ => {}
                }
            }
            if let ElementKind::Force(u) = e.kind {
                used_u.insert(u);
            }
        }
        let mut reported = BTreeSet::new();
        for (i, c) in self.coords.iter().enumerate() {
            // one report per declaration, not per family member
            let family = c.name.split('[').next().unwrap_or_default().to_string();
            if !connected.contains(&i) && reported.insert((family.clone(), 0)) {
                self.errors.at_span(
                    c.span,
                    format!("coordinate `{}` is not connected by any element", c.name),
                );
            }
            if !inertia.contains(&i) && reported.insert((family, 1)) {
                self.errors.at_span(
                    c.span,
                    format!("coordinate `{}` has no inertia: declare it with `mass(..)` or `inertia(..)`, or put a point mass on it", c.name),
                );
            }
        }
        self.inputs_used(&used_w, &used_u);
    }

    /// One report per input declaration that no element uses.
    fn inputs_used(&mut self, used_w: &BTreeSet<usize>, used_u: &BTreeSet<usize>) {
        for (list, used, kind) in [
            (&self.disp_inputs, used_w, "displacement"),
            (&self.force_inputs, used_u, "force"),
        ] {
            let mut reported = BTreeSet::new();
            for (i, v) in list.iter().enumerate() {
                let family = v.name.split('[').next().unwrap_or_default().to_string();
                if !used.contains(&i) && reported.insert(family) {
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
            .map(|e| &e.port)
            .chain(outputs.iter().map(|o| &o.expr));
        for p in ports.flat_map(|l| l.values()) {
            divisors.extend(
                p.symbols()
                    .filter(|(_, pow)| *pow < 0)
                    .map(|(s, _)| s.param),
            );
        }
        for i in divisors {
            if let Some(p) = self.params.get_mut(i) {
                p.role = Role::NonZero;
            }
        }
        let mut positive = BTreeSet::new();
        let mut mark = |p: &Poly| {
            for (s, _) in p.symbols() {
                positive.insert(s.param);
            }
        };
        dof_mass.iter().flatten().for_each(&mut mark);
        for e in &self.elements {
            match &e.kind {
                ElementKind::Spring(p) | ElementKind::Damper(p) | ElementKind::PointMass(p) => {
                    mark(p)
                }
                ElementKind::SpringDamper(k, c) => {
                    mark(k);
                    mark(c);
                }
                ElementKind::Force(_) => {}
            }
        }
        for i in positive {
            if let Some(p) = self.params.get_mut(i) {
                p.role = Role::Positive;
            }
        }
    }
}
