lumped::model! {
    pub struct M {
        params { m: 1.0, j: 1.0, k: 1.0, a: 1.0, b: 2.0 }
        dofs { y: mass(m), theta: inertia(j) }
        elements { spring(k) on y; spring(k) on y + theta/(a + b); }
    }
}
fn main() {}
