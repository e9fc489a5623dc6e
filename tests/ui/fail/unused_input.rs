lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        inputs { road: displacement, push: force }
        elements { spring(k) on x; force(push) on x; }
    }
}
fn main() {}
