//! A discrete controller that runs without `std` and without an allocator.

use core::fmt::Debug;
use core::ops::{Add, Mul, Sub};

use nalgebra::SMatrix;

use crate::FixedDiscrete;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// The number types a [`Controller`] computes in: `f64` and `f32` (sealed).
///
/// # Examples
///
/// ```
/// use lumped_fixed::Scalar;
///
/// fn round<T: Scalar>(v: f64) -> f64 {
///     T::from_f64(v).to_f64()
/// }
/// assert_eq!(round::<f64>(0.1), 0.1);
/// assert_ne!(round::<f32>(0.1), 0.1);
/// ```
pub trait Scalar:
    sealed::Sealed
    + Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// The nearest value to `v` (rounded to nearest for `f32`).
    fn from_f64(v: f64) -> Self;
    /// The value as `f64` (exact).
    fn to_f64(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn from_f64(v: f64) -> Self {
        v
    }
    fn to_f64(self) -> f64 {
        self
    }
}

impl Scalar for f32 {
    const ZERO: Self = 0.0;
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

/// How a [`Controller`] stores and updates its state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// `x[k+1] = A x[k] + B y[k]`: `A` stored as it is.
    Shift,
    /// The delta operator `δ = (z - 1) / ts`:
    /// `x[k+1] = x[k] + ts (A_δ x[k] + B_δ y[k])` with `A_δ = (A - I) / ts`
    /// and `B_δ = B / ts` computed in `f64` before rounding to the
    /// controller's number type. At a high sampling rate the poles of `A`
    /// crowd at `z = 1` and `A`'s entries near one lose their low digits in
    /// `f32`; `A - I` keeps them.
    Delta,
}

/// A discrete linear controller `x[k+1] = A x[k] + B y[k]`,
/// `u[k] = C x[k] + D y[k]` with `N` states, `P` inputs (the measurements
/// `y`) and `M` outputs (the commands `u`), computing in `T` (`f64` or
/// `f32`). `no_std`, no allocation, no panic: [`Controller::step`] does a
/// fixed number of multiply-adds.
///
/// Each step computes `u[k]` from `x[k]` and `y[k]`, applies the output
/// limits if any, then updates the state. With limits
/// ([`Controller::with_saturation`]) the states marked as integrators
/// ([`Controller::with_integral_states`]) follow *conditional integration*:
/// when output `j` is clamped at its upper (lower) limit, an integral state
/// `i` keeps its value, `x_i[k+1] = x_i[k]`, if its update
/// `Δ_i = x_i[k+1] - x_i[k]` would push `u_j` further up (down), that is,
/// if `C_ji Δ_i > 0` (`< 0`). It is free to unwind otherwise.
///
/// # Examples
///
/// ```
/// use lumped_fixed::Controller;
/// use nalgebra::SMatrix;
///
/// // a PI controller u = 2 e + x, x[k+1] = x + 0.5 e
/// const PI: Controller<1, 1, 1> = Controller::<1, 1, 1>::new(
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(0.5),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(2.0),
/// );
/// let mut pi = PI;
/// assert_eq!(pi.step(&[1.0]), [2.0]);
/// assert_eq!(pi.step(&[1.0]), [2.5]);
/// pi.reset();
/// assert_eq!(pi.state(), &[0.0]);
///
/// // the same in f32, saturated at 2.2, with an integrator that holds
/// let mut pi = Controller::<1, 1, 1, f32>::new(
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(0.5),
///     &SMatrix::<f64, 1, 1>::new(1.0),
///     &SMatrix::<f64, 1, 1>::new(2.0),
/// )
/// .with_saturation([-2.2], [2.2])
/// .with_integral_states([true]);
/// assert_eq!(pi.step(&[1.0]), [2.0]);
/// assert_eq!(pi.step(&[1.0]), [2.2]);
/// assert_eq!(pi.state(), &[0.5]); // held while saturated
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller<const N: usize, const P: usize, const M: usize, T: Scalar = f64> {
    form: Form,
    /// `A` (shift) or `A_δ` (delta), column-major.
    a: [[T; N]; N],
    /// `B` or `B_δ`.
    b: [[T; N]; P],
    c: [[T; M]; N],
    d: [[T; M]; P],
    ts: T,
    x: [T; N],
    limits: Option<([T; M], [T; M])>,
    integral: [bool; N],
}

