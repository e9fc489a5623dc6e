//! Symbolic assembly: the checked model to the matrices of
//! `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` and of the outputs.
//!
//! Every entry is a [`Poly`] with exact rational coefficients, like terms
//! collected. An element with deflection `d = g'q + h'w` adds `k g g'` to `K`
//! and `k g h'` to `Kw` (dampers likewise to `C`, `Cw`); a point mass at port
//! `g` adds `m g g'` to `M`; a force `u` between ports `a` and `b` adds
//! `g_a - g_b` to column `u` of `Fu`. Products commute exactly, so `M`, `C`,
//! `K` are symmetric by construction.

use std::collections::BTreeMap;

use crate::model::{ElementKind, Linear, Model, Signal};
use crate::symbolic::{Overflow, Poly};

/// A sparse symbolic matrix: `(row, column) -> entry`, zero entries absent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sparse {
    pub rows: usize,
    pub cols: usize,
    pub entries: BTreeMap<(usize, usize), Poly>,
}

impl Sparse {
    pub fn new(rows: usize, cols: usize) -> Sparse {
        Sparse {
            rows,
            cols,
            entries: BTreeMap::new(),
        }
    }

    pub fn add(&mut self, row: usize, col: usize, p: &Poly) -> Result<(), Overflow> {
        let entry = self.entries.entry((row, col)).or_default();
        entry.add_assign(p)?;
        if entry.is_zero() {
            self.entries.remove(&(row, col));
        }
        Ok(())
    }

    pub fn get(&self, row: usize, col: usize) -> Option<&Poly> {
        self.entries.get(&(row, col))
    }

    pub fn row_is_zero(&self, row: usize) -> bool {
        self.entries.range((row, 0)..(row + 1, 0)).next().is_none()
    }
}

/// Output equation `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OutputRows {
    pub q: Sparse,
    pub v: Sparse,
    pub a: Sparse,
    pub w: Sparse,
    pub wd: Sparse,
    pub u: Sparse,
}

/// All matrices of a model.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Matrices {
    pub m: Sparse,
    pub c: Sparse,
    pub k: Sparse,
    pub kw: Sparse,
    pub cw: Sparse,
    pub fu: Sparse,
    pub out: OutputRows,
    /// Per output: whether it is proper in the realization `x = [q; v]`
    /// (it needs no `w'`, decided from the structure of `Dwd - Ca M^-1 Cw`).
    pub proper: Vec<bool>,
}

/// Adds `coef * g g'` to `target` (coordinate rows and columns) and `coef * g h'` to `coupling`.
fn add_outer(
    target: &mut Sparse,
    coupling: &mut Sparse,
    coef: &Poly,
    d: &Linear,
) -> Result<(), Overflow> {
    for (si, gi) in d {
        let Signal::Q(i) = si else { continue };
        let row = coef.mul(gi)?;
        for (sj, gj) in d {
            match sj {
                Signal::Q(j) => target.add(*i, *j, &row.mul(gj)?)?,
                Signal::W(j) => coupling.add(*i, *j, &row.mul(gj)?)?,
                _ => {}
            }
        }
    }
    Ok(())
}

