//! Linear forms over the signals of a model, shared by every stage after
//! parsing: a [`Linear`] combination of signals (a port, a deflection, an
//! output) and an [`Affine`] one, a lowered expression that may also carry a
//! constant. Coefficients are polynomials in the parameters.

use std::collections::BTreeMap;

use crate::symbolic::{Overflow, Poly, Rational};

/// A signal an output or port may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Signal {
    /// Coordinate `q[i]`.
    Q(usize),
    /// Velocity `q'[i]`.
    V(usize),
    /// Acceleration `q''[i]`.
    A(usize),
    /// Displacement input `w[i]`.
    W(usize),
    /// Rate of a displacement input `w'[i]`.
    Wd(usize),
    /// Force input `u[i]`.
    U(usize),
}

/// A linear combination of signals with polynomial coefficients.
pub type Linear = BTreeMap<Signal, Poly>;

/// A lowered expression: signals plus a constant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Affine {
    pub signals: Linear,
    pub constant: Poly,
}

impl Affine {
    pub fn constant(p: Poly) -> Affine {
        Affine {
            signals: Linear::new(),
            constant: p,
        }
    }

    pub fn signal(s: Signal) -> Affine {
        let mut signals = Linear::new();
        signals.insert(s, Poly::constant(Rational::ONE));
        Affine {
            signals,
            constant: Poly::zero(),
        }
    }

    pub fn from_linear(signals: Linear) -> Affine {
        Affine {
            signals,
            constant: Poly::zero(),
        }
    }

    pub fn is_constant(&self) -> bool {
        self.signals.is_empty()
    }

    pub fn add(&self, o: &Affine) -> Result<Affine, Overflow> {
        let mut out = self.clone();
        for (s, p) in &o.signals {
            let sum = out.signals.get(s).cloned().unwrap_or_default().add(p)?;
            if sum.is_zero() {
                out.signals.remove(s);
            } else {
                out.signals.insert(*s, sum);
            }
        }
        out.constant.add_assign(&o.constant)?;
        Ok(out)
    }

    pub fn scale(&self, k: &Poly) -> Result<Affine, Overflow> {
        let mut signals = Linear::new();
        for (s, p) in &self.signals {
            let v = p.mul(k)?;
            if !v.is_zero() {
                signals.insert(*s, v);
            }
        }
        Ok(Affine {
            signals,
            constant: self.constant.mul(k)?,
        })
    }

    pub fn neg(&self) -> Affine {
        Affine {
            signals: self.signals.iter().map(|(s, p)| (*s, p.neg())).collect(),
            constant: self.constant.neg(),
        }
    }
}