macro_rules! constructors {
    ($t:ty) => {
        impl<const N: usize, const P: usize, const M: usize> Controller<N, P, M, $t> {
            /// The controller `x[k+1] = A x + B y, u = C x + D y` in the
            /// shift form, its matrices rounded to the number type, zero
            /// initial state, no limits.
            ///
            /// # Examples
            ///
            /// See [`Controller`].
            pub const fn new(
                a: &SMatrix<f64, N, N>,
                b: &SMatrix<f64, N, P>,
                c: &SMatrix<f64, M, N>,
                d: &SMatrix<f64, M, P>,
            ) -> Self {
                Controller {
                    form: Form::Shift,
                    a: round(&a.data.0),
                    b: round(&b.data.0),
                    c: round(&c.data.0),
                    d: round(&d.data.0),
                    ts: 0.0,
                    x: [0.0; N],
                    limits: None,
                    integral: [false; N],
                }
            }

            /// The same controller in the delta form ([`Form::Delta`]):
            /// `A_δ = (A - I) / ts` and `B_δ = B / ts` are formed in `f64`,
            /// then rounded.
            ///
            /// # Examples
            ///
            /// ```
            /// use lumped_fixed::{Controller, Form};
            /// use nalgebra::SMatrix;
            ///
            /// // a pole at 1 - 1e-6 kept in f32 (1 - 1e-6 rounds to 1 - 9.5e-7)
            /// let a = SMatrix::<f64, 1, 1>::new(1.0 - 1e-6);
            /// let one = SMatrix::<f64, 1, 1>::new(1.0);
            /// let mut delta = Controller::<1, 1, 1, f32>::new_delta(&a, &one, &one, &one, 1e-3);
            /// assert_eq!(delta.form(), Form::Delta);
            /// delta.step(&[1.0]);
            /// assert_eq!(delta.state(), &[1.0]);
            /// ```
            pub const fn new_delta(
                a: &SMatrix<f64, N, N>,
                b: &SMatrix<f64, N, P>,
                c: &SMatrix<f64, M, N>,
                d: &SMatrix<f64, M, P>,
                ts: f64,
            ) -> Self {
                let mut ad = a.data.0;
                let mut bd = b.data.0;
                let mut j = 0;
                while j < N {
                    let mut i = 0;
                    while i < N {
                        ad[j][i] = (ad[j][i] - if i == j { 1.0 } else { 0.0 }) / ts;
                        i += 1;
                    }
                    j += 1;
                }
                j = 0;
                while j < P {
                    let mut i = 0;
                    while i < N {
                        bd[j][i] /= ts;
                        i += 1;
                    }
                    j += 1;
                }
                Controller {
                    form: Form::Delta,
                    a: round(&ad),
                    b: round(&bd),
                    c: round(&c.data.0),
                    d: round(&d.data.0),
                    ts: ts as $t,
                    x: [0.0; N],
                    limits: None,
                    integral: [false; N],
                }
            }

            /// [`Controller::new`] or [`Controller::new_delta`] of a
            /// designed controller (`ts` is the design's).
            ///
            /// # Examples
            ///
            /// ```
            /// use lumped_fixed::{Controller, FixedDiscrete, Form};
            /// use nalgebra::SMatrix;
            ///
            /// const DESIGN: FixedDiscrete<1, 1, 1> = FixedDiscrete {
            ///     a: SMatrix::<f64, 1, 1>::new(1.0),
            ///     b: SMatrix::<f64, 1, 1>::new(0.5),
            ///     c: SMatrix::<f64, 1, 1>::new(1.0),
            ///     d: SMatrix::<f64, 1, 1>::new(2.0),
            ///     ts: 0.5,
            /// };
            /// const C: Controller<1, 1, 1, f32> = Controller::<1, 1, 1, f32>::from_design(&DESIGN, Form::Delta);
            /// let mut c = C;
            /// assert_eq!(c.step(&[1.0]), [2.0]);
            /// assert_eq!(c.state(), &[0.5]);
            /// ```
            pub const fn from_design(design: &FixedDiscrete<N, P, M>, form: Form) -> Self {
                match form {
                    Form::Shift => Self::new(&design.a, &design.b, &design.c, &design.d),
                    Form::Delta => {
                        Self::new_delta(&design.a, &design.b, &design.c, &design.d, design.ts)
                    }
                }
            }

            /// Clamps every output `u_j` to `[lo_j, hi_j]` (each step, before
            /// the state update; see [`Controller`] for the anti-windup rule).
            ///
            /// # Examples
            ///
            /// See [`Controller`].
            pub const fn with_saturation(mut self, lo: [$t; M], hi: [$t; M]) -> Self {
                self.limits = Some((lo, hi));
                self
            }

            /// Marks the states that are integrators, for the anti-windup
            /// rule of [`Controller`].
            ///
            /// # Examples
            ///
            /// See [`Controller`].
            pub const fn with_integral_states(mut self, integral: [bool; N]) -> Self {
                self.integral = integral;
                self
            }
        }

        const fn round<const R: usize, const C: usize>(m: &[[f64; R]; C]) -> [[$t; R]; C] {
            let mut out = [[0.0; R]; C];
            let mut j = 0;
            while j < C {
                let mut i = 0;
                while i < R {
                    out[j][i] = m[j][i] as $t;
                    i += 1;
                }
                j += 1;
            }
            out
        }
    };
}

