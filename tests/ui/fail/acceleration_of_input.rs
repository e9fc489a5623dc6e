lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        inputs { w: displacement }
        elements { spring(k) between x, w; }
        outputs { road_acc: acc(w) }
    }
}
fn main() {}
