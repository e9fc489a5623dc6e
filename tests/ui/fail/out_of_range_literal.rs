lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        elements {
            spring(1000000000000000000000000000000000000000000000.0 * k) on x;
            damper(1.5e-2147483648 * k) on x;
        }
    }
}
fn main() {}
