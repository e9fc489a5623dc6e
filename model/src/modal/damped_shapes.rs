//! Damped modes of a state-space system with their shapes: the eigenvector
//! of each eigenvalue by inverse iteration, and the states that dominate it.

use std::ops::Deref;

use nalgebra::{Complex, DMatrix, DVector};

use super::damped::DampedMode;
use crate::{Error, Result};

/// Inverse-iteration steps; the shift is within rounding of the eigenvalue,
/// so the first step already gives the eigenvector to working accuracy and
/// the others only remove what the start vector had of the rest.
const STEPS: usize = 3;

/// States shown per mode by `Display`, and the share (of `|v_i|^2`) from
/// which a state after the first counts as dominant.
const MAX_SHOWN: usize = 3;
const SHOWN_SHARE: f64 = 0.25;

/// The damped modes of a state-space system ([`damped_of`](super::damped_of)):
/// each [`DampedMode`] (it dereferences to the slice of them, sorted by
/// natural frequency, one entry per conjugate pair) with its shape, the
/// eigenvector of the state matrix scaled so that its largest entry is 1,
/// and the states that dominate it.
///
/// # Examples
///
/// ```
/// use lumped_model::{StateSpace, modal};
/// use nalgebra::DMatrix;
///
/// // x'' + 0.2 x' + 100 x = 0, states named
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -100.0, -0.2]);
/// let sys = StateSpace::new(a, DMatrix::zeros(2, 1), DMatrix::identity(2, 2), DMatrix::zeros(2, 1))?
///     .with_state_names(["x", "v(x)"])?;
/// let modes = modal::damped_of(&sys)?;
/// assert!((modes[0].natural_frequency() - 10.0).abs() < 1e-12);
/// // the velocity is 10 times the displacement at 10 rad/s
/// assert_eq!(modes.dominant_name(0), Some("v(x)"));
/// let shape = modes.shape(0).unwrap();
/// assert!((shape[0].norm() - 0.1).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DampedModes {
    modes: Vec<DampedMode>,
    shapes: Vec<DVector<Complex<f64>>>,
    names: Vec<String>,
}

impl Deref for DampedModes {
    type Target = [DampedMode];

    fn deref(&self) -> &[DampedMode] {
        &self.modes
    }
}

impl DampedModes {
    /// The modes, sorted by natural frequency.
    pub fn modes(&self) -> &[DampedMode] {
        &self.modes
    }

    /// The shape of mode `i`: the eigenvector of its eigenvalue (the one
    /// with positive imaginary part of a pair), its largest entry 1.
    /// `None` past the last mode.
    pub fn shape(&self, i: usize) -> Option<&DVector<Complex<f64>>> {
        self.shapes.get(i)
    }

    /// Share of each state in mode `i`, `|v_k|^2 / sum |v|^2`; `None` past
    /// the last mode.
    pub fn shares(&self, i: usize) -> Option<Vec<f64>> {
        let shape = self.shapes.get(i)?;
        let total: f64 = shape.iter().map(|v| v.norm_sqr()).sum();
        Some(shape.iter().map(|v| v.norm_sqr() / total).collect())
    }

    /// The state with the largest entry in mode `i`; `None` past the last mode.
    pub fn dominant(&self, i: usize) -> Option<usize> {
        let shape = self.shapes.get(i)?;
        (0..shape.len()).max_by(|&a, &b| shape[a].norm().total_cmp(&shape[b].norm()))
    }

    /// The name of [`dominant`](Self::dominant)`(i)`.
    pub fn dominant_name(&self, i: usize) -> Option<&str> {
        self.names.get(self.dominant(i)?).map(String::as_str)
    }

    /// The names of the states the shapes are over.
    pub fn state_names(&self) -> &[String] {
        &self.names
    }
}

/// A table, one line per mode: natural frequency, damping ratio and the
/// dominant states with their shares.
///
/// ```
/// use lumped_model::{StateSpace, modal};
/// use nalgebra::DMatrix;
///
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -100.0, -2.0]);
/// let sys = StateSpace::new(a, DMatrix::zeros(2, 1), DMatrix::identity(2, 2), DMatrix::zeros(2, 1))?
///     .with_state_names(["x", "v(x)"])?;
/// let table = modal::damped_of(&sys)?.to_string();
/// assert!(table.lines().nth(1).unwrap().contains("1.592"));
/// assert!(table.contains("v(x) 99.0%"));
/// # Ok::<(), lumped_model::Error>(())
/// ```
impl std::fmt::Display for DampedModes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::display::sig4;
        writeln!(
            f,
            "{:>4}  {:>12}  {:>10}  dominant states (share)",
            "mode", "fn [Hz]", "zeta"
        )?;
        for (i, mode) in self.modes.iter().enumerate() {
            let shares = self.shares(i).unwrap_or_default();
            let mut order: Vec<usize> = (0..shares.len()).collect();
            order.sort_by(|&a, &b| shares[b].total_cmp(&shares[a]));
            let dominant = order
                .iter()
                .enumerate()
                .take_while(|&(rank, &k)| rank == 0 || shares[k] >= SHOWN_SHARE)
                .take(MAX_SHOWN)
                .map(|(_, &k)| format!("{} {:.1}%", self.names[k], 100.0 * shares[k]))
                .collect::<Vec<_>>()
                .join(", ");
            writeln!(
                f,
                "{i:>4}  {:>12}  {:>10}  {dominant}",
                sig4(mode.natural_frequency_hz()),
                sig4(mode.damping_ratio())
            )?;
        }
        Ok(())
    }
}

