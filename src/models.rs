//! The models of the seed paper, declared with [`model!`](crate::model).
//!
//! The paper is "Comfort Level Refinement of Military Tracked Vehicle Crew
//! through Optimal Control Study" (Defence Science Journal, 2018). It has two
//! models:
//!
//! * [`VehicleCrew`]: the 9-DoF vehicle-crew half-plane model of its Fig. 1,
//!   equations (1)-(10), parameters of Tables 2 and 3;
//! * [`CrewSeat`]: the 2-DoF crew-seat suspension of its Fig. 2 and Section 5.
//!
//! Both are derived here from their topology (which element connects what),
//! not from the printed equations; `docs/validation.md` lists where the
//! printed equations differ and why the topology is right.

crate::model! {
    /// Nine-DoF vehicle-crew half-plane model (Fig. 1 of the seed paper).
    ///
    /// A four-mass seated occupant (head `y1`, chest and upper torso `y2`,
    /// lower torso `y3`, thigh and pelvis `y4`; Table 2) sits on a crew seat
    /// `y5`, mounted on the chassis at the horizontal distance `xp` from its
    /// centre of gravity. The chassis bounces (`y`) and pitches (`theta`) on
    /// two virtual suspension units, the rear one at `y + l1*theta` over the
    /// rear virtual road wheel `ywr`, the front one at `y - l2*theta` over the
    /// front virtual road wheel `ywf`; each wheel (with its track pad) rests on
    /// its road input through a rubber spring and damper. Parameters of the
    /// vehicle are Table 3 as printed.
    ///
    /// Equations (1)-(9) of the paper, derived from this topology: (1)-(6)
    /// agree with the print; the pitch equation (7) is printed with `+l2`
    /// on the front-station terms where the moment arm gives `-l2` (the
    /// printed stiffness matrix is not symmetric); (8)-(9) are printed with
    /// the road input twice. Coordinates are measured from the static
    /// equilibrium, so gravity `g` does not enter.
    ///
    /// Road inputs follow Table 1 and the text of Section 3: `a1` is the road
    /// under the front wheel, which meets the profile first, `a2` the road
    /// under the rear wheel, the same profile `alpha = (l1 + l2)/V` later.
    /// (The printed equation (8) gives `a1` to the rear wheel.)
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::SecondOrderModel;
    /// use lumped::models::VehicleCrew;
    ///
    /// assert_eq!(VehicleCrew::N, 9);
    /// let modes = VehicleCrew::DEFAULT.undamped_modes()?;
    /// let bounce = modes.mode_for_name("y")?;
    /// assert!((modes.frequencies_hz()[bounce] - 0.3760).abs() < 5e-5); // Table 3 as printed
    /// # Ok::<(), lumped::Error>(())
    /// ```
    pub struct VehicleCrew {
        params {
            /// Head mass `m1` (kg), Table 2.
            m1: 5.31,
            /// Chest and upper torso mass `m2` (kg), Table 2.
            m2: 28.49,
            /// Lower torso mass `m3` (kg), Table 2.
            m3: 8.62,
            /// Thigh and pelvis mass `m4` (kg), Table 2.
            m4: 12.78,
            /// Head to chest damping `C1` (N s/m), Table 2.
            c1: 400.0,
            /// Chest to lower torso damping `C2` (N s/m), Table 2.
            c2: 200.0,
            /// Lower torso to pelvis damping `C3` (N s/m), Table 2.
            c3: 330.0,
            /// Pelvis to seat damping `C4` (N s/m), Table 2.
            c4: 909.1,
            /// Head to chest stiffness `K1` (N/m), Table 2.
            k1: 310_000.0,
            /// Chest to lower torso stiffness `K2` (N/m), Table 2.
            k2: 183_000.0,
            /// Lower torso to pelvis stiffness `K3` (N/m), Table 2.
            k3: 162_800.0,
            /// Pelvis to seat stiffness `K4` (N/m), Table 2.
            k4: 90_000.0,
            /// Crew seat mass `m5` (kg), Table 3.
            m5: 10.0,
            /// Crew seat suspension stiffness `K5` (N/m), Table 3.
            k5: 18_000.0,
            /// Crew seat suspension damping `C5` (N s/m), Table 3.
            c5: 200.0,
            /// Sprung (chassis) mass `m6` (kg), Table 3.
            m6: 18_473.0,
            /// Pitch moment of inertia of the chassis `Iy` (kg m^2), Table 3.
            iy: 1.94e5,
            /// Rear virtual road wheel mass with track pad `mwr` (kg), Table 3.
            mwr: 2012.5,
            /// Front virtual road wheel mass with track pad `mwf` (kg), Table 3.
            mwf: 2012.5,
            /// Rear virtual suspension stiffness `Kr` (N/m), Table 3 as printed.
            kr: 0.51905e5,
            /// Front virtual suspension stiffness `Kf` (N/m), Table 3 as printed.
            kf: 0.51905e5,
            /// Rear virtual suspension damping `Cr` (N s/m), Table 3 as printed.
            cr: 1.043658e6,
            /// Front virtual suspension damping `Cf` (N s/m), Table 3 as printed.
            cf: 1.043658e6,
            /// Rear wheel rubber and track pad stiffness `Kwr` (N/m), Table 3.
            kwr: 15_750_000.0,
            /// Front wheel rubber and track pad stiffness `Kwf` (N/m), Table 3.
            kwf: 15_750_000.0,
            /// Rear wheel rubber and track pad damping `Cwr` (N s/m), Table 3.
            cwr: 20_275.5,
            /// Front wheel rubber and track pad damping `Cwf` (N s/m), Table 3.
            cwf: 20_275.5,
            /// Horizontal distance `Xp` from the chassis centre of gravity to the seat (m), Table 3.
            xp: 0.0,
            /// Distance `l1` from the rear virtual wheel to the centre of gravity (m), Table 3.
            l1: 2.5,
            /// Distance `l2` from the front virtual wheel to the centre of gravity (m), Table 3.
            l2: 2.5,
        }
        dofs {
            /// Head vertical displacement `Y1` (m).
            y1: mass(m1),
            /// Chest and upper torso vertical displacement `Y2` (m).
            y2: mass(m2),
            /// Lower torso vertical displacement `Y3` (m).
            y3: mass(m3),
            /// Thigh and pelvis vertical displacement `Y4` (m).
            y4: mass(m4),
            /// Crew seat vertical displacement `Y5` (m).
            y5: mass(m5),
            /// Chassis bounce at its centre of gravity `Y` (m).
            y: mass(m6),
            /// Chassis pitch `theta` (rad); positive lifts the rear station.
            theta: inertia(iy),
            /// Rear virtual road wheel vertical displacement `Ywr` (m).
            ywr: mass(mwr),
            /// Front virtual road wheel vertical displacement `Ywf` (m).
            ywf: mass(mwf),
        }
        inputs {
            /// Road displacement under the front virtual wheel `a1` (m).
            a1: displacement,
            /// Road displacement under the rear virtual wheel `a2` (m).
            a2: displacement,
        }
        elements {
            spring_damper(k1, c1) between y1, y2;
            spring_damper(k2, c2) between y2, y3;
            spring_damper(k3, c3) between y3, y4;
            spring_damper(k4, c4) between y4, y5;
            seat_mount: spring_damper(k5, c5) between y5, y + xp*theta;
            rear: spring_damper(kr, cr) between y + l1*theta, ywr;
            front: spring_damper(kf, cf) between y - l2*theta, ywf;
            spring_damper(kwr, cwr) between ywr, a2;
            spring_damper(kwf, cwf) between ywf, a1;
        }
        outputs {
            /// Head displacement (m).
            head: y1,
            /// Chest and upper torso displacement (m).
            upper_torso: y2,
            /// Lower torso displacement (m).
            lower_torso: y3,
            /// Thigh and pelvis displacement (m).
            pelvis: y4,
            /// Seat displacement (m).
            seat: y5,
            /// Chassis bounce (m).
            chassis: y,
            /// Chassis pitch (rad).
            pitch: theta,
            /// Head acceleration (m/s^2).
            head_acc: acc(y1),
            /// Chest and upper torso acceleration (m/s^2).
            upper_torso_acc: acc(y2),
            /// Lower torso acceleration (m/s^2).
            lower_torso_acc: acc(y3),
            /// Thigh and pelvis acceleration (m/s^2).
            pelvis_acc: acc(y4),
            /// Seat acceleration (m/s^2).
            seat_acc: acc(y5),
            /// Chassis bounce acceleration (m/s^2).
            chassis_acc: acc(y),
            /// Chassis pitch acceleration (rad/s^2).
            pitch_acc: acc(theta),
            /// Seat suspension deflection `Y5 - Y - Xp*theta` (m).
            seat_travel: deflection(seat_mount),
        }
    }
}

