// the unused input `f` is reported in the same compile as the unknown
// parameter; `w`, written in the element whose parameter is unknown,
// counts as used
lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        inputs { w: displacement, f: force }
        elements { spring(kk) between x, w; }
    }
}
fn main() {}