/// The modes of `a` with their shapes over the states `names`: `a` is
/// reduced once to Hessenberg form `H = Q' A Q`, each eigenvector found on
/// `H` in `O(n^2)` and mapped back by `Q`.
pub(super) fn with_shapes(
    a: &DMatrix<f64>,
    modes: Vec<DampedMode>,
    names: Vec<String>,
) -> Result<DampedModes> {
    if a.is_empty() {
        // no states, no modes (nalgebra's Hessenberg form refuses 0 x 0)
        return Ok(DampedModes {
            modes,
            shapes: Vec::new(),
            names,
        });
    }
    let hessenberg = a.clone().hessenberg();
    let (q, h) = (hessenberg.q(), hessenberg.h());
    let q = q.map(|x| Complex::new(x, 0.0));
    let shapes = modes
        .iter()
        .map(|m| eigenvector(&h, m.eigenvalue()).map(|y| normalized(&q * y)))
        .collect::<Result<Vec<_>>>()?;
    Ok(DampedModes {
        modes,
        shapes,
        names,
    })
}

/// The eigenvector of the upper Hessenberg `h` for its computed eigenvalue
/// `lambda`, by inverse iteration on `h - mu I` with `mu` a few rounding
/// units off `lambda` (at `lambda` itself the factorization may meet an
/// exact zero pivot).
fn eigenvector(h: &DMatrix<f64>, lambda: Complex<f64>) -> Result<DVector<Complex<f64>>> {
    let n = h.nrows();
    let scale = h
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()))
        .max(lambda.norm());
    let start = || DVector::from_fn(n, |i, _| Complex::new(1.0 + i as f64 / n as f64, 0.0));
    if scale == 0.0 {
        // the zero matrix: every unit vector is an eigenvector
        let mut v = DVector::from_element(n, Complex::new(0.0, 0.0));
        if n > 0 {
            v[0] = Complex::new(1.0, 0.0);
        }
        return Ok(v);
    }
    for offset in [1e2, 1e5, 1e8] {
        let mu = lambda + Complex::new(1.0, 1.0) * (offset * f64::EPSILON * scale);
        let Some(lu) = HessenbergLu::new(h, mu) else {
            continue;
        };
        // start with no special relation to any eigenvector
        let mut v = start();
        let solved = (0..STEPS).all(|_| match lu.solve(&v) {
            Some(x) => {
                v = normalized(x);
                true
            }
            None => false,
        });
        if solved {
            return Ok(v);
        }
    }
    Err(Error::NoConvergence {
        algorithm: "inverse iteration for a damped mode shape",
        iterations: STEPS,
        residual: f64::INFINITY,
    })
}

/// `P (H - mu I) = L U` of an upper Hessenberg `H` by Gaussian elimination
/// with partial pivoting between neighbouring rows: `O(n^2)`.
struct HessenbergLu {
    /// `U`, row-major, full rows (the entries left of the diagonal are zero).
    u: Vec<Complex<f64>>,
    /// At step `k`: whether rows `k` and `k + 1` were interchanged, and the
    /// multiplier that eliminated the entry below the pivot.
    steps: Vec<(bool, Complex<f64>)>,
    n: usize,
}

impl HessenbergLu {
    fn new(h: &DMatrix<f64>, mu: Complex<f64>) -> Option<Self> {
        let n = h.nrows();
        let zero = Complex::new(0.0, 0.0);
        let row = |i: usize| -> Vec<Complex<f64>> {
            (0..n)
                .map(|j| Complex::new(h[(i, j)], 0.0) - if i == j { mu } else { zero })
                .collect()
        };
        let mut u = vec![zero; n * n];
        let mut steps = Vec::with_capacity(n.saturating_sub(1));
        let mut pending = if n > 0 { row(0) } else { Vec::new() };
        for k in 0..n.saturating_sub(1) {
            let mut next = row(k + 1);
            let swap = next[k].norm() > pending[k].norm();
            if swap {
                std::mem::swap(&mut pending, &mut next);
            }
            // `pending` is row k of U, `next` loses l of it
            if pending[k] == zero {
                return None;
            }
            let l = next[k] / pending[k];
            for j in k..n {
                let p = pending[j];
                next[j] -= l * p;
            }
            u[k * n..(k + 1) * n].copy_from_slice(&pending);
            steps.push((swap, l));
            pending = next;
        }
        if n > 0 {
            u[(n - 1) * n..].copy_from_slice(&pending);
        }
        Some(Self { u, steps, n })
    }

