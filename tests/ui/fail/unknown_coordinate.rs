lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        elements { spring(k) between x, z; }
    }
}
fn main() {}