crate::model! {
    /// Two-DoF crew-seat suspension (Fig. 2 and Section 5 of the seed paper).
    ///
    /// The seated occupant `u1` (sprung mass `ms`) rests on the crew seat
    /// `u2` (unsprung mass `mus`) through `ks` and `cs`; the seat rests on the
    /// floor, whose vertical displacement `w` is the disturbance `U` of the
    /// paper, through `kus` and `cus`. The actuator force `u` acts between
    /// occupant and seat (positive pushes them apart: `+u` on `u1`, `-u` on
    /// `u2`). The controlled output is the travel `U1 - U2`.
    ///
    /// Equations of motion (the tutorial bus-suspension model the paper uses,
    /// with `m1 = ms`, `m2 = mus`, `k1 = ks`, `k2 = kus`, `b1 = cs`, `b2 = cus`):
    ///
    /// ```text
    /// ms  U1'' + cs (U1' - U2') + ks (U1 - U2)                            =  u
    /// mus U2'' + cs (U2' - U1') + ks (U2 - U1) + cus (U2' - U') + kus (U2 - U) = -u
    /// ```
    pub struct CrewSeat {
        params {
            /// Sprung mass: the seated occupant `ms` (kg).
            ms: 61.0,
            /// Unsprung mass: the crew seat `mus` (kg).
            mus: 10.0,
            /// Occupant-to-seat stiffness `Ks` (N/m).
            ks: 49_340.0,
            /// Seat-to-floor stiffness `Kus` (N/m).
            kus: 90_000.0,
            /// Occupant-to-seat damping `Cs` (N s/m).
            cs: 2_475.0,
            /// Seat-to-floor damping `Cus` (N s/m).
            cus: 400.0,
        }
        dofs {
            /// Occupant displacement `U1` (m).
            u1: mass(ms),
            /// Seat displacement `U2` (m).
            u2: mass(mus),
        }
        inputs {
            /// Floor displacement `U`, the road disturbance (m).
            w: displacement,
            /// Actuator force between occupant and seat (N).
            u: force,
        }
        elements {
            spring_damper(ks, cs) between u1, u2;
            spring_damper(kus, cus) between u2, w;
            force(u) between u1, u2;
        }
        outputs {
            /// Suspension travel `U1 - U2` (m), the controlled output.
            travel: u1 - u2,
            /// Occupant acceleration (m/s^2).
            occupant_acc: acc(u1),
        }
    }
}

