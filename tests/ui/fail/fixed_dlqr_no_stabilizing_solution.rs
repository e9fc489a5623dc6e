// dlqr in a const item: a plant whose unstable mode the input does not
// reach has no stabilizing solution, and the design does not compile.
use lumped::fixed::dlqr;
use lumped::nalgebra::SMatrix;

const K: SMatrix<f64, 1, 2> = dlqr(
    &SMatrix::<f64, 2, 2>::new(1.5, 0.0, 0.0, 0.5),
    &SMatrix::<f64, 2, 1>::new(0.0, 1.0),
    &SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, 1.0),
    &SMatrix::<f64, 1, 1>::new(1.0),
);

fn main() {
    println!("{K}");
}
