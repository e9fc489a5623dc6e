lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        elements {
            spring(k) on x;
            for i in 0..100000 {
                for j in 0..100000 {}
            }
        }
    }
}
fn main() {}