pub fn assemble(model: &Model) -> Result<Matrices, Overflow> {
    let (n, n_w, n_u, n_y) = (model.n(), model.n_w(), model.n_u(), model.n_y());
    let mut mx = Matrices {
        m: Sparse::new(n, n),
        c: Sparse::new(n, n),
        k: Sparse::new(n, n),
        kw: Sparse::new(n, n_w),
        cw: Sparse::new(n, n_w),
        fu: Sparse::new(n, n_u),
        out: OutputRows {
            q: Sparse::new(n_y, n),
            v: Sparse::new(n_y, n),
            a: Sparse::new(n_y, n),
            w: Sparse::new(n_y, n_w),
            wd: Sparse::new(n_y, n_w),
            u: Sparse::new(n_y, n_u),
        },
        proper: Vec::new(),
    };
    for (i, m) in model.dof_mass.iter().enumerate() {
        if let Some(m) = m {
            mx.m.add(i, i, m)?;
        }
    }
    let mut unused = Sparse::new(n, n_w);
    for e in &model.elements {
        match &e.kind {
            ElementKind::Spring(k) => add_outer(&mut mx.k, &mut mx.kw, k, &e.port)?,
            ElementKind::Damper(c) => add_outer(&mut mx.c, &mut mx.cw, c, &e.port)?,
            ElementKind::SpringDamper(k, c) => {
                add_outer(&mut mx.k, &mut mx.kw, k, &e.port)?;
                add_outer(&mut mx.c, &mut mx.cw, c, &e.port)?;
            }
            ElementKind::PointMass(m) => add_outer(&mut mx.m, &mut unused, m, &e.port)?,
            ElementKind::Force(u) => {
                for (s, g) in &e.port {
                    if let Signal::Q(i) = s {
                        mx.fu.add(*i, *u, g)?;
                    }
                }
            }
        }
    }
    for (r, o) in model.outputs.iter().enumerate() {
        for (s, p) in &o.expr {
            let (target, col) = match *s {
                Signal::Q(j) => (&mut mx.out.q, j),
                Signal::V(j) => (&mut mx.out.v, j),
                Signal::A(j) => (&mut mx.out.a, j),
                Signal::W(j) => (&mut mx.out.w, j),
                Signal::Wd(j) => (&mut mx.out.wd, j),
                Signal::U(j) => (&mut mx.out.u, j),
            };
            target.add(r, col, p)?;
        }
    }
    mx.proper = proper_outputs(&mx, n_y);
    Ok(mx)
}

/// Components of the graph of `M`: `M^-1` couples exactly the coordinates of one component.
fn mass_components(m: &Sparse) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..m.rows).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for &(r, c) in m.entries.keys() {
        let (a, b) = (root(&mut parent, r), root(&mut parent, c));
        parent[a] = b;
    }
    (0..m.rows).map(|i| root(&mut parent, i)).collect()
}

