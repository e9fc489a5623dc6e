//! Ride of a (closed) discrete vehicle loop: r.m.s. values on ISO 8608
//! random roads from the loop's frequency response, the paper's bump and a
//! random-road record in time. Computations only.
//!
//! The random-road figures integrate the one-sided PSD
//! `|H_front(f) + H_rear(f) e^{-j 2 pi f tau}|^2 |W(f)|^2 G(f)` by the
//! trapezoidal rule on a grid logarithmic below 1 Hz and uniform at
//! 0.01 Hz above (the wheel delays `tau` make the integrand oscillate with
//! period `1 / tau` in `f`), up to 200 Hz; `H` is the
//! discrete loop's response at `z = exp(j 2 pi f TS)` (ZOH of the road, a
//! half-sample lag, negligible below 200 Hz). On the passive vehicle the
//! result is checked against `comfort::ride_rms` on the continuous model.

use std::cell::RefCell;
use std::rc::Rc;

use lumped::comfort::Weighting;
use lumped::models::{PAPER_BUMP_SPEED, paper_bump};
use lumped::nalgebra::{Complex, DMatrix};
use lumped::road::{Iso8608, Profile};
use lumped::simulate;
use lumped::{Error, FrequencyResponse, Result, SecondOrderModel, StateSpace};

use crate::control::{ROAD, log_grid};
use crate::paper_seat::TS;

/// Highest frequency of the random-road integrals (Hz).
pub const F_MAX: f64 = 200.0;

/// The frequency grid of the integrals: 200 log-spaced points on
/// 0.01-1 Hz, then a step of `df` Hz to [`F_MAX`].
pub fn grid(df: f64) -> Vec<f64> {
    let mut f = log_grid(0.01, 1.0, 200);
    f.pop();
    let n = ((F_MAX - 1.0) / df).round() as usize;
    f.extend((0..=n).map(|i| 1.0 + i as f64 * df));
    f
}

/// The responses of every output of a system to each of its road inputs
/// on a frequency grid; the road's speed, class and the wheel delays enter
/// only when an r.m.s. is formed.
pub struct RoadResponse {
    f_hz: Vec<f64>,
    names: Vec<String>,
    /// `h[o][i][k]`: output `o` from road input `i` at `f_hz[k]`.
    h: Vec<Vec<Vec<Complex<f64>>>>,
    /// `|W(f_hz[k])|^2` of each weighting asked for so far.
    weights: RefCell<Vec<(Weighting, Rc<[f64]>)>>,
}

impl RoadResponse {
    /// The responses of the loop `sys` (inputs `[a1, a2]`) at `f_hz`.
    pub fn new(sys: &StateSpace, f_hz: &[f64]) -> Result<Self> {
        let fr = sys.frequency_response(&omega(f_hz))?;
        let inputs = [sys.input_index(ROAD[0])?, sys.input_index(ROAD[1])?];
        Ok(Self::from_response(
            &fr,
            sys.output_names().to_vec(),
            &inputs,
            f_hz,
        ))
    }

    /// The responses of a second-order model to the road inputs `inputs`.
    pub fn of_model<M: SecondOrderModel>(
        model: &M,
        inputs: &[String],
        f_hz: &[f64],
    ) -> Result<Self> {
        let fr = model.frequency_response(&omega(f_hz))?;
        let cols = inputs
            .iter()
            .map(|i| fr.input_index(i))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self::from_response(
            &fr,
            fr.output_names().to_vec(),
            &cols,
            f_hz,
        ))
    }

    fn from_response(
        fr: &FrequencyResponse,
        names: Vec<String>,
        inputs: &[usize],
        f_hz: &[f64],
    ) -> Self {
        let h = (0..names.len())
            .map(|o| inputs.iter().map(|&i| fr.response(o, i)).collect())
            .collect();
        Self {
            f_hz: f_hz.to_vec(),
            names,
            h,
            weights: RefCell::new(Vec::new()),
        }
    }

    /// The response of `output` to one road whose inputs meet it `delays`
    /// seconds after the reference: `sum_i H_i exp(-j w tau_i)`.
    pub fn on_road(&self, output: &str, delays: &[f64]) -> Result<Vec<Complex<f64>>> {
        let o = self.index(output)?;
        Ok((0..self.f_hz.len())
            .map(|k| {
                let w = 2.0 * std::f64::consts::PI * self.f_hz[k];
                self.h[o]
                    .iter()
                    .zip(delays)
                    .map(|(h, tau)| h[k] * Complex::from_polar(1.0, -w * tau))
                    .sum()
            })
            .collect())
    }

    /// `|W|^2` on the grid, computed once per weighting.
    fn weight(&self, w: Weighting) -> Rc<[f64]> {
        let mut cache = self.weights.borrow_mut();
        if let Some((_, v)) = cache.iter().find(|(x, _)| *x == w) {
            return Rc::clone(v);
        }
        let v: Rc<[f64]> = self
            .f_hz
            .iter()
            .map(|&f| w.response(f).norm_sqr())
            .collect();
        cache.push((w, Rc::clone(&v)));
        v
    }

    fn index(&self, output: &str) -> Result<usize> {
        self.names
            .iter()
            .position(|n| n == output)
            .ok_or_else(|| Error::UnknownName {
                kind: "output",
                name: output.to_owned(),
                known: self.names.clone(),
            })
    }

    /// R.m.s. of `output` on a road of `class` at `speed` met with `delays`,
    /// weighted by `weighting` (`None`: unweighted).
    pub fn rms(
        &self,
        output: &str,
        weighting: Option<Weighting>,
        class: Iso8608,
        speed: f64,
        delays: &[f64],
    ) -> Result<f64> {
        let h = self.on_road(output, delays)?;
        let weights = weighting.map(|w| self.weight(w));
        let psd = self
            .f_hz
            .iter()
            .zip(&h)
            .enumerate()
            .map(|(k, (&f, h))| {
                let w = weights.as_ref().map_or(1.0, |w| w[k]);
                Ok(h.norm_sqr() * w * class.temporal_psd(speed, f)?)
            })
            .collect::<Result<Vec<f64>>>()?;
        let variance: f64 = self
            .f_hz
            .windows(2)
            .zip(psd.windows(2))
            .map(|(f, p)| 0.5 * (f[1] - f[0]) * (p[0] + p[1]))
            .sum();
        Ok(variance.sqrt())
    }
}

