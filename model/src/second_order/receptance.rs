//! Frequency response of a second-order model straight from its matrices.
//!
//! Under harmonic inputs `w = W e^{j omega t}`, `u = U e^{j omega t}` the
//! steady state `q = Q e^{j omega t}` solves
//!
//! ```text
//! Z(omega) Q = -(Kw + j omega Cw) W + Fu U,     Z(omega) = K - omega^2 M + j omega C
//! ```
//!
//! and the outputs are
//!
//! ```text
//! Y = (Cq + j omega Cv - omega^2 Ca) Q + (Dw + j omega Dwd) W + Du U,
//! ```
//!
//! so an output that needs the rate `w'` (an acceleration under
//! damper-coupled base motion, a force across a damper on a prescribed
//! motion) is as exact as any other: the rate is `j omega W`, folded into
//! the displacement column. `Z` is complex symmetric; it is factored once per
//! frequency by LU with partial pivoting: dense (`linalg::complex_lu`,
//! `O(n^3)`, small next to the `2n` states of a realization for the model
//! sizes of this crate), or banded (`linalg::banded_lu`, `O(n b^2)`) when
//! `M`, `C` and `K` couple each coordinate only to its `b` neighbours, as
//! in a chain.

use nalgebra::{Complex, DMatrix};

use super::checked::CheckedModel;
use crate::linalg::banded_lu::{self, BandedLu};
use crate::linalg::complex_lu::ComplexLu;
use crate::state_space::frequency_response::{FrequencyResponse, responses_at};
use crate::state_space::names::position;
use crate::{Error, Result, SecondOrderModel, check};

/// The response of every declared output to every input `[w..., u...]`.
pub(crate) fn frequency_response<S: SecondOrderModel + ?Sized>(
    model: &S,
    omega: &[f64],
) -> Result<FrequencyResponse> {
    let checked = CheckedModel::new(model)?;
    check::frequencies(omega)?;
    // omega^2 M must stay finite (omega beyond about 1e150 rad/s would overflow)
    let mass = checked.m.amax();
    if let Some(k) = omega.iter().position(|w| !(w * w * mass).is_finite()) {
        return Err(Error::InvalidArgument {
            name: "omega",
            reason: format!("omega[{k}] = {}: omega^2 M overflows", omega[k]),
        });
    }
    let mut solver = Solver::new(&checked, omega.len());
    let values = responses_at(omega, "K - w^2 M + j w C", |w| {
        response_at(&checked, w, &mut solver)
    })?;
    let inputs = checked
        .w_names
        .iter()
        .cloned()
        .chain(model.force_input_names().into_iter().map(str::to_owned))
        .collect();
    Ok(FrequencyResponse::new(
        omega.to_vec(),
        values,
        checked.output_names,
        inputs,
    ))
}

/// The response of the output `output` to the input `input` (either kind).
pub(crate) fn transmissibility<S: SecondOrderModel + ?Sized>(
    model: &S,
    input: &str,
    output: &str,
    omega: &[f64],
) -> Result<Vec<Complex<f64>>> {
    let inputs = model.proper_input_names();
    let outputs: Vec<String> = model
        .output_names()
        .into_iter()
        .map(str::to_owned)
        .collect();
    // names first, so that a typo is reported before any numerics run
    let column = position("input", &inputs, input)?;
    let row = position("output", &outputs, output)?;
    Ok(frequency_response(model, omega)?.response(row, column))
}

/// `p x (n_w + n_u)` response at one frequency, `None` when `Z` is singular
/// to working precision.
fn response_at(model: &CheckedModel, w: f64, solver: &mut Solver) -> Option<DMatrix<Complex<f64>>> {
    let n = model.n();
    let (n_w, n_u) = (model.kw.ncols(), model.fu.ncols());
    let w2 = w * w;
    let rhs = DMatrix::from_fn(n, n_w + n_u, |i, j| {
        if j < n_w {
            -Complex::new(model.kw[(i, j)], w * model.cw[(i, j)])
        } else {
            Complex::new(model.fu[(i, j - n_w)], 0.0)
        }
    });
    let x = solver.solve(model, w, &rhs)?;
    let out = &model.out;
    let p = out.n_outputs();
    let map = DMatrix::from_fn(p, n, |i, j| {
        Complex::new(out.q[(i, j)] - w2 * out.a[(i, j)], w * out.v[(i, j)])
    });
    let direct = DMatrix::from_fn(p, n_w + n_u, |i, j| {
        if j < n_w {
            Complex::new(out.w[(i, j)], w * out.wd[(i, j)])
        } else {
            Complex::new(out.u[(i, j - n_w)], 0.0)
        }
    });
    Some(map * x + direct)
}

