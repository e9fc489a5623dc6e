lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, gap: 0.1 }
        dofs { x: mass(m) }
        elements { spring(k) on x - gap; }
    }
}
fn main() {}