impl VehicleCrew {
    /// The same model with the values of the suspension stiffness and damping
    /// interchanged: `Kf = Kr = 1.043658e6` N/m, `Cf = Cr = 0.51905e5` N s/m
    /// for the defaults.
    ///
    /// This is the reading of Table 3 under which the chassis modes come near
    /// the frequencies the paper reports (see `docs/validation.md`): as
    /// printed, the suspension would sag 1.75 m under the chassis weight and
    /// be damped at 24 times critical; interchanged, it sags 0.087 m and is
    /// damped at 0.26 of critical.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::models::VehicleCrew;
    ///
    /// let swapped = VehicleCrew::DEFAULT.with_suspension_values_swapped();
    /// assert_eq!((swapped.kf, swapped.cf), (1.043658e6, 0.51905e5));
    /// ```
    pub const fn with_suspension_values_swapped(self) -> Self {
        Self {
            kf: self.cf,
            kr: self.cr,
            cf: self.kf,
            cr: self.kr,
            ..self
        }
    }
}

impl CrewSeat {
    /// The state-space realization the paper prints in Fig. 5: the tutorial
    /// bus-suspension form with states `[X1, X1', Y1, Y1']`-like coordinates
    /// (`Y1 = U1 - U2`), inputs `[u, U]` (actuator force, floor displacement)
    /// and the single output `Y1`. Continuous time; discretize it with ZOH.
    ///
    /// With `m1 = ms`, `m2 = mus`, `k1 = ks`, `k2 = kus`, `b1 = cs`, `b2 = cus`
    /// and `s = b1/m1 + b1/m2 + b2/m2`:
    ///
    /// ```text
    /// A = [ 0              1   0                       0     ]   B = [ 0            0            ]
    ///     [ -b1 b2/(m1 m2) 0   (b1/m1) s - k1/m1       -b1/m1 ]       [ 1/m1         b1 b2/(m1 m2) ]
    ///     [ b2/m2          0   -s                      1     ]       [ 0            -b2/m2       ]
    ///     [ k2/m2          0   -(k1/m1 + k1/m2 + k2/m2) 0     ]       [ 1/m1 + 1/m2  -k2/m2       ]
    /// C = [0 0 1 0],  D = [0 0]
    /// ```
    ///
    /// It has the transfer functions of the model generated from the
    /// topology; [`CrewSeat::tutorial_coordinates`] maps one state onto the other.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) when a
    /// parameter is not positive and finite (see `validate`).
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::models::CrewSeat;
    ///
    /// let sys = CrewSeat::DEFAULT.tutorial_realization()?;
    /// assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (4, 2, 1));
    /// assert!((sys.b[(1, 0)] - 1.0 / 61.0).abs() < 1e-15);
    /// # Ok::<(), lumped::Error>(())
    /// ```
    pub fn tutorial_realization(&self) -> crate::Result<crate::StateSpace> {
        self.validate()?;
        let (m1, m2, k1, k2, b1, b2) = (self.ms, self.mus, self.ks, self.kus, self.cs, self.cus);
        let s = b1 / m1 + b1 / m2 + b2 / m2;
        #[rustfmt::skip]
        let a = nalgebra::DMatrix::from_row_slice(4, 4, &[
            0.0,                  1.0, 0.0,                              0.0,
            -b1 * b2 / (m1 * m2), 0.0, (b1 / m1) * s - k1 / m1,          -b1 / m1,
            b2 / m2,              0.0, -s,                               1.0,
            k2 / m2,              0.0, -(k1 / m1 + k1 / m2 + k2 / m2),   0.0,
        ]);
        #[rustfmt::skip]
        let b = nalgebra::DMatrix::from_row_slice(4, 2, &[
            0.0,             0.0,
            1.0 / m1,        b1 * b2 / (m1 * m2),
            0.0,             -b2 / m2,
            1.0 / m1 + 1.0 / m2, -k2 / m2,
        ]);
        let c = nalgebra::DMatrix::from_row_slice(1, 4, &[0.0, 0.0, 1.0, 0.0]);
        crate::StateSpace::new(a, b, c, nalgebra::DMatrix::zeros(1, 2))
    }

