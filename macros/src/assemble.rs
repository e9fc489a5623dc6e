//! Symbolic assembly: the checked model to the matrices of
//! `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` and of the outputs.
//!
//! Every entry is a [`Poly`] with exact rational coefficients, like terms
//! collected. What an element adds is its own business
//! ([`ElementKind::contribute`](crate::element::ElementKind::contribute)
//! through [`Matrices::add_outer`] and [`Matrices::add_force`]); this module
//! adds the coordinates' masses and the outputs. Products commute exactly,
//! so `M`, `C`, `K` are symmetric by construction.

use crate::errors::Errors;
use crate::matrices::{Matrices, Sparse};
use crate::model::{Model, Site};
use crate::symbolic::{OVERFLOW, Overflow};

/// The matrices of a checked model; an exact-arithmetic overflow is reported
/// on the coordinate, element or output whose contribution overflowed (each
/// lowered expression fit, their sums in the matrices may not).
pub fn assemble(model: &Model) -> syn::Result<Matrices> {
    let (n, n_w, n_u, n_y) = (model.n(), model.n_w(), model.n_u(), model.n_y());
    let mut mx = Matrices::empty(n, n_w, n_u, n_y);
    let mut errors = Errors::default();
    let mut overflow = |result: Result<(), Overflow>, site: &Site, what: &str| {
        if result.is_err() {
            errors.at(
                site,
                format!("{what}: {OVERFLOW} in its contribution to the matrices"),
            );
        }
    };
    for (i, (m, c)) in model.dof_mass.iter().zip(&model.coords).enumerate() {
        if let Some(m) = m {
            let what = format!("coordinate `{}`", c.name);
            overflow(mx.m.add(i, i, m), &Site::at(c.span), &what);
        }
    }
    for e in &model.elements {
        overflow(e.kind.contribute(&e.deflection, &mut mx), &e.site, &e.what);
    }
    for (r, o) in model.outputs.iter().enumerate() {
        overflow(
            mx.add_output(r, &o.expr),
            &o.site,
            &format!("output `{}`", o.name),
        );
    }
    errors.finish()?;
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
    // `comp` has one entry per coordinate, and `Cw`, `Ca` index coordinates
    let damped: std::collections::BTreeSet<usize> =
        mx.cw.entries.keys().map(|(i, _)| comp[*i]).collect();
    (0..n_y)
        .map(|r| {
            let acc_meets_cw = mx
                .out
                .a
                .entries
                .range((r, 0)..(r + 1, 0))
                .any(|((_, j), _)| damped.contains(&comp[*j]));
            mx.out.wd.row_is_zero(r) && !acc_meets_cw
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{Matrices, assemble};
    use crate::model::Model;
    use crate::symbolic::{Overflow, Poly, Rational, Symbol};
    use syn::parse_quote;

    fn build(decl: crate::parse::ModelDecl) -> (Model, Matrices) {
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        assert!(model.is_ok(), "{:?}", model.as_ref().err());
        let Ok(model) = model else { unreachable!() };
        let mx = assemble(&model);
        assert!(mx.is_ok());
        let Ok(mx) = mx else { unreachable!() };
        (model, mx)
    }

    fn p(param: usize) -> Poly {
        Poly::symbol(Symbol { param, index: None })
    }

    #[test]
    fn crew_seat_matrices() -> Result<(), Overflow> {
        let decl = syn::parse2(crate::fixtures::crew_seat(
            quote::quote!(travel: u1 - u2, a1: acc(u1)),
        ))
        .expect("the fixture parses");
        let (_, mx) = build(decl);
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
