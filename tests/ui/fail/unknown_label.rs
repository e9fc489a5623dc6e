lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        elements { tyre: spring(k) on x; }
        outputs { f: force(tire) }
    }
}
fn main() {}
