lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, ks: 1.0e5, cs: 100.0, gap: 0.0, kneg: -2.0 }
        dofs { y: mass(m) }
        elements {
            spring(k) on y;
            endstop(ks, cs, gap) on y;
            endstop(kneg, cs, 0.1) on y;
        }
    }
}
fn main() {}
