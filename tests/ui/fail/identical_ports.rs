lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, l: 0.5 }
        dofs { y: mass(m), theta: inertia(m) }
        elements {
            spring(k) on y;
            spring(k) on theta;
            damper(k) between y + l*theta, l*theta + y;
        }
    }
}
fn main() {}
