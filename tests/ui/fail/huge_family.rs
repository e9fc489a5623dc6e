lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs {
            x[18446744073709551616]: mass(m),
            y[100001]: mass(m),
            z[0]: mass(m),
            q: mass(m),
        }
        inputs { w[9223372036854775807]: displacement }
        elements { spring(k) on q; }
    }
}
fn main() {}