    /// `(H - mu I)^-1 b`, or `None` on a zero pivot or a non-finite result.
    fn solve(&self, b: &DVector<Complex<f64>>) -> Option<DVector<Complex<f64>>> {
        let n = self.n;
        let mut y = b.clone();
        for (k, &(swap, l)) in self.steps.iter().enumerate() {
            if swap {
                y.swap_rows(k, k + 1);
            }
            let top = y[k];
            y[k + 1] -= l * top;
        }
        for i in (0..n).rev() {
            let row = &self.u[i * n..(i + 1) * n];
            let mut sum = y[i];
            for j in i + 1..n {
                sum -= row[j] * y[j];
            }
            if row[i] == Complex::new(0.0, 0.0) {
                return None;
            }
            y[i] = sum / row[i];
        }
        y.iter()
            .all(|z| z.re.is_finite() && z.im.is_finite())
            .then_some(y)
    }
}

/// `x` divided by its entry of largest modulus, so that entry is 1.
fn normalized(x: DVector<Complex<f64>>) -> DVector<Complex<f64>> {
    let k = (0..x.len())
        .max_by(|&a, &b| x[a].norm().total_cmp(&x[b].norm()))
        .unwrap_or(0);
    let pivot = x[k];
    if pivot.norm() == 0.0 {
        return x;
    }
    x.map(|z| z / pivot)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-DoF chain `m1 = 1, m2 = 2, k = 100, 200, c = 1, 2`: the shape of
    /// each damped mode satisfies `(A - lambda I) v = 0` to rounding and
    /// its velocity part is `lambda` times its displacement part.
    #[test]
    fn shapes_are_eigenvectors_of_the_state_matrix() {
        let (m1, m2, k1, k2, c1, c2) = (1.0, 2.0, 100.0, 200.0, 1.0, 2.0);
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -(k1 + k2) / m1, k2 / m1, -(c1 + c2) / m1, c2 / m1,
            k2 / m2, -k2 / m2, c2 / m2, -c2 / m2,
        ]);
        let modes = super::super::damped(&a).unwrap();
        let names = ["q1", "q2", "v1", "v2"].map(String::from).to_vec();
        let shaped = with_shapes(&a, modes, names).unwrap();
        assert_eq!(shaped.len(), 2);
        for i in 0..2 {
            let lambda = shaped[i].eigenvalue();
            let v = shaped.shape(i).unwrap();
            let ac = a.map(|x| Complex::new(x, 0.0));
            let residual = (&ac * v - v * lambda).norm();
            assert!(residual < 1e-12 * 300.0, "{residual}");
            for q in 0..2 {
                assert!((v[q + 2] - v[q] * lambda).norm() < 1e-12 * lambda.norm());
            }
            let largest = v.iter().map(|z| z.norm()).fold(0.0, f64::max);
            assert!((largest - 1.0).abs() < 1e-15);
        }
        let shares = shaped.shares(0).unwrap();
        assert!((shares.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    }

    /// A free mass: the double eigenvalue 0 (a Jordan block) has the one
    /// eigenvector of a rigid displacement.
    #[test]
    fn a_rigid_body_mode_is_a_displacement() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let modes = super::super::damped(&a).unwrap();
        let shaped = with_shapes(&a, modes, vec!["x".into(), "v(x)".into()]).unwrap();
        for i in 0..shaped.len() {
            let v = shaped.shape(i).unwrap();
            assert!((v[0] - Complex::new(1.0, 0.0)).norm() < 1e-12);
            assert!(v[1].norm() < 1e-6, "{}", v[1]);
            assert_eq!(shaped.dominant_name(i), Some("x"));
        }
    }

    /// A damped chain of 40 masses (80 states, spread spectrum): every shape
    /// found on the Hessenberg form is an eigenvector of `A` itself.
    #[test]
    fn shapes_of_a_long_chain_are_eigenvectors() {
        let n = 40;
        let k = DMatrix::from_fn(n, n, |i, j| match (i == j, i.abs_diff(j) == 1) {
            (true, _) if i + 1 == n => 1e4,
            (true, _) => 2e4,
            (false, true) => -1e4,
            _ => 0.0,
        });
        let c = DMatrix::identity(n, n) * 0.1 + &k * 1e-4;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&c));
        let modes = super::super::damped(&a).unwrap();
        let names = (0..2 * n).map(|i| format!("x{i}")).collect();
        let shaped = with_shapes(&a, modes, names).unwrap();
        assert_eq!(shaped.len(), n);
        let ac = a.map(|x| Complex::new(x, 0.0));
        let norm = a.amax() * (2 * n) as f64;
        for i in 0..n {
            let (lambda, v) = (shaped[i].eigenvalue(), shaped.shape(i).unwrap());
            let residual = (&ac * v - v * lambda).norm();
            assert!(residual < 1e-12 * norm, "mode {i}: {residual:e}");
        }
    }
}