    /// The change of coordinates `x_t = T x` from the physical states
    /// `x = [U1, U2, U1', U2']` of the generated model to the states `x_t` of
    /// [`CrewSeat::tutorial_realization`]:
    ///
    /// ```text
    /// x_t1 = U1
    /// x_t2 = U1'
    /// x_t3 = U1 - U2                                  (= Y1, the output)
    /// x_t4 = U1' - U2' + (b1/m1 + b1/m2) U1 - (b1/m1 + b1/m2 + b2/m2) U2
    /// ```
    ///
    /// A state-feedback gain `K_t` designed on the tutorial realization acts
    /// on the physical states as `K_t T`. (In the proper realization the last
    /// two states are `v = q' + M^-1 Cw w`; its `A` and force input are those
    /// of the physical one, so the same `T` applies.)
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::models::CrewSeat;
    ///
    /// let t = CrewSeat::DEFAULT.tutorial_coordinates();
    /// assert_eq!(t.shape(), (4, 4));
    /// assert!((t[(3, 0)] - (2475.0 / 61.0 + 2475.0 / 10.0)).abs() < 1e-12);
    /// ```
    pub fn tutorial_coordinates(&self) -> nalgebra::DMatrix<f64> {
        let (m1, m2, b1, b2) = (self.ms, self.mus, self.cs, self.cus);
        let r = b1 / m1 + b1 / m2;
        #[rustfmt::skip]
        let t = nalgebra::DMatrix::from_row_slice(4, 4, &[
            1.0, 0.0,            0.0, 0.0,
            0.0, 0.0,            1.0, 0.0,
            1.0, -1.0,           0.0, 0.0,
            r,   -(r + b2 / m2), 1.0, -1.0,
        ]);
        t
    }
}