fn proper_outputs(mx: &Matrices, n_y: usize) -> Vec<bool> {
    let comp = mass_components(&mx.m);
    let damped: std::collections::BTreeSet<usize> = mx
        .cw
        .entries
        .keys()
        .map(|(i, _)| comp.get(*i).copied().unwrap_or(*i))
        .collect();
    (0..n_y)
        .map(|r| {
            let acc_meets_cw = mx
                .out
                .a
                .entries
                .range((r, 0)..(r + 1, 0))
                .any(|((_, j), _)| damped.contains(&comp.get(*j).copied().unwrap_or(*j)));
            mx.out.wd.row_is_zero(r) && !acc_meets_cw
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::{Rational, Symbol};
    use syn::parse_quote;

    fn build(decl: crate::parse::ModelDecl) -> (Model, Matrices) {
        let model = crate::check::check(&decl).map_err(|e| e.to_string());
        assert!(model.is_ok(), "{:?}", model.as_ref().err());
        let Ok(model) = model else { unreachable!() };
        let mx = assemble(&model);
        assert!(mx.is_ok());
        let Ok(mx) = mx else { unreachable!() };
        (model, mx)
    }

    fn p(param: usize) -> Poly {
        Poly::symbol(Symbol {
            param,
            element: None,
        })
    }

    #[test]
    fn crew_seat_matrices() -> Result<(), Overflow> {
        let (_, mx) = build(parse_quote! {
            struct CrewSeat {
                params { ms: 61.0, mus: 10.0, ks: 49_340.0, kus: 90_000.0, cs: 2_475.0, cus: 400.0 }
                dofs   { u1: mass(ms), u2: mass(mus) }
                inputs { w: displacement, u: force }
                elements {
                    spring(ks)  between u1, u2;   damper(cs)  between u1, u2;
                    spring(kus) between u2, w;    damper(cus) between u2, w;
                    force(u)    between u1, u2;
                }
                outputs { travel: u1 - u2, a1: acc(u1) }
            }
        });
        let (ks, kus, cs) = (p(2), p(3), p(4));
        assert_eq!(mx.k.get(0, 0), Some(&ks));
        assert_eq!(mx.k.get(0, 1), Some(&ks.neg()));
        assert_eq!(mx.k.get(1, 1), Some(&ks.add(&kus)?));
        assert_eq!(mx.kw.get(1, 0), Some(&kus.neg()));
        assert_eq!(mx.kw.get(0, 0), None);
        assert_eq!(mx.c.get(1, 0), Some(&cs.neg()));
        assert_eq!(mx.fu.get(0, 0), Some(&Poly::constant(Rational::ONE)));
        assert_eq!(mx.fu.get(1, 0), Some(&Poly::constant(Rational::ONE).neg()));
        assert_eq!(mx.out.q.entries.len(), 2);
        // acc(u1) meets the seat damper to the floor through M^-1? M is diagonal and
        // u1 has no damper to w, so it stays proper
        assert_eq!(mx.proper, vec![true, true]);
        Ok(())
    }

    #[test]
    fn lever_ports_and_point_masses() -> Result<(), Overflow> {
        let (_, mx) = build(parse_quote! {
            struct Beam {
                params { m: 2.0, j: 3.0, k: 5.0, l1: 1.5, l2: 0.5, mp: 0.25, c: 1.0 }
                dofs { y: mass(m), theta: inertia(j) }
                inputs { w: displacement }
                elements {
                    spring(k) between y + l1*theta, w;
                    spring(k) on y - l2*theta;
                    damper(c) between y - l2 * theta, 0.5*w;
                    mass(mp) at y + (l1 + l2)/2*theta;
                }
                outputs { acc_y: acc(y) }
            }
        });
        let (m, j, k, l1, l2, mp, c) = (p(0), p(1), p(2), p(3), p(4), p(5), p(6));
        // K = k [1 l1; l1 l1^2] + k [1 -l2; -l2 l2^2]
        assert_eq!(mx.k.get(0, 0), Some(&k.add(&k)?));
        assert_eq!(mx.k.get(0, 1), Some(&k.mul(&l1)?.sub(&k.mul(&l2)?)?));
        assert_eq!(mx.k.get(1, 0), mx.k.get(0, 1));
        assert_eq!(
            mx.k.get(1, 1),
            Some(&k.mul(&l1)?.mul(&l1)?.add(&k.mul(&l2)?.mul(&l2)?)?)
        );
        assert_eq!(mx.kw.get(1, 0), Some(&k.mul(&l1)?.neg()));
        let half = Poly::constant(Rational::new(1, 2).ok_or(Overflow)?);
        assert_eq!(mx.cw.get(0, 0), Some(&c.mul(&half)?.neg()));
        assert_eq!(mx.cw.get(1, 0), Some(&c.mul(&l2)?.mul(&half)?));
        // M = diag(m, j) + mp g g', g = [1, (l1 + l2)/2]
        let arm = l1.add(&l2)?.mul(&half)?;
        assert_eq!(mx.m.get(0, 0), Some(&m.add(&mp)?));
        assert_eq!(mx.m.get(0, 1), Some(&mp.mul(&arm)?));
        assert_eq!(mx.m.get(1, 1), Some(&j.add(&mp.mul(&arm)?.mul(&arm)?)?));
        assert!(mx.m.entries.keys().any(|(r, c)| r != c));
        // acc(y) under a damper to w: not proper in [q; v]
        assert_eq!(mx.proper, vec![false]);
        Ok(())
    }

    #[test]
    fn chain_from_a_loop() {
        let (model, mx) = build(parse_quote! {
            struct Chain {
                params { m: 1.0, k: 2.0 }
                dofs { x[5]: mass(m) }
                elements {
                    spring(k) on x[0];
                    for i in 0..4 { spring(k) between x[i], x[i+1]; }
                }
            }
        });
        assert_eq!(model.n(), 5);
        // tridiagonal: 5 diagonal + 2 * 4 off-diagonal entries
        assert_eq!(mx.k.entries.len(), 13);
        let k = p(1);
        assert_eq!(mx.k.get(4, 4), Some(&k));
        assert_eq!(mx.k.get(2, 2), mx.k.get(0, 0));
    }
}
