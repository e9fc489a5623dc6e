lumped::model! {
    pub struct M {
        params { m: 1e400, k: 1.0, l: [1.0, -1e999] }
        dofs { x: mass(m) }
        elements { spring(k) on x; }
    }
}
fn main() {}