/// The road bump of Section 3: a raised-cosine profile crossed at constant
/// speed, `a(t) = height/2 (1 - cos(omega t))` for `0 <= t <= periods *
/// wavelength / speed`, zero otherwise, with `omega = 2 pi speed / wavelength`.
///
/// The paper prints the window `0 <= t <= 2 lambda / V`: two full periods of
/// the cosine, that is two consecutive bumps of length `lambda` (8 m of
/// road); [`RoadBump::PAPER`] follows the print (`periods = 2`). A single bump
/// is `periods = 1`. The second wheel sees the same profile
/// [`RoadBump::delay`] later.
///
/// # Examples
///
/// ```
/// use lumped::models::RoadBump;
///
/// let bump = RoadBump::PAPER;
/// assert!((bump.omega() - 17.4515).abs() < 1e-4);   // paper: 17.45 rad/s
/// assert!((bump.delay(2.5 + 2.5) - 0.45).abs() < 1e-3); // paper: 0.45 s
/// assert!((bump.displacement(bump.duration() / 4.0) - 0.15).abs() < 1e-12);
/// assert_eq!(bump.displacement(1.0), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadBump {
    /// Bump height `A` (m); the profile rises from 0 to `A`.
    pub height: f64,
    /// Bump length `lambda` (m), one period of the cosine.
    pub wavelength: f64,
    /// Vehicle speed `V` (m/s).
    pub speed: f64,
    /// Number of cosine periods in the window (2 as printed).
    pub periods: f64,
}

impl Default for RoadBump {
    fn default() -> Self {
        Self::PAPER
    }
}

impl RoadBump {
    /// The paper's bump: `A = 0.15` m, `lambda = 4` m, `V = 11.11` m/s
    /// (40 km/h), window `2 lambda / V`.
    ///
    /// ```
    /// use lumped::models::RoadBump;
    ///
    /// let bump = RoadBump::PAPER;
    /// assert!((bump.omega() - 17.45).abs() < 5e-3); // 2 pi V / lambda, printed 17.45 rad/s
    /// ```
    pub const PAPER: Self = Self {
        height: 0.15,
        wavelength: 4.0,
        speed: 11.11,
        periods: 2.0,
    };

    /// Circular frequency `omega = 2 pi V / lambda` (rad/s).
    ///
    /// ```
    /// # use lumped::models::RoadBump;
    /// assert!((RoadBump::PAPER.omega() - 2.0 * std::f64::consts::PI * 11.11 / 4.0).abs() < 1e-12);
    /// ```
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.speed / self.wavelength
    }

    /// Length of the window in time, `periods * lambda / V` (s).
    ///
    /// ```
    /// # use lumped::models::RoadBump;
    /// assert!((RoadBump::PAPER.duration() - 8.0 / 11.11).abs() < 1e-12);
    /// ```
    pub fn duration(&self) -> f64 {
        self.periods * self.wavelength / self.speed
    }

    /// Time for the vehicle to travel `distance` (s): the lag `alpha =
    /// (l1 + l2) / V` between the wheels for `distance = l1 + l2`.
    ///
    /// ```
    /// # use lumped::models::RoadBump;
    /// assert!((RoadBump::PAPER.delay(11.11) - 1.0).abs() < 1e-12);
    /// ```
    pub fn delay(&self, distance: f64) -> f64 {
        distance / self.speed
    }

    /// Road displacement `a(t)` (m) under a wheel that reaches the bump at `t = 0`.
    ///
    /// ```
    /// # use lumped::models::RoadBump;
    /// assert_eq!(RoadBump::PAPER.displacement(-0.1), 0.0);
    /// ```
    pub fn displacement(&self, t: f64) -> f64 {
        if self.inside(t) {
            0.5 * self.height * (1.0 - (self.omega() * t).cos())
        } else {
            0.0
        }
    }

    /// Road displacement rate `a'(t)` (m/s).
    ///
    /// ```
    /// # use lumped::models::RoadBump;
    /// let bump = RoadBump::PAPER;
    /// let t = bump.duration() / 8.0; // a quarter period: steepest climb
    /// assert!((bump.rate(t) - 0.5 * bump.height * bump.omega()).abs() < 1e-12);
    /// ```
    pub fn rate(&self, t: f64) -> f64 {
        if self.inside(t) {
            0.5 * self.height * self.omega() * (self.omega() * t).sin()
        } else {
            0.0
        }
    }

    fn inside(&self, t: f64) -> bool {
        (0.0..=self.duration()).contains(&t)
    }
}
