//! Exact partial derivatives of the symbolic matrices with respect to every
//! parameter, each member of an array parameter on its own: what the
//! generated `derivative()` and `*_derivative` const fns evaluate.
//!
//! One pass over the nonzero entries: an entry adds its derivative to the
//! partials of the symbols it contains and to no other, so all partials
//! together hold one entry per (entry, symbol) pair. They grow with the
//! matrices, that is with the elements, never with parameters times `n^2`.

use std::collections::{BTreeMap, BTreeSet};

use crate::errors::Errors;
use crate::matrices::{Matrices, Sparse};
use crate::model::Model;
use crate::symbolic::{OVERFLOW, Symbol};

/// The partial derivatives of every block with respect to one symbol.
#[derive(Debug, Clone, PartialEq)]
pub struct Partial {
    pub symbol: Symbol,
    /// The derivatives of the blocks of [`Matrices::blocks`], in that order.
    pub blocks: [Sparse; 12],
}

impl Partial {
    /// Whether no block depends on the symbol.
    pub fn is_zero(&self) -> bool {
        self.blocks.iter().all(|b| b.entries.is_empty())
    }
}

/// The partials of `mx` with respect to each of `model.parameter_symbols()`,
/// in that order; an exact-arithmetic overflow (a coefficient times a power
/// out of `i128`) is reported on the parameter.
pub fn differentiate(model: &Model, mx: &Matrices) -> syn::Result<Vec<Partial>> {
    let symbols = model.parameter_symbols();
    let index: BTreeMap<Symbol, usize> = symbols.iter().enumerate().map(|(k, s)| (*s, k)).collect();
    let blocks = mx.blocks();
    let mut partials: Vec<Partial> = symbols
        .iter()
        .map(|s| Partial {
            symbol: *s,
            blocks: blocks.map(|b| Sparse::new(b.rows, b.cols)),
        })
        .collect();
    let mut overflowed = BTreeSet::new();
    for (b, block) in blocks.iter().enumerate() {
        for (&(i, j), p) in &block.entries {
            let present: BTreeSet<Symbol> = p.symbols().map(|(s, _)| s).collect();
            for s in present {
                let k = *index
                    .get(&s)
                    .expect("every symbol is a declared parameter or array member");
                let added = p
                    .derivative(s)
                    .and_then(|d| partials[k].blocks[b].add(i, j, &d));
                if added.is_err() {
                    overflowed.insert(s);
                }
            }
        }
    }
    let mut errors = Errors::default();
    for s in overflowed {
        errors.at_span(
            model.param(s).name.span(),
            format!(
                "parameter `{}`: {OVERFLOW} in the derivatives of the matrices",
                model.symbol_name(s)
            ),
        );
    }
    errors.finish()?;
    Ok(partials)
}

#[cfg(test)]
mod tests {
    use super::differentiate;
    use crate::symbolic::{Poly, Rational, Symbol};

    fn compile(decl: crate::parse::ModelDecl) -> (crate::model::Model, Vec<super::Partial>) {
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        let Ok(model) = model else {
            panic!("{:?}", model.err())
        };
        let mx = crate::assemble::assemble(&model);
        let Ok(mx) = mx else { panic!("{:?}", mx.err()) };
        let partials = differentiate(&model, &mx);
        let Ok(partials) = partials else {
            panic!("{:?}", partials.err())
        };
        (model, partials)
    }

    fn p(param: usize, index: Option<usize>) -> Poly {
        Poly::symbol(Symbol { param, index })
    }

    #[test]
    fn partials_of_levers_arrays_and_divisors() {
        let (model, partials) = compile(syn::parse_quote! {
            struct Beam {
                params { m: 2.0, j: 3.0, k: [5.0, 7.0], l: 1.5, b: 4.0, unused: 1.0 }
                dofs { y: mass(m), theta: inertia(j) }
                inputs { w: displacement }
                elements {
                    front: spring(k[0]) between y + l*theta, w;
                    spring(k[1]) on y - theta/b;
                }
                outputs { force_front: force(front) }
            }
        });
        let names: Vec<String> = model
            .parameter_symbols()
            .into_iter()
            .map(|s| model.symbol_name(s))
            .collect();
        assert_eq!(names, ["m", "j", "k[0]", "k[1]", "l", "b", "unused"]);
        let one = Poly::constant(Rational::ONE);
        // dM/dm = [1 0; 0 0]
        assert_eq!(partials[0].blocks[0].entries.len(), 1);
        assert_eq!(partials[0].blocks[0].get(0, 0), Some(&one));
        // dK/dk[0] = [1 l; l l^2], dKw/dk[0] = [-1; -l]
        let l = p(3, None);
        let k0 = &partials[2].blocks;
        assert_eq!(k0[2].get(1, 1), l.mul(&l).ok().as_ref());
        assert_eq!(k0[3].get(1, 0), Some(&l.neg()));
        // the output `k[0] (y + l theta - w)`: d/dk[0] = [1, l] on q, d/dl = [0, k[0]]
        assert_eq!(k0[6].get(0, 1), Some(&l));
        assert_eq!(partials[4].blocks[6].get(0, 1), Some(&p(2, Some(0))));
        assert!(partials[4].blocks[6].get(0, 0).is_none());
        // K(theta, theta) += k[1] / b^2: d/db = -2 k[1] / b^3
        let b = p(4, None);
        let b3 = b.mul(&b).and_then(|b2| b2.mul(&b)).unwrap_or_default();
        let two = Poly::constant(Rational::integer(-2));
        let expected = two
            .mul(&p(2, Some(1)))
            .ok()
            .and_then(|t| t.div(&b3).ok().flatten());
        assert_eq!(partials[5].blocks[2].get(1, 1), expected.as_ref());
        // symmetric blocks stay symmetric
        for partial in &partials {
            for s in &partial.blocks[..3] {
                for (&(i, j), e) in &s.entries {
                    assert_eq!(s.get(j, i), Some(e));
                }
            }
        }
        assert!(partials[6].is_zero());
        assert!(!partials[1].is_zero());
    }

    #[test]
    fn an_overflowing_derivative_is_reported_on_its_parameter() {
        // K = k (1e19 l)^2 = 1e38 k l^2 fits in `i128`; its derivative by l, 2e38 k l, does not
        let out = crate::pipeline::compile(quote::quote! {
            struct Big {
                params { m: 1.0, k: 1.0, l: 1.0 }
                dofs { x: mass(m) }
                elements { spring(k) on 1e19*l*x; }
            }
        });
        let Err((errors, items)) = out else {
            panic!("an overflowing derivative compiled")
        };
        let errors: Vec<String> = errors.into_iter().map(|e| e.to_string()).collect();
        assert_eq!(
            errors,
            [
                "parameter `l`: numbers too large for exact arithmetic in the derivatives of the matrices"
            ]
        );
        // the stand-in still defines the model's API
        assert!(items.to_string().contains("fn derivative"));
    }
}