/// The factorization of `Z = K - w^2 M + j w C` at each frequency: dense,
/// or banded when `M`, `C` and `K` share a band narrow enough that the
/// banded LU costs fewer operations (a chain: three diagonals). Both pivot
/// on the largest modulus and judge a pivot against its row's terms alike.
enum Solver {
    Dense(ComplexLu),
    Banded {
        lu: BandedLu,
        /// `K`, `M` and `C` gathered in the layout of the banded factors.
        kmc: [Vec<f64>; 3],
    },
}

impl Solver {
    /// The cheaper factorization for `frequencies` evaluations of `model`.
    fn new(model: &CheckedModel, frequencies: usize) -> Self {
        let n = model.n();
        let (lower, upper) = banded_lu::bandwidths(&[&model.k, &model.m, &model.c]);
        let (factor, solve) = banded_lu::flops(n, lower, upper);
        let columns = (model.kw.ncols() + model.fu.ncols()) as f64;
        let nf = n as f64;
        // the dense loops: n^3 / 3 complex multiply-adds, n^2 a solve
        let dense = 8.0 * nf.powi(3) / 3.0 + nf * nf * 6.0 + columns * 8.0 * nf * nf;
        if frequencies == 0 || factor + columns * solve >= dense {
            return Self::Dense(ComplexLu::new(n));
        }
        let lu = BandedLu::new(n, lower, upper);
        let kmc = [
            lu.gather(&model.k),
            lu.gather(&model.m),
            lu.gather(&model.c),
        ];
        Self::Banded { lu, kmc }
    }

    /// `Z^-1 R` for `Z = K - w^2 M + j w C`, `None` when `Z` is singular to
    /// working precision (see [`ComplexLu::factor`]) or the solution is not
    /// finite.
    fn solve(
        &mut self,
        model: &CheckedModel,
        w: f64,
        rhs: &DMatrix<Complex<f64>>,
    ) -> Option<DMatrix<Complex<f64>>> {
        let mut column = vec![Complex::new(0.0, 0.0); rhs.nrows()];
        let mut x = rhs.clone();
        match self {
            Self::Dense(lu) => {
                let (k, m, c) = (&model.k, &model.m, &model.c);
                lu.set_dynamic_stiffness(w, |i, j| (k[(i, j)], m[(i, j)], c[(i, j)]));
                if !lu.factor() {
                    return None;
                }
                for mut col in x.column_iter_mut() {
                    column.iter_mut().zip(col.iter()).for_each(|(v, r)| *v = *r);
                    lu.solve(&mut column);
                    col.iter_mut().zip(&column).for_each(|(r, v)| *r = *v);
                }
            }
            Self::Banded { lu, kmc: [k, m, c] } => {
                lu.set_dynamic_stiffness(w, k, m, c);
                if !lu.factor() {
                    return None;
                }
                for mut col in x.column_iter_mut() {
                    column.iter_mut().zip(col.iter()).for_each(|(v, r)| *v = *r);
                    lu.solve(&mut column);
                    col.iter_mut().zip(&column).for_each(|(r, v)| *r = *v);
                }
            }
        }
        x.iter()
            .all(|v| v.re.is_finite() && v.im.is_finite())
            .then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OutputMap, SecondOrderSystem};

    /// A mass on a spring and damper to the base motion `w`, with outputs
    /// displacement, absolute acceleration (needs `w'`) and the force the
    /// damper and spring put on the base.
    fn base_excited(m: f64, c: f64, k: f64) -> SecondOrderSystem {
        let one = |v| DMatrix::from_element(1, 1, v);
        let mut out = OutputMap::zeros(3, 1, 1, 0);
        out.q[(0, 0)] = 1.0;
        out.a[(1, 0)] = 1.0;
        // force on the base: k (q - w) + c (q' - w')
        out.q[(2, 0)] = k;
        out.v[(2, 0)] = c;
        out.w[(2, 0)] = -k;
        out.wd[(2, 0)] = -c;
        SecondOrderSystem::new(one(m), one(c), one(k))
            .and_then(|s| s.with_displacement_inputs(["w"], one(-k), one(-c)))
            .and_then(|s| s.with_outputs(["x", "acc", "force"], out))
            .expect("valid")
    }

