lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        inputs { w: displacement }
        elements { spring(k) between x, w; force(w) on x; }
    }
}
fn main() {}
