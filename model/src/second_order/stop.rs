//! End-stops: unilateral contacts beyond a clearance, declared on a model.

/// A unilateral end-stop on the deflection `d = q·q + w·w` of a model.
///
/// Within the clearance (`-lower <= d <= upper`) the stop is open and exerts
/// nothing. Beyond it the penetration is `p = d - upper` (upper side) or
/// `p = -lower - d` (lower side), and the stop pushes the ports back toward
/// the free range with the contact force `max(0, k p + c p')`: it never
/// pulls. A side with an infinite clearance has no stop (a one-sided bump
/// stop). In contact on the upper side the stop adds `k g g'` to `K`,
/// `c g g'` to `C`, `k g h'` to `Kw`, `c g h'` to `Cw` and the force
/// `k upper g` to the right-hand side (`g = q`, `h = w`); on the lower side
/// the same with `-k lower g`.
///
/// The linear matrices of a model ([`SecondOrderModel::m`](crate::SecondOrderModel::m),
/// ...) are those of the free regime, every stop open;
/// [`simulate::piecewise`](crate::simulate::piecewise) follows the contacts.
///
/// # Examples
///
/// ```
/// use lumped_model::EndStop;
///
/// // the travel y5 - y of coordinates [y5, y] within +-50 mm, a 200 kN/m rubber stop
/// let stop = EndStop::symmetric("seat_stop", vec![1.0, -1.0], vec![], 2.0e5, 500.0, 0.05);
/// assert_eq!((stop.lower, stop.upper), (0.05, 0.05));
/// assert_eq!(stop.deflection(&[0.08, 0.01], &[]), 0.07);
/// assert!((stop.penetration(0.07) - 0.02).abs() < 1e-15); // 20 mm beyond the upper clearance
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct EndStop {
    /// The stop's name (the element's label in `model!`).
    pub name: String,
    /// Coefficients of the deflection on the coordinates `q` (`n`).
    pub q: Vec<f64>,
    /// Coefficients of the deflection on the displacement inputs `w` (`n_w`).
    pub w: Vec<f64>,
    /// Contact stiffness `k` (N/m), positive.
    pub k: f64,
    /// Contact damping `c` (N s/m), non-negative.
    pub c: f64,
    /// Clearance below: the lower side touches at `d = -lower` (`f64::INFINITY`: no lower stop).
    pub lower: f64,
    /// Clearance above: the upper side touches at `d = upper` (`f64::INFINITY`: no upper stop).
    pub upper: f64,
}

impl EndStop {
    /// A stop with the same clearance `gap` on both sides.
    ///
    /// ```
    /// let stop = lumped_model::EndStop::symmetric("s", vec![1.0], vec![-1.0], 1.0e5, 0.0, 0.02);
    /// assert_eq!(stop.upper, 0.02);
    /// assert_eq!(stop.lower, 0.02);
    /// ```
    pub fn symmetric(
        name: impl Into<String>,
        q: Vec<f64>,
        w: Vec<f64>,
        k: f64,
        c: f64,
        gap: f64,
    ) -> Self {
        Self {
            name: name.into(),
            q,
            w,
            k,
            c,
            lower: gap,
            upper: gap,
        }
    }

    /// The deflection `d = q·q + w·w` at the coordinates `q` and inputs `w`.
    ///
    /// ```
    /// let stop = lumped_model::EndStop::symmetric("s", vec![1.0, -1.0], vec![], 1.0, 0.0, 0.1);
    /// assert_eq!(stop.deflection(&[0.3, 0.1], &[]), 0.19999999999999998);
    /// ```
    pub fn deflection(&self, q: &[f64], w: &[f64]) -> f64 {
        let dq: f64 = self.q.iter().zip(q).map(|(g, x)| g * x).sum();
        let dw: f64 = self.w.iter().zip(w).map(|(h, x)| h * x).sum();
        dq + dw
    }

    /// The penetration `max(d - upper, -lower - d)` at the deflection `d`:
    /// positive beyond the clearance, negative within it.
    ///
    /// ```
    /// let stop = lumped_model::EndStop { lower: 0.01, ..lumped_model::EndStop::symmetric("s", vec![1.0], vec![], 1.0, 0.0, 0.05) };
    /// assert!((stop.penetration(-0.03) - 0.02).abs() < 1e-15); // lower side
    /// assert!((stop.penetration(0.0) + 0.01).abs() < 1e-15);   // 10 mm from the nearer side
    /// ```
    pub fn penetration(&self, d: f64) -> f64 {
        (d - self.upper).max(-self.lower - d)
    }
}
