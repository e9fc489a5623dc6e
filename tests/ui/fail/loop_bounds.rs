lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x[2]: mass(m) }
        elements {
            for i in 2..2 { spring(k) on x[i]; }
            for j in 0..n { spring(k) on x[j]; }
            for i in 0..2 { spring(k) on x[i]; }
        }
    }
}
fn main() {}
