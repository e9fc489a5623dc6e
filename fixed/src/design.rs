//! The steps of a design between discretization and gain, in `const fn`:
//! name lookup, input and output selection, integral augmentation, the
//! closed loop, and the controllers a gain gives.

use nalgebra::SMatrix;

use crate::FixedDiscrete;
use crate::mat::{self, Cols, mat, mul};

/// The position of `name` in `names`, in `const` context: with the name
/// arrays `model!` generates (`FORCE_INPUTS`, `DISPLACEMENT_INPUTS`,
/// `PROPER_OUTPUTS`, ...) a design selects its signals by name.
///
/// # Panics
///
/// When `name` is not in `names` (a compile error in a `const` item).
///
/// # Examples
///
/// ```
/// use lumped_fixed::index_of;
///
/// const OUTPUTS: [&str; 2] = ["travel", "occupant_acc"];
/// const TRAVEL: usize = index_of(&OUTPUTS, "travel");
/// assert_eq!(TRAVEL, 0);
/// assert_eq!(index_of(&OUTPUTS, "occupant_acc"), 1);
/// ```
pub const fn index_of(names: &[&str], name: &str) -> usize {
    let mut i = 0;
    while i < names.len() {
        if str_eq(names[i], name) {
            return i;
        }
        i += 1;
    }
    panic!("index_of: no signal of that name")
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The subsystem from the inputs `inputs` to the outputs `outputs` (by
/// index, in the order given; an index may repeat).
///
/// # Panics
///
/// When an index is out of range.
///
/// # Examples
///
/// ```
/// use lumped_fixed::{FixedDiscrete, select};
/// use nalgebra::SMatrix;
///
/// const SYS: FixedDiscrete<1, 2, 2> = FixedDiscrete {
///     a: SMatrix::<f64, 1, 1>::new(0.5),
///     b: SMatrix::<f64, 1, 2>::new(1.0, 2.0),
///     c: SMatrix::<f64, 2, 1>::new(3.0, 4.0),
///     d: SMatrix::<f64, 2, 2>::new(0.0, 0.1, 0.2, 0.3),
///     ts: 0.01,
/// };
/// const SUB: FixedDiscrete<1, 1, 1> = select(&SYS, [1], [0]);
/// assert_eq!((SUB.b[(0, 0)], SUB.c[(0, 0)], SUB.d[(0, 0)]), (2.0, 3.0, 0.1));
/// ```
pub const fn select<
    const N: usize,
    const M: usize,
    const P: usize,
    const MS: usize,
    const PS: usize,
>(
    sys: &FixedDiscrete<N, M, P>,
    inputs: [usize; MS],
    outputs: [usize; PS],
) -> FixedDiscrete<N, MS, PS> {
    let (b, c, d) = (&sys.b.data.0, &sys.c.data.0, &sys.d.data.0);
    let mut bs = [[0.0; N]; MS];
    let mut cs = [[0.0; PS]; N];
    let mut ds = [[0.0; PS]; MS];
    let mut j = 0;
    while j < MS {
        if inputs[j] >= M {
            panic!("select: input index out of range");
        }
        bs[j] = b[inputs[j]];
        j += 1;
    }
    let mut i = 0;
    while i < PS {
        if outputs[i] >= P {
            panic!("select: output index out of range");
        }
        let mut k = 0;
        while k < N {
            cs[k][i] = c[k][outputs[i]];
            k += 1;
        }
        j = 0;
        while j < MS {
            ds[j][i] = d[inputs[j]][outputs[i]];
            j += 1;
        }
        i += 1;
    }
    FixedDiscrete {
        a: sys.a,
        b: mat(bs),
        c: mat(cs),
        d: mat(ds),
        ts: sys.ts,
    }
}

/// The system with an integrator of each output in `outputs` appended to
/// its states, as the run-time `lumped_model::control::augment_integral`:
/// `x_i[k+1] = x_i[k] + ts y[k]` (with `y = C x + D u`), and the
/// integrals appended to the outputs. The augmented sizes are written by
/// the caller (arithmetic on const generics is not stable): `N2 = N + K`
/// and `P2 = P + K`, checked at compile time.
///
/// # Panics
///
/// When an output index is out of range. Wrong `N2` or `P2` are a
/// compile error.
///
/// # Examples
///
/// ```
/// use lumped_fixed::{FixedDiscrete, augment_integral};
/// use nalgebra::SMatrix;
///
/// const SYS: FixedDiscrete<1, 1, 1> = FixedDiscrete {
///     a: SMatrix::<f64, 1, 1>::new(0.9),
///     b: SMatrix::<f64, 1, 1>::new(1.0),
///     c: SMatrix::<f64, 1, 1>::new(2.0),
///     d: SMatrix::<f64, 1, 1>::new(0.0),
///     ts: 0.01,
/// };
/// const AUG: FixedDiscrete<2, 1, 2> = augment_integral(&SYS, [0]);
/// assert_eq!(AUG.a, SMatrix::<f64, 2, 2>::new(0.9, 0.0, 0.02, 1.0));
/// assert_eq!(AUG.c, SMatrix::<f64, 2, 2>::new(2.0, 0.0, 0.0, 1.0));
/// ```
///
/// ```compile_fail
/// # use lumped_fixed::{FixedDiscrete, augment_integral};
/// # use nalgebra::SMatrix;
/// # const SYS: FixedDiscrete<1, 1, 1> = FixedDiscrete {
/// #     a: SMatrix::<f64, 1, 1>::new(0.9), b: SMatrix::<f64, 1, 1>::new(1.0),
/// #     c: SMatrix::<f64, 1, 1>::new(2.0), d: SMatrix::<f64, 1, 1>::new(0.0), ts: 0.01,
/// # };
/// // N2 must be 1 + 1
/// const AUG: FixedDiscrete<3, 1, 2> = augment_integral(&SYS, [0]);
/// ```
pub const fn augment_integral<
    const N: usize,
    const M: usize,
    const P: usize,
    const K: usize,
    const N2: usize,
    const P2: usize,
>(
    sys: &FixedDiscrete<N, M, P>,
    outputs: [usize; K],
) -> FixedDiscrete<N2, M, P2> {
    const {
        assert!(N2 == N + K, "augment_integral: N2 must be N + K");
        assert!(P2 == P + K, "augment_integral: P2 must be P + K");
    }
    let (a, b, c, d) = (&sys.a.data.0, &sys.b.data.0, &sys.c.data.0, &sys.d.data.0);
    let ts = sys.ts;
    let mut a2 = [[0.0; N2]; N2];
    let mut b2 = [[0.0; N2]; M];
    let mut c2 = [[0.0; P2]; N2];
    let mut d2 = [[0.0; P2]; M];
    let mut j = 0;
    while j < N {
        let mut i = 0;
        while i < N {
            a2[j][i] = a[j][i];
            i += 1;
        }
        i = 0;
        while i < P {
            c2[j][i] = c[j][i];
            i += 1;
        }
        j += 1;
    }
    j = 0;
    while j < M {
        let mut i = 0;
        while i < N {
            b2[j][i] = b[j][i];
            i += 1;
        }
        i = 0;
        while i < P {
            d2[j][i] = d[j][i];
            i += 1;
        }
        j += 1;
    }
    let mut k = 0;
    while k < K {
        let out = outputs[k];
        if out >= P {
            panic!("augment_integral: output index out of range");
        }
        j = 0;
        while j < N {
            a2[j][N + k] = ts * c[j][out];
            j += 1;
        }
        a2[N + k][N + k] = 1.0;
        j = 0;
        while j < M {
            b2[j][N + k] = ts * d[j][out];
            j += 1;
        }
        c2[N + k][P + k] = 1.0;
        k += 1;
    }
    FixedDiscrete {
        a: mat(a2),
        b: mat(b2),
        c: mat(c2),
        d: mat(d2),
        ts,
    }
}

/// The closed-loop state matrix `A - B K` of the state feedback `u = -K x`.
///
/// # Examples
///
/// ```
/// use lumped_fixed::closed_loop;
/// use nalgebra::SMatrix;
///
/// const ACL: SMatrix<f64, 1, 1> = closed_loop(
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(2.0),
///     &SMatrix::<f64, 1, 1>::new(0.25),
/// );
/// assert_eq!(ACL[(0, 0)], 0.5);
/// ```
pub const fn closed_loop<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    k: &SMatrix<f64, M, N>,
) -> SMatrix<f64, N, N> {
    mat(mat::sub(&a.data.0, &mul(&b.data.0, &k.data.0)))
}

/// The dynamic controller that applies `u = -K [x; x_i]` to a plant whose
/// states `x` (`NP` of them) are measured, the integrator states `x_i`
/// (`K` of them, the last states of the augmented design model `aug`) being
/// the controller's own: the controller's input is `x`, its output `u`, and
///
/// ```text
/// x_i[k+1] = (A_ii - B_i K_i) x_i + (A_ix - B_i K_x) x,   u = -K_i x_i - K_x x
/// ```
///
/// with `A_i = [A_ix A_ii]`, `B_i` the integrator rows of `aug`, and
/// `K = [K_x K_i]`. The loop it closes is exactly the augmented design's
/// `A - B K`. Returned as a [`FixedDiscrete`] (`a, b, c, d` of the
/// controller, the design's `ts`) for [`Controller::from_design`](crate::Controller).
/// `N2 = NP + K` is checked at compile time.
///
/// # Examples
///
/// ```
/// use lumped_fixed::{FixedDiscrete, augment_integral, integral_state_feedback};
/// use nalgebra::SMatrix;
///
/// const PLANT: FixedDiscrete<1, 1, 1> = FixedDiscrete {
///     a: SMatrix::<f64, 1, 1>::new(0.9),
///     b: SMatrix::<f64, 1, 1>::new(1.0),
///     c: SMatrix::<f64, 1, 1>::new(1.0),
///     d: SMatrix::<f64, 1, 1>::new(0.0),
///     ts: 0.1,
/// };
/// const AUG: FixedDiscrete<2, 1, 2> = augment_integral(&PLANT, [0]);
/// const K: SMatrix<f64, 1, 2> = SMatrix::<f64, 1, 2>::new(0.5, 2.0);
/// const CTRL: FixedDiscrete<1, 1, 1> = integral_state_feedback::<1, 1, 2, 1, 2>(&AUG, &K);
/// assert_eq!(CTRL.a[(0, 0)], 1.0); // the integrator
/// assert!((CTRL.b[(0, 0)] - 0.1).abs() < 1e-16); // ts C
/// assert_eq!((CTRL.c[(0, 0)], CTRL.d[(0, 0)]), (-2.0, -0.5));
/// ```
pub const fn integral_state_feedback<
    const NP: usize,
    const K: usize,
    const N2: usize,
    const M: usize,
    const P2: usize,
>(
    aug: &FixedDiscrete<N2, M, P2>,
    gain: &SMatrix<f64, M, N2>,
) -> FixedDiscrete<K, NP, M> {
    const {
        assert!(N2 == NP + K, "integral_state_feedback: N2 must be NP + K");
    }
    let (a, b, g) = (&aug.a.data.0, &aug.b.data.0, &gain.data.0);
    let mut ac: Cols<K, K> = [[0.0; K]; K];
    let mut bc: Cols<K, NP> = [[0.0; K]; NP];
    let mut cc: Cols<M, K> = [[0.0; M]; K];
    let mut dc: Cols<M, NP> = [[0.0; M]; NP];
    let mut i = 0;
    while i < K {
        // row NP + i of A - B K
        let mut j = 0;
        while j < N2 {
            let mut v = a[j][NP + i];
            let mut m = 0;
            while m < M {
                v -= b[m][NP + i] * g[j][m];
                m += 1;
            }
            if j < NP {
                bc[j][i] = v;
            } else {
                ac[j - NP][i] = v;
            }
            j += 1;
        }
        i += 1;
    }
    let mut j = 0;
    while j < N2 {
        let mut m = 0;
        while m < M {
            if j < NP {
                dc[j][m] = -g[j][m];
            } else {
                cc[j - NP][m] = -g[j][m];
            }
            m += 1;
        }
        j += 1;
    }
    FixedDiscrete {
        a: mat(ac),
        b: mat(bc),
        c: mat(cc),
        d: mat(dc),
        ts: aug.ts,
    }
}

/// The observer-based controller of a plant `sys` (inputs `u`, outputs
/// `y`) with state-feedback gain `K` and predictor-observer gain `L`
/// (`x̂[k+1] = A x̂ + B u + L (y - C x̂ - D u)`, `u = -K x̂`):
///
/// ```text
/// x̂[k+1] = (A - B K - L C + L D K) x̂ + L y,   u = -K x̂
/// ```
///
/// Its input is `y`, its output `u`. `L` is the transpose of a
/// [`dlqr`](crate::dlqr) gain on `(A', C')` (a steady-state Kalman
/// predictor) or any gain that makes `A - L C` stable.
///
/// # Examples
///
/// ```
/// use lumped_fixed::{FixedDiscrete, observer_controller};
/// use nalgebra::SMatrix;
///
/// const PLANT: FixedDiscrete<1, 1, 1> = FixedDiscrete {
///     a: SMatrix::<f64, 1, 1>::new(1.0),
///     b: SMatrix::<f64, 1, 1>::new(1.0),
///     c: SMatrix::<f64, 1, 1>::new(1.0),
///     d: SMatrix::<f64, 1, 1>::new(0.0),
///     ts: 0.1,
/// };
/// const CTRL: FixedDiscrete<1, 1, 1> = observer_controller(
///     &PLANT,
///     &SMatrix::<f64, 1, 1>::new(0.5),
///     &SMatrix::<f64, 1, 1>::new(0.25),
/// );
/// assert_eq!(CTRL.a[(0, 0)], 0.25); // 1 - 0.5 - 0.25
/// assert_eq!((CTRL.b[(0, 0)], CTRL.c[(0, 0)]), (0.25, -0.5));
/// ```
pub const fn observer_controller<const N: usize, const M: usize, const P: usize>(
    sys: &FixedDiscrete<N, M, P>,
    k: &SMatrix<f64, M, N>,
    l: &SMatrix<f64, N, P>,
) -> FixedDiscrete<N, P, M> {
    let (a, b, c, d) = (&sys.a.data.0, &sys.b.data.0, &sys.c.data.0, &sys.d.data.0);
    let (k, l) = (&k.data.0, &l.data.0);
    // A - (B - L D) K - L C
    let bk = mul(&mat::sub(b, &mul(l, d)), k);
    let ac = mat::sub(&mat::sub(a, &bk), &mul(l, c));
    FixedDiscrete {
        a: mat(ac),
        b: mat(*l),
        c: mat(mat::scale(-1.0, k)),
        d: mat([[0.0; M]; P]),
        ts: sys.ts,
    }
}

/// The state weight `Q = sum_p w_p c_p' c_p` that charges each output
/// `y_p = c_p x` (the rows of `C`) by its weight: with Bryson's rule,
/// `w_p = 1 / (largest acceptable y_p)^2`. On a system from
/// [`augment_integral`] the integrals are outputs too, so one call weights
/// both the outputs and their integrals.
///
/// # Examples
///
/// ```
/// use lumped_fixed::output_weight;
/// use nalgebra::SMatrix;
///
/// const C: SMatrix<f64, 2, 2> = SMatrix::<f64, 2, 2>::new(1.0, -1.0, 0.0, 1.0);
/// const Q: SMatrix<f64, 2, 2> = output_weight(&C, [4.0, 1.0]);
/// assert_eq!(Q, SMatrix::<f64, 2, 2>::new(4.0, -4.0, -4.0, 5.0));
/// ```
pub const fn output_weight<const P: usize, const N: usize>(
    c: &SMatrix<f64, P, N>,
    weights: [f64; P],
) -> SMatrix<f64, N, N> {
    let c = &c.data.0;
    let mut q = [[0.0; N]; N];
    let mut j = 0;
    while j < N {
        let mut i = 0;
        while i < N {
            let mut s = 0.0;
            let mut p = 0;
            while p < P {
                s += weights[p] * c[i][p] * c[j][p];
                p += 1;
            }
            q[j][i] = s;
            i += 1;
        }
        j += 1;
    }
    mat(q)
}

/// `A'` in `const` context (nalgebra's `transpose` is not a `const fn`):
/// the observer gain of [`observer_controller`] is the transpose of a
/// [`dlqr`](crate::dlqr) gain on `(A', C')`.
///
/// # Examples
///
/// ```
/// use lumped_fixed::transpose;
/// use nalgebra::SMatrix;
///
/// const A: SMatrix<f64, 1, 2> = SMatrix::<f64, 1, 2>::new(1.0, 2.0);
/// const AT: SMatrix<f64, 2, 1> = transpose(&A);
/// assert_eq!(AT, SMatrix::<f64, 2, 1>::new(1.0, 2.0));
/// ```
pub const fn transpose<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
) -> SMatrix<f64, C, R> {
    mat(mat::transpose(&a.data.0))
}

/// The `N x N` identity in `const` context (nalgebra's `identity` is not a
/// `const fn`).
///
/// # Examples
///
/// ```
/// use lumped_fixed::identity;
/// use nalgebra::SMatrix;
///
/// const I: SMatrix<f64, 3, 3> = identity();
/// assert_eq!(I, SMatrix::<f64, 3, 3>::identity());
/// ```
pub const fn identity<const N: usize>() -> SMatrix<f64, N, N> {
    mat(mat::identity())
}
