lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, ks: 1.0e5, cs: 100.0, gap: 0.05 }
        dofs { y: mass(m) }
        elements {
            spring(k) on y;
            stop: endstop(ks, cs, gap) between y, y;
        }
    }
}
fn main() {}
