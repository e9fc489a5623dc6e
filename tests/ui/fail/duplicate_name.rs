lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m), k: mass(m) }
        inputs { x: displacement }
        elements { spring(k) on x; }
        outputs { m: x }
    }
}
fn main() {}
