//! The 9-DoF vehicle-crew half-plane model of Fig. 1 (two virtual road-wheel
//! stations) and its active variant with a seat actuator.

use super::crew::crew_on_chassis;

/// Declares a two-station vehicle under the crew: Table 3's virtual
/// suspension stations at `y + l1*theta` (rear) and `y - l2*theta` (front),
/// their road wheels and the two road inputs, plus the given extras.
macro_rules! two_station_vehicle {
    (
        $(#[$attr:meta])*
        $name:ident {
            $(params { $($params:tt)* })?
            inputs { $($inputs:tt)* }
            elements { $($elements:tt)* }
        }
    ) => {
        crew_on_chassis! {
            $(#[$attr])*
            $name {
                params {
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
                    /// Distance `l1` from the rear virtual wheel to the centre of gravity (m), Table 3.
                    l1: 2.5,
                    /// Distance `l2` from the front virtual wheel to the centre of gravity (m), Table 3.
                    l2: 2.5,
                    $($($params)*)?
                }
                dofs {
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
                    $($inputs)*
                }
                elements {
                    rear: spring_damper(kr, cr) between y + l1*theta, ywr;
                    front: spring_damper(kf, cf) between y - l2*theta, ywf;
                    spring_damper(kwr, cwr) between ywr, a2;
                    spring_damper(kwf, cwf) between ywf, a1;
                    $($elements)*
                }
                outputs {}
            }
        }
    };
}

two_station_vehicle! {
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
/// let modes = lumped::modal::undamped_of(&VehicleCrew::DEFAULT)?;
/// let bounce = modes.mode_for_name("y")?;
/// assert!((modes.frequencies_hz()[bounce] - 0.3760).abs() < 5e-5); // Table 3 as printed
/// # Ok::<(), lumped::Error>(())
/// ```
    VehicleCrew {
        inputs {}
        elements {}
    }
}

two_station_vehicle! {
    /// [`VehicleCrew`] with an actuator in the seat suspension: the force
    /// input `u` (N) acts between the seat `y5` and its mount on the chassis
    /// `y + xp*theta`, in parallel with `k5` and `c5` (positive pushes the
    /// seat up and the chassis down).
    ///
    /// This is the plant on which the seat controllers designed on the 2-DoF
    /// [`CrewSeat`](super::CrewSeat) are closed around the whole vehicle; its
    /// parameters, coordinates and outputs are those of [`VehicleCrew`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::SecondOrderModel;
    /// use lumped::models::ActiveVehicleCrew;
    ///
    /// assert_eq!((ActiveVehicleCrew::N, ActiveVehicleCrew::N_W, ActiveVehicleCrew::N_U), (9, 2, 1));
    /// let fu = ActiveVehicleCrew::DEFAULT.force_input();
    /// assert_eq!((fu[(4, 0)], fu[(5, 0)]), (1.0, -1.0)); // +u on the seat, -u on the chassis
    /// ```
    ActiveVehicleCrew {
        inputs {
            /// Seat actuator force between the seat and the chassis (N).
            u: force,
        }
        elements {
            force(u) between y5, y + xp*theta;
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

/// Declares a two-station vehicle with end-stops on the seat mount: the
/// seat travel `y5 - y - xp*theta` is free within `+-stroke`, beyond it a
/// rubber stop of stiffness `kstop` and damping `cstop` pushes back.
macro_rules! seat_stops {
    (
        $(#[$attr:meta])*
        $name:ident {
            inputs { $($inputs:tt)* }
            elements { $($elements:tt)* }
        }
    ) => {
        two_station_vehicle! {
            $(#[$attr])*
            $name {
                params {
                    /// Seat suspension stroke on either side of the static position (m):
                    /// +-50 mm, the stroke assumed in `docs/comfort.md` (not given by the paper).
                    stroke: 0.05,
                    /// End-stop buffer stiffness (N/m), assumed: an elastomer buffer about
                    /// eleven times as stiff as the seat suspension `k5`; the paper gives none.
                    kstop: 2.0e5,
                    /// End-stop buffer damping (N s/m), assumed: about 7 % of critical for
                    /// the seat and occupant (65 kg) on the buffer.
                    cstop: 500.0,
                }
                inputs { $($inputs)* }
                elements {
                    seat_stop: endstop(kstop, cstop, stroke) between y5, y + xp*theta;
                    $($elements)*
                }
            }
        }
    };
}

seat_stops! {
    /// [`VehicleCrew`] with end-stops on the seat mount: the seat travel
    /// `y5 - y - xp*theta` is free within `+-stroke` (50 mm), and beyond it an
    /// elastomer buffer (`kstop`, `cstop`) pushes back, unilaterally
    /// (`endstop` in `model!`). Its matrices are those of [`VehicleCrew`]
    /// (the stops open); [`simulate::piecewise`](crate::simulate::piecewise)
    /// follows the contacts.
    ///
    /// The stroke and the buffer are assumptions, not data of the paper:
    /// `+-50 mm` is a typical working stroke of a suspension seat, and the
    /// buffer's `2e5 N/m`, `500 N s/m` are assumed, of the order used for
    /// elastomer end-stops modelled as linear spring-dampers in end-stop
    /// studies; no value is taken from a measured seat, and
    /// `docs/comfort.md` shows how the results move when they are varied.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::SecondOrderModel;
    /// use lumped::models::{VehicleCrew, VehicleCrewWithStops};
    ///
    /// let stopped = VehicleCrewWithStops::DEFAULT;
    /// assert_eq!(stopped.k(), VehicleCrew::DEFAULT.k()); // the free regime
    /// let stops = stopped.end_stops();
    /// assert_eq!(stops[0].name, "seat_stop");
    /// assert_eq!((stops[0].q[4], stops[0].q[5]), (1.0, -1.0)); // y5 - y - xp*theta
    /// assert_eq!(stops[0].upper, 0.05);
    /// ```
    VehicleCrewWithStops {
        inputs {}
        elements {}
    }
}

seat_stops! {
    /// [`ActiveVehicleCrew`] with the end-stops of [`VehicleCrewWithStops`]
    /// on the seat mount.
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::SecondOrderModel;
    /// use lumped::models::ActiveVehicleCrewWithStops;
    ///
    /// let m = ActiveVehicleCrewWithStops::DEFAULT;
    /// assert_eq!((ActiveVehicleCrewWithStops::N_W, ActiveVehicleCrewWithStops::N_U), (2, 1));
    /// assert_eq!(m.end_stops()[0].k, 2.0e5);
    /// ```
    ActiveVehicleCrewWithStops {
        inputs {
            /// Seat actuator force between the seat and the chassis (N).
            u: force,
        }
        elements {
            force(u) between y5, y + xp*theta;
        }
    }
}

impl VehicleCrewWithStops {
    /// The same model with the suspension stiffness and damping values
    /// interchanged, as [`VehicleCrew::with_suspension_values_swapped`].
    ///
    /// # Examples
    ///
    /// ```
    /// use lumped::models::VehicleCrewWithStops;
    ///
    /// let swapped = VehicleCrewWithStops::DEFAULT.with_suspension_values_swapped();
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
