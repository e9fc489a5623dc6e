lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, l: 1.0 }
        dofs { x: mass(m), y: mass(m) }
        elements {
            spring(1/0) on x;
            damper(k / (l - l)) on x;
            spring(k) between x / 0.0, y;
        }
    }
}
fn main() {}
