lumped::model! {
    pub struct Chain {
        params { m: 1.0, k: 1.0 }
        dofs { x[4]: mass(m) }
        elements {
            spring(k) on x[0];
            for i in 0..4 { spring(k) between x[i], x[i + 1]; }
        }
    }
}
fn main() {}
