lumped::model! {
    pub struct M {
        params { m: 1.0, k: "stiff", l: [1.0, two] }
        dofs { x: mass(m) }
        elements { spring(k) on x + l[0]*x; }
    }
}
fn main() {}