    #[test]
    fn base_excitation_matches_the_closed_form_transmissibility() -> Result<()> {
        let (m, c, k) = (12.0, 30.0, 4.0e4);
        let sys = base_excited(m, c, k);
        let omega: Vec<f64> = (0..120).map(|i| f64::from(i) * 0.8).collect();
        let fr = sys.frequency_response(&omega)?;
        assert_eq!(fr.input_names(), ["w"]);
        assert_eq!(fr.output_names(), ["x", "acc", "force"]);
        for (i, &w) in omega.iter().enumerate() {
            let num = Complex::new(k, c * w);
            let t = num / Complex::new(k - m * w * w, c * w);
            let g = fr.at(i);
            assert!((g[(0, 0)] - t).norm() <= 1e-13 * t.norm());
            let acc = t * (-w * w);
            assert!((g[(1, 0)] - acc).norm() <= 1e-12 * acc.norm().max(1e-12));
            // the base carries the inertia force: -m x'' = m w^2 T
            let force = num * (t - 1.0);
            assert!((g[(2, 0)] - force).norm() <= 1e-9 * force.norm().max(1.0));
        }
        let acc = sys.transmissibility("w", "acc", &omega)?;
        assert_eq!(acc, fr.response(1, 0));
        Ok(())
    }

    #[test]
    fn names_frequencies_and_resonances_are_checked() {
        let sys = base_excited(1.0, 0.0, 4.0);
        assert!(matches!(
            sys.frequency_response(&[1e200]),
            Err(Error::InvalidArgument { name: "omega", .. })
        ));
        let err = sys.transmissibility("w", "velocity", &[1.0]).unwrap_err();
        assert!(
            matches!(&err, Error::UnknownName { kind: "output", known, .. } if known.len() == 3),
            "{err}"
        );
        assert!(err.to_string().contains("`acc`"));
        assert!(matches!(
            sys.transmissibility("road", "x", &[1.0]),
            Err(Error::UnknownName { kind: "input", .. })
        ));
        assert!(matches!(
            sys.frequency_response(&[f64::NAN]),
            Err(Error::InvalidArgument { name: "omega", .. })
        ));
        // undamped at its natural frequency 2 rad/s
        assert!(matches!(
            sys.frequency_response(&[2.0]),
            Err(Error::SingularFrequencies { regular: 0, .. })
        ));
    }

    /// A chain of 12 graded masses with springs to the next two neighbours
    /// (five diagonals) takes the banded solve; it equals the dense one, and
    /// an undamped mode exactly on a frequency is refused by both.
    #[test]
    fn a_banded_chain_is_solved_as_by_the_dense_lu() -> Result<()> {
        let n = 12;
        let mut k = DMatrix::zeros(n, n);
        k[(0, 0)] = 3e5;
        for d in 1..=2 {
            for i in 0..n - d {
                let v = 10f64.powi(2 + (i as i32 * 5 + d as i32) % 6);
                k[(i, i)] += v;
                k[(i + d, i + d)] += v;
                k[(i, i + d)] -= v;
                k[(i + d, i)] -= v;
            }
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                10f64.powi(i as i32 % 4)
            } else {
                0.0
            }
        });
        let mut fu = DMatrix::zeros(n, 2);
        fu[(n - 1, 0)] = 1.0;
        fu[(3, 1)] = 2.0;
        let mut out = OutputMap::zeros(2, n, 0, 2);
        out.q[(0, 0)] = 1.0;
        out.v[(1, 5)] = 1.0;
        let model = |c: DMatrix<f64>| {
            SecondOrderSystem::new(m.clone(), c, k.clone())
                .and_then(|s| s.with_force_inputs(["f", "g"], fu.clone()))
                .and_then(|s| s.with_outputs(["x0", "v5"], out.clone()))
        };
        let damped = model(&m * 0.2 + &k * 1e-4)?;
        let checked = CheckedModel::new(&damped)?;
        let mut banded = Solver::new(&checked, 1);
        assert!(matches!(banded, Solver::Banded { .. }));
        let mut dense = Solver::Dense(ComplexLu::new(n));
        for w in [0.0, 0.3, 2.0, 17.0, 140.0, 900.0, 1e4] {
            let got = response_at(&checked, w, &mut banded).expect("regular");
            let want = response_at(&checked, w, &mut dense).expect("regular");
            let size = want.iter().fold(0.0_f64, |big, z| big.max(z.norm()));
            let gap = (&got - &want)
                .iter()
                .fold(0.0_f64, |big, z| big.max(z.norm()));
            assert!(gap <= 1e-12 * size, "{w}: {gap:e} of {size:e}");
        }
        let undamped = model(DMatrix::zeros(n, n))?;
        let modes = crate::modal::undamped_of(&undamped)?;
        let checked = CheckedModel::new(&undamped)?;
        let mut banded = Solver::new(&checked, 1);
        for &w in modes.angular_frequencies().iter().take(4) {
            assert!(response_at(&checked, w, &mut banded).is_none(), "{w}");
            assert!(response_at(&checked, w, &mut Solver::Dense(ComplexLu::new(n))).is_none());
        }
        Ok(())
    }
}
