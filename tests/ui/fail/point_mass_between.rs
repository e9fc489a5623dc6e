lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m), y: mass(m) }
        elements { spring(k) between x, y; spring(k) on x; mass(m) between x, y; }
    }
}
fn main() {}
