//! Ride comfort of the crew on the whole vehicle, on the library's API: the
//! paper's seat controllers (designed on the 2-DoF seat) closed around the
//! 9-DoF vehicle at `TS = 0.5 ms`, what their stability depends on, a
//! redesign on the full model, the seat optimisation, and the 7-station
//! tracked vehicle against the 2-station one; ISO 2631-1 verdicts from the
//! seat surface on ISO 8608 roads.
//!
//! `cargo run --release --example comfort` (docs/comfort.md reads the output).

use lumped::models::paper_comfort as designs;
mod robustness;
mod seat;
mod stations;

use lumped::comfort::{ComfortReaction, DailyExposure, HealthGuidance, Weighting, ride_rms};
use lumped::models::{ActiveVehicleCrew, paper_bump};
use lumped::road::{Iso8608, RoadInput};
use lumped::{Result, StateSpace, simulate};

use designs::{Design, FORCE, MEASURED, ROAD, TS, closed_loop, spectral_radius};

/// The paper's 40 km/h (m/s): the wheelbase is then 900 samples of `TS`,
/// a whole-sample delay as the discrete ride analysis requires.
pub const SPEED: f64 = 40.0 / 3.6;
/// Road classes of the tables.
pub const CLASSES: [Iso8608; 5] = [Iso8608::A, Iso8608::B, Iso8608::C, Iso8608::D, Iso8608::E];
/// The assumed seat stroke (m): +-50 mm (no stroke is given for this seat).
pub const HALF_STROKE: f64 = 0.05;
/// A working day (h).
const DAY_HOURS: f64 = 8.0;

/// One design on the vehicle.
struct Case {
    design: Design,
    controller: Option<StateSpace>,
    plant: StateSpace,
    /// Inputs `[a1, a2]`, outputs `designs::OUTPUTS` (and `u`, closed).
    closed: StateSpace,
    radius: f64,
}

impl Case {
    fn new(design: Design, plant: &StateSpace) -> Result<Self> {
        let controller = design.controller(plant)?;
        let closed = closed_loop(plant, controller.as_ref())?;
        let radius = spectral_radius(&closed)?;
        Ok(Self {
            design,
            controller,
            plant: plant.clone(),
            closed,
            radius,
        })
    }

    fn stable(&self) -> bool {
        self.radius < 1.0
    }

    /// R.m.s. of `output` on `class` at [`SPEED`].
    fn rms(&self, output: &str, weighting: Option<Weighting>, class: Iso8608) -> Result<f64> {
        ride_rms(
            &self.closed,
            &road(class, SPEED, wheelbase()),
            output,
            weighting,
        )
    }
}

fn wheelbase() -> f64 {
    let v = designs::vehicle();
    v.l1 + v.l2
}

/// An ISO 8608 road under both wheels of the two-station vehicle.
pub fn road(class: Iso8608, speed: f64, wheelbase: f64) -> RoadInput {
    RoadInput::iso8608(class, speed)
        .wheel_at(ROAD[0], 0.0)
        .wheel_at(ROAD[1], wheelbase)
}

