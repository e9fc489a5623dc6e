//! The design-loop family: seat-in-vehicle models of 2, 5, 9 and 18 DoF,
//! declared with `model!` as a user would, each with one floor or road
//! displacement `w`, one actuator force `u` between the seat and what it is
//! mounted on, and the seat travel as output.
//!
//! The parameters are kept in step with `FAMILY` in
//! `benches/compare/params.py`, where the same topologies are assembled
//! element by element for python-control.
//!
//! * `Seat2`: occupant on a seat on the floor;
//! * `Seat5`: a four-mass occupant (head, upper torso, lower torso, thigh
//!   and pelvis; Table 2 of the seed paper) on a seat on the floor;
//! * `Seat9`: the five masses above on a cab floor, a chassis, an axle and a
//!   track pad, the pad on the road;
//! * `Seat18`: three crews of five masses on one cab floor, chassis and
//!   axle, the axle on the road.

lumped::model! {
    /// Occupant on an actuated seat on the floor (2 DoF).
    pub struct Seat2 {
        params { mo: 75.0, ms: 12.0, ko: 60_000.0, co: 1_500.0, ks: 80_000.0, cs: 500.0 }
        dofs { occupant: mass(mo), seat: mass(ms) }
        inputs { w: displacement, u: force }
        elements {
            spring_damper(ko, co) between occupant, seat;
            spring_damper(ks, cs) between seat, w;
            force(u) between occupant, seat;
        }
        outputs { travel: occupant - seat }
    }
}

lumped::model! {
    /// Four-mass occupant on an actuated seat on the floor (5 DoF).
    pub struct Seat5 {
        params {
            m: [5.31, 28.49, 8.62, 12.78],
            k: [310_000.0, 183_000.0, 162_800.0, 90_000.0],
            c: [400.0, 200.0, 330.0, 909.1],
            ms: 10.0, ks: 18_000.0, cs: 200.0,
        }
        dofs { y[4]: mass(m), seat: mass(ms) }
        inputs { w: displacement, u: force }
        elements {
            for i in 0..3 { spring_damper(k[i], c[i]) between y[i], y[i + 1]; }
            spring_damper(k[3], c[3]) between y[3], seat;
            spring_damper(ks, cs) between seat, w;
            force(u) between y[3], seat;
        }
        outputs { travel: y[3] - seat }
    }
}

lumped::model! {
    /// Occupant and actuated seat on a cab floor, chassis, axle and track pad (9 DoF).
    pub struct Seat9 {
        params {
            m: [5.31, 28.49, 8.62, 12.78],
            k: [310_000.0, 183_000.0, 162_800.0, 90_000.0],
            c: [400.0, 200.0, 330.0, 909.1],
            ms: 10.0, ks: 18_000.0, cs: 200.0,
            mcab: 250.0, kcab: 400_000.0, ccab: 4_000.0,
            mch: 9_000.0, ksus: 1_000_000.0, csus: 50_000.0,
            max: 1_000.0, kax: 8_000_000.0, cax: 20_000.0,
            mpad: 100.0, kpad: 15_750_000.0, cpad: 20_275.5,
        }
        dofs {
            y[4]: mass(m), seat: mass(ms), cab: mass(mcab),
            chassis: mass(mch), axle: mass(max), pad: mass(mpad),
        }
        inputs { w: displacement, u: force }
        elements {
            for i in 0..3 { spring_damper(k[i], c[i]) between y[i], y[i + 1]; }
            spring_damper(k[3], c[3]) between y[3], seat;
            spring_damper(ks, cs) between seat, cab;
            spring_damper(kcab, ccab) between cab, chassis;
            spring_damper(ksus, csus) between chassis, axle;
            spring_damper(kax, cax) between axle, pad;
            spring_damper(kpad, cpad) between pad, w;
            force(u) between seat, cab;
        }
        outputs { travel: seat - cab }
    }
}

lumped::model! {
    /// Three crews of occupant and seat on one cab floor, chassis and axle;
    /// the first seat is actuated (18 DoF).
    pub struct Seat18 {
        params {
            m: [5.31, 28.49, 8.62, 12.78],
            k: [310_000.0, 183_000.0, 162_800.0, 90_000.0],
            c: [400.0, 200.0, 330.0, 909.1],
            ms: 10.0, ks: 18_000.0, cs: 200.0,
            mcab: 400.0, kcab: 600_000.0, ccab: 6_000.0,
            mch: 9_000.0, ksus: 1_000_000.0, csus: 50_000.0,
            max: 1_000.0, kax: 15_750_000.0, cax: 20_275.5,
        }
        dofs {
            a[4]: mass(m), sa: mass(ms),
            b[4]: mass(m), sb: mass(ms),
            d[4]: mass(m), sd: mass(ms),
            cab: mass(mcab), chassis: mass(mch), axle: mass(max),
        }
        inputs { w: displacement, u: force }
        elements {
            for i in 0..3 {
                spring_damper(k[i], c[i]) between a[i], a[i + 1];
                spring_damper(k[i], c[i]) between b[i], b[i + 1];
                spring_damper(k[i], c[i]) between d[i], d[i + 1];
            }
            spring_damper(k[3], c[3]) between a[3], sa;
            spring_damper(k[3], c[3]) between b[3], sb;
            spring_damper(k[3], c[3]) between d[3], sd;
            spring_damper(ks, cs) between sa, cab;
            spring_damper(ks, cs) between sb, cab;
            spring_damper(ks, cs) between sd, cab;
            spring_damper(kcab, ccab) between cab, chassis;
            spring_damper(ksus, csus) between chassis, axle;
            spring_damper(kax, cax) between axle, w;
            force(u) between sa, cab;
        }
        outputs { travel: sa - cab }
    }
}