fn omega(f_hz: &[f64]) -> Vec<f64> {
    f_hz.iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect()
}

/// A record of the loop in time: time and the named outputs.
pub struct Record {
    pub time: Vec<f64>,
    pub names: Vec<String>,
    pub outputs: Vec<Vec<f64>>,
}

impl Record {
    /// The samples of output `name` (empty when the loop has none).
    pub fn output(&self, name: &str) -> &[f64] {
        self.names
            .iter()
            .position(|n| n == name)
            .map_or(&[], |i| &self.outputs[i])
    }

    /// Largest `|value|` of output `name`.
    pub fn peak(&self, name: &str) -> f64 {
        self.output(name)
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
    }
}

/// A road record under both wheels: sample times and the front and rear
/// road heights, the rear `wheelbase / speed` behind the front.
pub struct RoadRecord {
    pub time: Vec<f64>,
    pub front: Vec<f64>,
    pub rear: Vec<f64>,
}

impl RoadRecord {
    /// `duration` s at `TS` of the front road `front(t)`.
    pub fn new(front: impl Fn(f64) -> f64, wheelbase: f64, speed: f64, duration: f64) -> Self {
        let n = (duration / TS).round() as usize + 1;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * TS).collect();
        let tau = wheelbase / speed;
        Self {
            front: time.iter().map(|&t| front(t)).collect(),
            rear: time.iter().map(|&t| front(t - tau)).collect(),
            time,
        }
    }

    /// The response of `sys` (inputs `[a1, a2]`) to this road.
    pub fn simulate(&self, sys: &StateSpace) -> Result<Record> {
        let mut u = DMatrix::zeros(sys.n_inputs(), self.time.len());
        let (i1, i2) = (sys.input_index(ROAD[0])?, sys.input_index(ROAD[1])?);
        for k in 0..self.time.len() {
            u[(i1, k)] = self.front[k];
            u[(i2, k)] = self.rear[k];
        }
        let response = simulate::lsim(sys, &u, None)?;
        let outputs = (0..sys.n_outputs())
            .map(|i| response.output_at(i).unwrap_or_default())
            .collect();
        Ok(Record {
            time: self.time.clone(),
            names: sys.output_names().to_vec(),
            outputs,
        })
    }
}

/// The paper's bump (Section 3) under both wheels.
pub fn bump(sys: &StateSpace, wheelbase: f64, duration: f64) -> Result<Record> {
    let b = paper_bump(0.0);
    let front = |t: f64| {
        b.event_displacements(&[t]).map_or(0.0, |z| {
            z.first().and_then(|w| w.first()).copied().unwrap_or(0.0)
        })
    };
    RoadRecord::new(front, wheelbase, PAPER_BUMP_SPEED, duration).simulate(sys)
}

/// A random road of `class` at `speed` (profile 0.02-5 cycle/m, 0.01 cycle/m apart, seed
/// `seed`, starting `wheelbase` before the front wheel so that both wheels
/// are on it from `t = 0`).
pub fn random_road(
    class: Iso8608,
    wheelbase: f64,
    speed: f64,
    duration: f64,
    seed: u64,
) -> Result<RoadRecord> {
    let profile = Profile::sinusoids(class, 0.02, 5.0, 0.01, seed)?;
    Ok(RoadRecord::new(
        |t| profile.height(speed * t + wheelbase),
        wheelbase,
        speed,
        duration,
    ))
}
