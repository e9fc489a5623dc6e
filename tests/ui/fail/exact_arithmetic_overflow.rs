lumped::model! {
    pub struct M {
        params { m: 1.0, k: 1.0 }
        dofs { x[2]: mass(m) }
        elements {
            spring(10000000000000000000000000000000000000.0 * 100.0 * k) on x[0];
            s: spring(90000000000000000000000000000000000000.0 * k) on 9.0 * x[1];
            for i in 0..2 { spring(k) on x[-(0 - 9223372036854775807 - 1) + i]; }
            damper(k) between 90000000000000000000000000000000000000.0 * x[0],
                -90000000000000000000000000000000000000.0 * x[0];
        }
    }
}

lumped::model! {
    pub struct Stiff {
        params { m: 1.0, k: 1.0 }
        dofs { x: mass(m) }
        elements {
            spring(90000000000000000000000000000000000000.0 * k) on x;
            spring(90000000000000000000000000000000000000.0 * k) on x;
        }
    }
}
fn main() {}