// Two models outside the paper's family, for the rows "U5" and "U12": two
// inputs (the floor or road displacement `w`, the actuator force `u`) and two
// outputs (the seat travel first, then a second deflection), so that the
// closed-loop step of the design loop is a two-input, two-output system.
// Kept in step with `UNSEEN` in `benches/compare/params.py`.

lumped::model! {
    /// Three-mass occupant on a cushioned, actuated seat on a base that
    /// sits on the floor through stiff mounts (5 DoF); outputs the seat
    /// travel over the base and the head over the seat.
    pub struct SeatU5 {
        params {
            m: [4.2, 31.0, 15.5],
            k: [220_000.0, 150_000.0, 75_000.0],
            c: [420.0, 780.0, 1_100.0],
            ms: 14.0, mb: 22.0,
            ks: 22_000.0, cs: 350.0, kb: 2_400_000.0, cb: 3_500.0,
        }
        dofs { y[3]: mass(m), seat: mass(ms), base: mass(mb) }
        inputs { w: displacement, u: force }
        elements {
            for i in 0..2 { spring_damper(k[i], c[i]) between y[i], y[i + 1]; }
            spring_damper(k[2], c[2]) between y[2], seat;
            spring_damper(ks, cs) between seat, base;
            spring_damper(kb, cb) between base, w;
            force(u) between seat, base;
        }
        outputs { travel: seat - base, head: y[0] - seat }
    }
}

lumped::model! {
    /// A cab vehicle (12 DoF): a three-mass occupant on an actuated seat in
    /// a cab on mounts, an engine and a load on the chassis, two axles on
    /// their springs, each on a tyre whose carcass meets the road `w`;
    /// outputs the seat travel over the cab and the cab-mount deflection.
    pub struct CabU12 {
        params {
            m: [4.2, 31.0, 15.5],
            k: [220_000.0, 150_000.0, 75_000.0],
            c: [420.0, 780.0, 1_100.0],
            ms: 14.0, ks: 22_000.0, cs: 350.0,
            mcab: 620.0, kcab: 350_000.0, ccab: 5_200.0,
            meng: 780.0, keng: 1_200_000.0, ceng: 6_000.0,
            mload: 2_500.0, kload: 3_000_000.0, cload: 9_000.0,
            mch: 4_200.0,
            max: [520.0, 880.0], ksus: [480_000.0, 900_000.0], csus: [18_000.0, 26_000.0],
            mty: [60.0, 90.0], kty: [2_200_000.0, 4_000_000.0], cty: [1_500.0, 2_500.0],
            kroad: [8_000_000.0, 12_000_000.0], croad: [3_000.0, 4_500.0],
        }
        dofs {
            y[3]: mass(m), seat: mass(ms), cab: mass(mcab), engine: mass(meng),
            load: mass(mload), chassis: mass(mch), axle[2]: mass(max), tyre[2]: mass(mty),
        }
        inputs { w: displacement, u: force }
        elements {
            for i in 0..2 { spring_damper(k[i], c[i]) between y[i], y[i + 1]; }
            spring_damper(k[2], c[2]) between y[2], seat;
            spring_damper(ks, cs) between seat, cab;
            spring_damper(kcab, ccab) between cab, chassis;
            spring_damper(keng, ceng) between engine, chassis;
            spring_damper(kload, cload) between load, chassis;
            for i in 0..2 {
                spring_damper(ksus[i], csus[i]) between chassis, axle[i];
                spring_damper(kty[i], cty[i]) between axle[i], tyre[i];
                spring_damper(kroad[i], croad[i]) between tyre[i], w;
            }
            force(u) between seat, cab;
        }
        outputs { travel: seat - cab, mount: cab - chassis }
    }
}

lumped::model! {
    /// O7: an occupant (pelvis, torso, head) on a seat in a cab on mounts
    /// on a frame on a suspended wheel (7 DoF), the wheel on the road `w`.
    /// Kept in step with `O7` in `benches/compare/params.py`.
    pub struct Cab7 {
        params {
            mh: 5.3, mt: 30.0, mp: 35.0, ms: 15.0, mc: 300.0, mf: 600.0, mw: 60.0,
            kh: 310_000.0, ch: 400.0, kt: 120_000.0, ct: 700.0, kp: 90_000.0, cp: 1_200.0,
            ks: 25_000.0, cs: 500.0, kcab: 150_000.0, ccab: 2_000.0,
            ksus: 60_000.0, csus: 4_000.0, ktyre: 200_000.0, ctyre: 100.0,
        }
        dofs {
            head: mass(mh), torso: mass(mt), pelvis: mass(mp), seat: mass(ms),
            cab: mass(mc), frame: mass(mf), wheel: mass(mw),
        }
        inputs { w: displacement }
        elements {
            spring_damper(kh, ch) between head, torso;
            spring_damper(kt, ct) between torso, pelvis;
            spring_damper(kp, cp) between pelvis, seat;
            spring_damper(ks, cs) between seat, cab;
            spring_damper(kcab, ccab) between cab, frame;
            spring_damper(ksus, csus) between frame, wheel;
            spring_damper(ktyre, ctyre) between wheel, w;
        }
        outputs {
            head_acc: acc(head),
            seat_travel: seat - cab,
        }
    }
}
