lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { y: mass(m) }
        inputs { w: displacement }
        elements { spring(k) between y, y*w; }
    }
}
fn main() {}
