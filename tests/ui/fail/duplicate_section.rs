lumped::model! {
    pub struct M {
        params { m: 1.0 }
        params { k: 1.0 }
        dofs { x: mass(m) }
        elements { spring(k) on x; }
    }
}
fn main() {}