/// `rows` as an aligned text table under `header`.
pub fn table(header: &[&str], rows: &[Vec<String>]) {
    let width: Vec<usize> = (0..header.len())
        .map(|j| {
            rows.iter()
                .map(|r| r.get(j).map_or(0, String::len))
                .chain([header[j].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: Vec<&str>| {
        let s: Vec<String> = cells
            .iter()
            .zip(&width)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect();
        println!("  {}", s.join("  "));
    };
    line(header.to_vec());
    for r in rows {
        line(r.iter().map(String::as_str).collect());
    }
}

/// A section title.
pub fn title(s: &str) {
    println!("\n== {s}\n");
}

/// The ISO 2631-1 comfort reactions (Annex C) of a seat-surface `a_w`, as words.
pub fn reaction(a_w: f64) -> Result<String> {
    Ok(ComfortReaction::for_rms(a_w)?
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(" / "))
}

/// The Annex B health guidance of `a_w` for a working day (VDV estimated as 1.4 a_w T^1/4).
pub fn health(a_w: f64) -> Result<HealthGuidance> {
    HealthGuidance::new(
        a_w,
        DAY_HOURS,
        DailyExposure::estimated_vdv(a_w, DAY_HOURS * 3600.0)?,
    )
}

fn margins_row(l: &StateSpace) -> Result<Vec<String>> {
    let m = l.stability_margins()?;
    let hz = |w: Option<f64>| {
        w.map_or("-".into(), |w| {
            format!("{:.2}", w / (2.0 * std::f64::consts::PI))
        })
    };
    Ok(vec![
        format!("{:.1}", 20.0 * m.gain_margin().log10()),
        hz(m.phase_crossover()),
        format!("{:.1}", m.phase_margin()),
        hz(m.gain_crossover()),
        format!("{:.3}", m.stability_margin()),
    ])
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let vehicle = designs::vehicle();
    let plant = designs::plant(&vehicle)?;
    let optimum = seat::optimise(&seat::physical(), Iso8608::C, SPEED, None)?;
    let (k5, c5) = (optimum.value("k5")?, optimum.value("c5")?);
    let soft = designs::plant(&ActiveVehicleCrew { k5, c5, ..vehicle })?;
    println!(
        "optimised passive seat (class C, 40 km/h, r.m.s. travel <= {:.1} mm): k5 = {k5:.0} N/m, c5 = {c5:.2} N s/m (Table 3: {:.0}, {:.0})",
        1e3 * HALF_STROKE / 3.0,
        vehicle.k5,
        vehicle.c5
    );
    let cases = Design::ALL
        .into_iter()
        .map(|d| Case::new(d, if d.on_optimised_seat() { &soft } else { &plant }))
        .collect::<Result<Vec<_>>>()?;

    stability(&cases, &plant, &vehicle)?;
    fig5_verdict(&plant, &vehicle)?;
    noise_sweep(&plant)?;
    transmissibility(&cases)?;
    ride(&cases)?;
    stations::print()?;
    seat::print(&optimum)?;
    Ok(())
}

fn stability(cases: &[Case], plant: &StateSpace, vehicle: &ActiveVehicleCrew) -> Result<()> {
    title("The seat controllers on the 9-DoF vehicle (Ts = 0.5 ms, ZOH)");
    println!(
        "  plant: ActiveVehicleCrew, Table 3 suspension values interchanged, {} states; measured seat_travel, actuator u",
        plant.n_states()
    );
    let seat = designs::seat_plant()?;
    for (label, gain) in [
        ("paper (2-DoF)", designs::paper_gain()?.gain),
        ("DLQR (2-DoF)", designs::seat_lqr_gain()?.gain),
    ] {
        let k = designs::seat_controller(&gain, designs::SEAT_NOISE)?;
        let own = lumped::connect(&[&seat, &k], &["w"], &[MEASURED])?;
        println!(
            "  {label} closed around the 2-DoF CrewSeat it was designed on: max |z| = {:.6}",
            spectral_radius(&own)?
        );
    }
    let mut rows = Vec::new();
    for c in cases {
        let mut row = vec![
            c.design.label().to_owned(),
            c.closed.n_states().to_string(),
            format!("{:.6}", c.radius),
            if c.stable() { "yes" } else { "NO" }.to_owned(),
        ];
        match &c.controller {
            Some(k) => row.extend(margins_row(&designs::loop_transfer(&c.plant, k)?)?),
            None => row.extend(["-"; 5].map(String::from)),
        }
        rows.push(row);
    }
    table(
        &[
            "design",
            "states",
            "max |z|",
            "stable",
            "GM (dB)",
            "at (Hz)",
            "PM (deg)",
            "at (Hz)",
            "min |1+L|",
        ],
        &rows,
    );
    println!(
        "  margins of L = -K G broken at the actuator (lumped's stability_margins, crossings located exactly); GM: the gain change to the nearest phase crossover (negative: a reduction)"
    );
    for c in cases.iter().filter(|c| !c.stable()) {
        for p in c
            .closed
            .poles()?
            .iter()
            .filter(|p| p.norm() >= 1.0 && p.im >= 0.0)
        {
            let s = p.ln() / TS;
            println!(
                "  {}: unstable pole z = {:.6} ({:.3} Hz, damping ratio {:.4})",
                c.design.label(),
                p,
                s.norm() / (2.0 * std::f64::consts::PI),
                -s.re / s.norm()
            );
        }
    }
    let (paper, lqr) = (designs::paper_gain()?.gain, designs::seat_lqr_gain()?.gain);
    println!(
        "  integral gains on int(travel): paper {:.4e}, DLQR {:.4e} ({:.1} times the paper's)",
        paper[(0, 4)],
        lqr[(0, 4)],
        lqr[(0, 4)] / paper[(0, 4)]
    );
    println!(
        "  the same 2-DoF gains fed back directly from measured vehicle states (U1 = centre of mass of seat and occupant, U2 = floor, absolute):"
    );
    for (label, gain) in [("paper (2-DoF)", paper), ("DLQR (2-DoF)", lqr)] {
        let (closed, l) = robustness::direct_feedback(vehicle, plant, &gain)?;
        let r = spectral_radius(&closed)?;
        let aw = if r < 1.0 {
            format!(
                "{:.3} m/s^2",
                ride_rms(
                    &closed,
                    &road(Iso8608::C, SPEED, wheelbase()),
                    "seat_acc",
                    Some(Weighting::Wk)
                )?
            )
        } else {
            "unstable".into()
        };
        let m = margins_row(&l)?;
        println!(
            "    {label}: max |z| = {r:.6}, GM {} dB, PM {} deg, min |1+L| {}, seat a_w on class C {aw}",
            m[0], m[2], m[4]
        );
    }
    Ok(())
}

/// Fig. 5's instability on the vehicle against the modelling choices it depends on.
fn fig5_verdict(
    plant: &StateSpace,
    vehicle: &ActiveVehicleCrew,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    title("Fig. 5 on the vehicle: what the verdict depends on");
    let (m, zero, gap) = robustness::own_loop()?;
    println!(
        "  its own loop (state feedback on the augmented 2-DoF model): GM {:+.2} dB at {:.1} Hz, PM {:.1} deg; a pole placed on the sampling zero z = {:.4} (nearest closed-loop pole {gap:.1e} from it)",
        20.0 * m.gain_margin().log10(),
        m.phase_crossover().unwrap_or(f64::NAN) / (2.0 * std::f64::consts::PI),
        m.phase_margin(),
        zero.re
    );
    let rows = [10e-6, 30e-6, 50e-6, 70e-6, 80e-6, 100e-6, 300e-6, 1e-3]
        .iter()
        .map(|&s| {
            Ok(vec![
                format!("{:.0}", s * 1e6),
                format!("{:.6}", robustness::with_sensor_noise(plant, s)?),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    println!(
        "  through the 2-DoF Kalman predictor, against the sensor noise it assumes (1 mm of floor motion):"
    );
    table(&["noise (um)", "max |z|"], &rows);
    println!(
        "  stable from {:.1} um of assumed sensor noise",
        1e6 * robustness::noise_threshold(plant, 10e-6, 1e-3)?
    );
    let rows = [5.0, 10.0, 20.0, 50.0, 100.0, 200.0]
        .iter()
        .map(|&f| {
            Ok(vec![
                format!("{f}"),
                format!("{:.6}", robustness::with_luenberger(plant, f)?),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    println!(
        "  through Luenberger observers of the 2-DoF model (four poles, Butterworth pattern):"
    );
    table(&["observer (Hz)", "max |z|"], &rows);
    let (on_vehicle, on_mass) = robustness::vehicle_and_rigid_mass(plant, vehicle)?;
    let show = |p: &[lumped::nalgebra::Complex<f64>]| {
        p.iter()
            .map(|z| format!("{z:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "  unstable poles (10 um predictor): on the 9-DoF vehicle {}; on a {:.1} kg rigid mass on k5, c5 {}",
        show(&on_vehicle),
        vehicle.m1 + vehicle.m2 + vehicle.m3 + vehicle.m4 + vehicle.m5,
        show(&on_mass)
    );
    let paper = Design::Paper.controller(plant)?.ok_or("no controller")?;
    let paper_gm = designs::loop_transfer(plant, &paper)?
        .stability_margins()?
        .gain_margin();
    let travel_per_newton = |sys: StateSpace| -> Result<f64> {
        Ok(sys.select_names(&[FORCE], &[MEASURED])?.dc_gain()?[(0, 0)])
    };
    let (on_seat, on_car) = (
        travel_per_newton(designs::seat_plant()?)?,
        travel_per_newton(plant.clone())?,
    );
    println!(
        "  static compliance travel/u: 2-DoF seat {on_seat:.3e} m/N (1/Ks), vehicle {on_car:.3e} m/N (1/k5): {:.2} times the loop gain the design assumed, against a gain reduction by {:.2} that the loop's margin asks for",
        on_car / on_seat,
        1.0 / paper_gm
    );
    println!(
        "  so the instability is the observer's (a 10 um predictor is fast enough to cancel the sampling zero the design placed a pole on), not the vehicle's"
    );
    Ok(())
}

fn noise_sweep(plant: &StateSpace) -> Result<()> {
    title("LQG on the 9-DoF model: predictor measurement noise against margins and comfort");
    let mut rows = Vec::new();
    for v in [1e-10, 1e-8, designs::VEHICLE_NOISE.measurement] {
        let noise = designs::Noise {
            measurement: v,
            ..designs::VEHICLE_NOISE
        };
        let k = designs::vehicle_lqg(plant, &designs::VEHICLE_WEIGHTS, noise)?;
        let c = Case {
            design: Design::VehicleLqg,
            closed: closed_loop(plant, Some(&k))?,
            radius: 0.0,
            controller: None,
            plant: plant.clone(),
        };
        let m = margins_row(&designs::loop_transfer(plant, &k)?)?;
        let aw = c.rms("seat_acc", Some(Weighting::Wk), Iso8608::C)?;
        rows.push(vec![
            format!("{v:.0e}"),
            format!("{:.6}", spectral_radius(&c.closed)?),
            m[0].clone(),
            m[2].clone(),
            m[4].clone(),
            format!("{aw:.3}"),
        ]);
    }
    table(
        &[
            "noise (m^2)",
            "max |z|",
            "GM (dB)",
            "PM (deg)",
            "min |1+L|",
            "seat a_w C",
        ],
        &rows,
    );
    Ok(())
}

fn transmissibility(cases: &[Case]) -> Result<()> {
    title("Closed-loop transmissibility floor -> head |Y1 / Y| under heave");
    let f = [0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 50.0];
    let w: Vec<f64> = f.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
    let mut rows = Vec::new();
    for c in cases.iter().filter(|c| c.stable()) {
        let fr = c.closed.frequency_response(&w)?;
        let heave = |o: &str| -> Result<Vec<_>> {
            let (o, i, j) = (
                c.closed.output_index(o)?,
                c.closed.input_index(ROAD[0])?,
                c.closed.input_index(ROAD[1])?,
            );
            Ok(fr
                .response(o, i)
                .iter()
                .zip(fr.response(o, j))
                .map(|(a, b)| a + b)
                .collect())
        };
        let (head, floor) = (heave("head")?, heave("chassis")?);
        let mut row = vec![c.design.label().to_owned()];
        row.extend(
            head.iter()
                .zip(&floor)
                .map(|(h, f)| format!("{:.3}", (h / f).norm())),
        );
        rows.push(row);
    }
    let header: Vec<String> = std::iter::once("design".to_owned())
        .chain(f.iter().map(|f| format!("{f} Hz")))
        .collect();
    table(
        &header.iter().map(String::as_str).collect::<Vec<_>>(),
        &rows,
    );
    Ok(())
}

/// Peaks of the closed loop on the paper's bump (0.15 m, 4 m, 11.11 m/s), 4 s.
fn bump(c: &Case) -> Result<Vec<f64>> {
    let events = paper_bump(wheelbase());
    let n = (4.0 / TS).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * TS).collect();
    let z = events.event_displacements(&times)?;
    let mut u = lumped::nalgebra::DMatrix::zeros(c.closed.n_inputs(), n);
    for (w, road) in ROAD.iter().zip(&z) {
        let i = c.closed.input_index(w)?;
        for (k, v) in road.iter().enumerate() {
            u[(i, k)] = *v;
        }
    }
    let r = simulate::lsim(&c.closed, &u, None)?;
    let peak = |name: &str| -> Result<f64> {
        Ok(r.output(name)?.iter().fold(0.0_f64, |m, v| m.max(v.abs())))
    };
    let force = if c.controller.is_some() {
        peak(FORCE)?
    } else {
        0.0
    };
    Ok(vec![
        peak(MEASURED)?,
        force,
        peak("seat_acc")?,
        peak("head_acc")?,
    ])
}

fn ride(cases: &[Case]) -> Result<()> {
    title(
        "ISO 2631-1 at the seat surface (Wk, vertical): a_w (m/s^2) on ISO 8608 roads at 40 km/h",
    );
    let mut rows = Vec::new();
    for c in cases.iter().filter(|c| c.stable()) {
        let mut row = vec![c.design.label().to_owned()];
        for class in CLASSES {
            row.push(format!(
                "{:.3}",
                c.rms("seat_acc", Some(Weighting::Wk), class)?
            ));
        }
        let seat_c = c.rms("seat_acc", Some(Weighting::Wk), Iso8608::C)?;
        row.push(format!(
            "{:.3}",
            c.rms("head_acc", Some(Weighting::Wk), Iso8608::C)?
        ));
        row.push(reaction(seat_c)?);
        rows.push(row);
    }
    table(
        &[
            "design",
            "A",
            "B",
            "C",
            "D",
            "E",
            "head (C)",
            "comfort on class C (Annex C)",
        ],
        &rows,
    );
    println!(
        "  the verdicts read the seat-surface a_w; the head's Wk-weighted acceleration is a response (Wk is defined at the seat and already holds the body's response)"
    );
    let passive = cases[0].rms("seat_acc", Some(Weighting::Wk), Iso8608::C)?;
    println!(
        "  health guidance (Annex B), 8 h a day on class C, passive seat: {}",
        health(passive)?
    );

    title("Actuator on the class-C road at 40 km/h (r.m.s.) and on the paper's bump (peaks)");
    let mut rows = Vec::new();
    let mut beyond = Vec::new();
    for c in cases.iter().filter(|c| c.stable()) {
        let travel = c.rms(MEASURED, None, Iso8608::C)?;
        let force = if c.controller.is_some() {
            c.rms(FORCE, None, Iso8608::C)?
        } else {
            0.0
        };
        let b = bump(c)?;
        if b[0] > HALF_STROKE {
            beyond.push(format!("{} {:.0} mm", c.design.label(), 1e3 * b[0]));
        }
        rows.push(vec![
            c.design.label().to_owned(),
            format!("{:.2}", 1e3 * travel),
            format!("{force:.1}"),
            format!("{:.2}", 3e3 * travel),
            format!("{:.0}", 3.0 * force),
            format!("{:.1}", 1e3 * b[0]),
            format!("{:.0}", b[1]),
            format!("{:.2}", b[2]),
            format!("{:.2}", b[3]),
        ]);
    }
    table(
        &[
            "design",
            "travel rms (mm)",
            "force rms (N)",
            "3 sigma stroke (mm)",
            "3 sigma force (N)",
            "bump travel (mm)",
            "bump force (N)",
            "bump seat acc",
            "bump head acc",
        ],
        &rows,
    );
    println!("  stroke = seat travel (the actuator is in parallel with k5, c5)");
    if !beyond.is_empty() {
        println!(
            "  BEYOND THE STROKE: on the bump the linear model's seat travels {} on an assumed +-{:.0} mm stroke: the seat would hit its end-stops, so these bump figures are not what the crew feels; the end-stop model (models::VehicleCrewWithStops, cargo run --release --example endstops) simulates the impacts",
            beyond.join(", "),
            1e3 * HALF_STROKE
        );
    }
    Ok(())
}
