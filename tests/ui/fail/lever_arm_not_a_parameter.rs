// `lr` is used as a lever arm but missing from `params`: the message says
// what the name is not, instead of calling it an unknown coordinate
lumped::model! {
    pub struct M {
        params { m: 1.0, j: 1.0, k: 1.0 }
        dofs { y: mass(m), theta: inertia(j) }
        inputs { w: displacement }
        elements { spring(k) between y + lr*theta, w; }
    }
}
fn main() {}
