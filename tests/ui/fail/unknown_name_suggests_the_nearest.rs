// misspelt names get the nearest declared name of the kind that may stand
// there: a parameter in a coefficient, a coordinate, input or parameter in
// a port
lumped::model! {
    pub struct M {
        params { m: 1.0, j: 1.0, stiffness: 1.0, lever: 0.5 }
        dofs { y: mass(m), theta: inertia(j) }
        inputs { road: displacement }
        elements {
            spring(stiffnes) between y + levr*theta, road;
            spring(stiffness) between y, raod;
            spring(stiffness) on theta;
        }
    }
}
fn main() {}
