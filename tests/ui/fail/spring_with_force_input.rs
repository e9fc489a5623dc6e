lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        inputs { u: force }
        elements { spring(u) on x; force(u) on x; }
    }
}
fn main() {}
