//! A hand-written parametric model for the examples of this module (models
//! declared with `lumped::model!` implement the same methods generated).
//! Not part of the public API.

use nalgebra::DMatrix;

use crate::{Error, ModelDerivative, OutputMap, Result, SecondOrderModel};

/// A body of 400 kg on a spring `k` (N/m) and a damper `c` (N s/m) over
/// the road input `road`; outputs `acc` (its acceleration) and `travel`
/// (spring deflection).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N s/m).
    pub c: f64,
}

impl Default for Body {
    fn default() -> Self {
        Self {
            k: 20_000.0,
            c: 1_500.0,
        }
    }
}

fn one(v: f64) -> DMatrix<f64> {
    DMatrix::from_element(1, 1, v)
}

impl SecondOrderModel for Body {
    fn m(&self) -> DMatrix<f64> {
        one(400.0)
    }
    fn c(&self) -> DMatrix<f64> {
        one(self.c)
    }
    fn k(&self) -> DMatrix<f64> {
        one(self.k)
    }
    fn kw(&self) -> DMatrix<f64> {
        one(-self.k)
    }
    fn cw(&self) -> DMatrix<f64> {
        one(-self.c)
    }
    fn fu(&self) -> DMatrix<f64> {
        DMatrix::zeros(1, 0)
    }
    fn coordinate_names(&self) -> Vec<&str> {
        vec!["z"]
    }
    fn displacement_input_names(&self) -> Vec<&str> {
        vec!["road"]
    }
    fn force_input_names(&self) -> Vec<&str> {
        vec![]
    }
    fn output_names(&self) -> Vec<&str> {
        vec!["acc", "travel"]
    }
    fn outputs(&self) -> OutputMap {
        let mut o = OutputMap::zeros(2, 1, 1, 0);
        o.a[(0, 0)] = 1.0;
        o.q[(1, 0)] = 1.0;
        o.w[(1, 0)] = -1.0;
        o
    }
    fn parameter_names(&self) -> Vec<&str> {
        vec!["k", "c"]
    }
    fn derivative(&self, name: &str) -> Result<ModelDerivative> {
        let (dk, dc) = match name {
            "k" => (1.0, 0.0),
            "c" => (0.0, 1.0),
            _ => return Err(crate::second_order::unknown_parameter(name, &["k", "c"])),
        };
        ModelDerivative::new(
            name,
            one(0.0),
            one(dc),
            one(dk),
            one(-dk),
            one(-dc),
            DMatrix::zeros(1, 0),
            OutputMap::zeros(2, 1, 1, 0),
        )
    }
    fn parameter(&self, name: &str) -> Result<f64> {
        match name {
            "k" => Ok(self.k),
            "c" => Ok(self.c),
            _ => Err(crate::second_order::unknown_parameter(name, &["k", "c"])),
        }
    }
    fn with_parameter(&self, name: &str, value: f64) -> Result<Self> {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::InvalidParameter {
                name: name.to_owned(),
                value,
                reason: "must be positive and finite",
            });
        }
        match name {
            "k" => Ok(Self { k: value, ..*self }),
            "c" => Ok(Self { c: value, ..*self }),
            _ => Err(crate::second_order::unknown_parameter(name, &["k", "c"])),
        }
    }
}

/// The optimum of the module's example: [`Body`] on a class-C road at
/// 20 m/s, `k` in 5-100 kN/m and `c` in 100-10 000 N s/m, the Wk-weighted
/// acceleration minimised with the r.m.s. travel at most 1 cm.
///
/// # Errors
///
/// As [`Problem::solve`](super::Problem::solve).
pub fn solved() -> Result<super::Optimum<Body>> {
    use super::{Problem, RideRms};
    use crate::comfort::Weighting;
    use crate::road::{Iso8608, RoadInput};
    let road = RoadInput::iso8608(Iso8608::C, 20.0).wheel_at("road", 0.0);
    Problem::new(Body::default())
        .vary("k", 5_000.0, 100_000.0)
        .vary("c", 100.0, 10_000.0)
        .minimise(RideRms::new(&road, "acc").weighted(Weighting::Wk))
        .subject_to(RideRms::new(&road, "travel").at_most(0.01))
        .solve()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_example_solves() {
        let o = super::solved().unwrap();
        assert!((o.value("k").unwrap() / 5_000.0 - 1.0).abs() < 1e-9);
        assert!((o.value("c").unwrap() - 2021.2949).abs() < 1e-3);
        assert!((o.constraints()[0].value / 0.01 - 1.0).abs() < 1e-9);
        assert!(o.kkt_residual() <= 1e-9);
    }
}
