lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, ks: 1.0e5, cs: 100.0, gap: 0.05 }
        dofs { y: mass(m) }
        elements {
            spring(k) on y;
            stop: endstop(ks, cs, gap) on y;
        }
        // the deflection of a stop is linear, its force is not
        outputs { travel: deflection(stop), stop_force: force(stop) }
    }
}
fn main() {}
