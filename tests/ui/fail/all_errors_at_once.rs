lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(mm), y: mass(m) }
        inputs { w: displacement }
        elements {
            spring(kk) between x, y;
            damper(k) between x, x;
            spring(k) on x*y;
        }
    }
}
fn main() {}
