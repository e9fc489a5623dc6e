//! The matrices of a model, the assembler's output that the element kinds
//! add to, the differentiator and the code generator read:
//! `M q'' + C q' + K q = -Kw w - Cw w' + Fu u` and the output rows, each a
//! [`Sparse`] matrix of exact polynomials.

use std::collections::BTreeMap;

use crate::linear::{Linear, Signal};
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

/// The pair of matrices an element's coefficient enters: the coordinate
/// block and its coupling to the displacement inputs.
#[derive(Debug, Clone, Copy)]
pub enum Block {
    /// `M` (no coupling: point masses and inerters sit on coordinates only).
    Mass,
    /// `C` and `Cw`.
    Damping,
    /// `K` and `Kw`.
    Stiffness,
}

impl Matrices {
    /// The twelve blocks in a fixed order: `M`, `C`, `K`, `Kw`, `Cw`, `Fu`,
    /// then the output blocks of `q`, `q'`, `q''`, `w`, `w'`, `u`.
    pub fn blocks(&self) -> [&Sparse; 12] {
        let o = &self.out;
        [
            &self.m, &self.c, &self.k, &self.kw, &self.cw, &self.fu, &o.q, &o.v, &o.a, &o.w, &o.wd,
            &o.u,
        ]
    }

    pub fn empty(n: usize, n_w: usize, n_u: usize, n_y: usize) -> Matrices {
        Matrices {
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
            proper: vec![true; n_y],
        }
    }

    /// Adds `coef * g g'` to the coordinate block and `coef * g h'` to its coupling.
    ///
    /// # Panics
    ///
    /// On an input in a mass port: the checker admits coordinates only there
    /// (`M` has no coupling to `w''`).
    pub fn add_outer(&mut self, block: Block, coef: &Poly, d: &Linear) -> Result<(), Overflow> {
        let (target, mut coupling) = match block {
            Block::Mass => (&mut self.m, None),
            Block::Damping => (&mut self.c, Some(&mut self.cw)),
            Block::Stiffness => (&mut self.k, Some(&mut self.kw)),
        };
        for (si, gi) in d {
            let Signal::Q(i) = si else { continue };
            let row = coef.mul(gi)?;
            for (sj, gj) in d {
                match (sj, coupling.as_deref_mut()) {
                    (Signal::Q(j), _) => target.add(*i, *j, &row.mul(gj)?)?,
                    (Signal::W(j), Some(coupling)) => coupling.add(*i, *j, &row.mul(gj)?)?,
                    (other, _) => unreachable!(
                        "{other:?} in a port of {block:?}: the checker admits only coordinates and, off `M`, displacement inputs"
                    ),
                }
            }
        }
        Ok(())
    }

    /// Adds the coordinate part of `g` to column `u` of `Fu`.
    pub fn add_force(&mut self, u: usize, g: &Linear) -> Result<(), Overflow> {
        for (s, p) in g {
            if let Signal::Q(i) = s {
                self.fu.add(*i, u, p)?;
            }
        }
        Ok(())
    }

    /// Adds output `row`, `y = sum of coefficient * signal`.
    pub fn add_output(&mut self, row: usize, expr: &Linear) -> Result<(), Overflow> {
        for (s, p) in expr {
            let (target, col) = match *s {
                Signal::Q(j) => (&mut self.out.q, j),
                Signal::V(j) => (&mut self.out.v, j),
                Signal::A(j) => (&mut self.out.a, j),
                Signal::W(j) => (&mut self.out.w, j),
                Signal::Wd(j) => (&mut self.out.wd, j),
                Signal::U(j) => (&mut self.out.u, j),
            };
            target.add(row, col, p)?;
        }
        Ok(())
    }
}