mod f64_constructors {
    use super::*;
    constructors!(f64);
}

mod f32_constructors {
    use super::*;
    constructors!(f32);
}

impl<const N: usize, const P: usize, const M: usize, T: Scalar> Controller<N, P, M, T> {
    /// The shift-form controller from matrices given as column-major
    /// arrays of `f64` (as nalgebra stores them), rounded to `T`; the
    /// constructor for sizes and number types known only to generic code
    /// (`lumped_model` converts a run-time controller with it).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_fixed::Controller;
    ///
    /// let mut c = Controller::<1, 1, 1, f32>::from_columns(&[[1.0]], &[[0.5]], &[[1.0]], &[[2.0]]);
    /// assert_eq!(c.step(&[1.0]), [2.0]);
    /// ```
    pub fn from_columns(
        a: &[[f64; N]; N],
        b: &[[f64; N]; P],
        c: &[[f64; M]; N],
        d: &[[f64; M]; P],
    ) -> Self {
        fn conv<T: Scalar, const R: usize, const C: usize>(m: &[[f64; R]; C]) -> [[T; R]; C] {
            m.map(|col| col.map(T::from_f64))
        }
        Controller {
            form: Form::Shift,
            a: conv(a),
            b: conv(b),
            c: conv(c),
            d: conv(d),
            ts: T::ZERO,
            x: [T::ZERO; N],
            limits: None,
            integral: [false; N],
        }
    }

    /// One sample: `u[k] = C x[k] + D y[k]` (clamped if limits are set),
    /// then the state update. No allocation, no panic.
    ///
    /// # Examples
    ///
    /// See [`Controller`].
    pub fn step(&mut self, y: &[T; P]) -> [T; M] {
        let mut u = [T::ZERO; M];
        for (j, uj) in u.iter_mut().enumerate() {
            let mut s = T::ZERO;
            for (i, xi) in self.x.iter().enumerate() {
                s = s + self.c[i][j] * *xi;
            }
            for (k, yk) in y.iter().enumerate() {
                s = s + self.d[k][j] * *yk;
            }
            *uj = s;
        }
        // +1: clamped at the upper limit, -1: at the lower one
        let mut clamped = [0i8; M];
        if let Some((lo, hi)) = &self.limits {
            for j in 0..M {
                if u[j] > hi[j] {
                    u[j] = hi[j];
                    clamped[j] = 1;
                } else if u[j] < lo[j] {
                    u[j] = lo[j];
                    clamped[j] = -1;
                }
            }
        }
        let mut next = [T::ZERO; N];
        for (i, ni) in next.iter_mut().enumerate() {
            let mut s = T::ZERO;
            for (c, xc) in self.x.iter().enumerate() {
                s = s + self.a[c][i] * *xc;
            }
            for (k, yk) in y.iter().enumerate() {
                s = s + self.b[k][i] * *yk;
            }
            *ni = match self.form {
                Form::Shift => s,
                Form::Delta => self.x[i] + self.ts * s,
            };
        }
        for (i, ni) in next.iter().enumerate() {
            let hold = self.integral[i]
                && clamped.iter().enumerate().any(|(j, &side)| {
                    let push = self.c[i][j] * (*ni - self.x[i]);
                    (side > 0 && push > T::ZERO) || (side < 0 && push < T::ZERO)
                });
            if !hold {
                self.x[i] = *ni;
            }
        }
        u
    }

    /// Sets the state to zero.
    ///
    /// # Examples
    ///
    /// See [`Controller`].
    pub fn reset(&mut self) {
        self.x = [T::ZERO; N];
    }

    /// The state `x[k]`.
    ///
    /// # Examples
    ///
    /// See [`Controller`].
    pub const fn state(&self) -> &[T; N] {
        &self.x
    }

    /// Sets the state `x[k]` (bumpless transfer, a warm start).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped_fixed::Controller;
    /// use nalgebra::SMatrix;
    ///
    /// let one = SMatrix::<f64, 1, 1>::new(1.0);
    /// let mut c = Controller::<1, 1, 1>::new(&one, &one, &one, &one);
    /// c.set_state([3.0]);
    /// assert_eq!(c.step(&[1.0]), [4.0]);
    /// ```
    pub fn set_state(&mut self, x: [T; N]) {
        self.x = x;
    }

    /// The form the state is updated in.
    ///
    /// # Examples
    ///
    /// See [`Controller::new_delta`].
    pub const fn form(&self) -> Form {
        self.form
    }
}
