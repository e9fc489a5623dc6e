//! A user crate that denies warnings and missing docs compiles a model.
#![deny(warnings, missing_docs)]

lumped::model! {
    /// Two-DoF crew-seat suspension.
    pub struct CrewSeat {
        params {
            /// Occupant (sprung) mass, kg
            ms: 61.0, mus: 10.0, ks: 49_340.0, kus: 90_000.0, cs: 2_475.0, cus: 400.0,
        }
        dofs   { u1: mass(ms), u2: mass(mus) }
        inputs { w: displacement, u: force }
        elements {
            spring(ks)  between u1, u2;   damper(cs)  between u1, u2;
            spring(kus) between u2, w;    damper(cus) between u2, w;
            force(u)    between u1, u2;
        }
        outputs { travel: u1 - u2 }
    }
}

lumped::model! {
    pub struct Bare {
        params { m: 1.0, k: 2.0, l: [0.5, 1.5] }
        dofs { y: mass(m), theta: inertia(m), x[2]: coordinate }
        inputs { a[2]: displacement }
        elements {
            for i in 0..2 {
                mass(m) at x[i];
                spring(k) between y + l[i]*theta, x[i];
                spring(k) between x[i], a[i];
            }
        }
        outputs { for i in 0..2 { tyre[i]: x[i] - a[i] } }
    }
}

mod private {
    lumped::model! {
        struct Hidden {
            params { m: 1.0, k: 2.0 }
            dofs { x: mass(m) }
            elements { spring(k) on x; }
        }
    }

    pub fn n() -> usize {
        Hidden::N + Hidden::DEFAULT.stiffness().nrows()
    }
}

const K: lumped::nalgebra::SMatrix<f64, 2, 2> = CrewSeat::DEFAULT.stiffness();

fn main() {
    assert_eq!(K[(1, 1)], 49_340.0 + 90_000.0);
    assert_eq!(private::n(), 2);
    assert_eq!(Bare::OUTPUTS, ["tyre[0]", "tyre[1]"]);
    assert!(Bare::DEFAULT.physical_state_space().is_some());
}
