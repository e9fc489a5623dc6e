lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0, ks: 1.0e5, cs: 100.0, gap: 0.05 }
        dofs { y: mass(m), z: mass(m) }
        inputs { u: force }
        elements {
            spring(k) on y;
            spring(k) between y, z;
            force(u) on z;
            endstop(ks, cs) between y, z;
            endstop(ks, cs, gap, gap, gap) between y, z;
            endstop(ks, cs, gap) between y, u;
        }
    }
}
fn main() {}
