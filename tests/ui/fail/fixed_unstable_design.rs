// A compile-time design whose closed loop is unstable does not compile:
// the gain below is too weak for the unstable plant pole at 1.2.
use lumped::fixed::{FixedDiscrete, closed_loop, is_stable_discrete, zoh};
use lumped::nalgebra::SMatrix;

const PLANT: FixedDiscrete<1, 1, 1> = zoh(
    &SMatrix::<f64, 1, 1>::new(365.0),
    &SMatrix::<f64, 1, 1>::new(1.0),
    &SMatrix::<f64, 1, 1>::new(1.0),
    &SMatrix::<f64, 1, 1>::new(0.0),
    0.0005,
);
const K: SMatrix<f64, 1, 1> = SMatrix::<f64, 1, 1>::new(0.01);
const _: () = assert!(
    is_stable_discrete(&closed_loop(&PLANT.a, &PLANT.b, &K)),
    "the closed loop A - B K is not stable"
);

fn main() {}
