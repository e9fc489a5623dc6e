//! Gradients of spectral objectives (weighted mean squares of outputs
//! under random excitation) by one factorization and one adjoint solve per
//! frequency and output.

mod kernel;
mod low_rank;

use nalgebra::{Complex, DVector};

use crate::second_order::checked::CheckedModel;
use crate::state_space::names::position;
use crate::{Error, Result, SecondOrderModel};
use kernel::{FlatModel, SparseDerivative, Workspace};
pub use low_rank::{LowRankCounts, LowRankSpectral};

/// One node of a spectral objective: the frequency `omega` (rad/s), its
/// non-negative weight (quadrature weight times input spectrum times any
/// frequency weighting), and the complex combination `inputs` of the model's
/// inputs `[w..., u...]` that excites it (for one road seen by several wheels
/// with delays `tau_i`: `e^{-j omega tau_i}` on each wheel's input, 0 on the
/// others).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralNode {
    /// Frequency, rad/s (non-negative, finite).
    pub omega: f64,
    /// Weight of `|H|^2` at this node (non-negative, finite).
    pub weight: f64,
    /// Input combination, one entry per input `[w..., u...]`.
    pub inputs: DVector<Complex<f64>>,
}

/// The value `J = sum_k weight_k |H_k|^2` of a spectral objective and its
/// exact gradient with respect to the requested parameters, where `H_k` is
/// the response of one output to the input combination of node `k`.
///
/// With `Z = K - w^2 M + j w C`, the output row `r = Cq + j w Cv - w^2 Ca`,
/// the excitation `b = [-(Kw + j w Cw), Fu] c` and the direct term
/// `d = [Dw + j w Dwd, Du] c`, the response is `H = r Z^-1 b + d`. Because
/// `Z` is complex symmetric, the adjoint `psi = Z^-1 r'` reuses the factors
/// of `Z`, and for every parameter
///
/// ```text
/// dH = dr x + psi' (db - dZ x) + dd,   x = Z^-1 b,   dJ = sum_k weight_k 2 Re(conj(H_k) dH_k)
/// ```
///
/// costs products only: one factorization and two solves per node, for any
/// number of parameters (and two more solves per further output of
/// [`spectral_gradients`]).
///
/// # Examples
///
/// See [`spectral_gradient`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralGradient {
    value: f64,
    parameters: Vec<String>,
    gradient: Vec<f64>,
}

impl SpectralGradient {
    /// The objective `J`.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// `dJ/dp` for each requested parameter, in the order asked.
    pub fn gradient(&self) -> &[f64] {
        &self.gradient
    }

    /// The parameters, in the order of [`gradient`](Self::gradient).
    pub fn parameters(&self) -> &[String] {
        &self.parameters
    }
}

/// The spectral objective of the output named `output` over `nodes`, and its
/// gradient with respect to `parameters` (names of
/// [`SecondOrderModel::parameter_names`]), from the model's exact
/// [`derivative`](SecondOrderModel::derivative)s: [`spectral_gradients`]
/// with one output.
///
/// # Errors
///
/// As the model checks of [`SecondOrderModel::physical`];
/// [`Error::UnknownName`] for an unknown output or parameter;
/// [`Error::Shape`] when a node's `inputs` does not have one entry per input;
/// [`Error::InvalidArgument`] for a negative or non-finite frequency or
/// weight, or a frequency at which `Z` is singular (an undamped resonance)
/// or `Z` or a response overflows.
///
/// # Examples
///
/// ```
/// use lumped_model::sensitivity::{SpectralNode, spectral_gradient};
/// use lumped_model::{OutputMap, SecondOrderSystem};
/// use nalgebra::{Complex, DMatrix, DVector};
///
/// // a mass on a spring-damper over a moving base; output: the mass's displacement
/// let one = |v| DMatrix::from_element(1, 1, v);
/// let mut x = OutputMap::zeros(1, 1, 1, 0);
/// x.q[(0, 0)] = 1.0;
/// let sys = SecondOrderSystem::new(one(1.0), one(0.4), one(4.0))?
///     .with_displacement_inputs(["w"], one(-4.0), one(-0.4))?
///     .with_outputs(["x"], x)?;
/// let nodes = vec![SpectralNode { omega: 2.0, weight: 1.0, inputs: DVector::from_element(1, Complex::new(1.0, 0.0)) }];
/// let j = spectral_gradient(&sys, "x", &nodes, &[])?;
/// // |T(2j)|^2 with T = (k + j w c) / (k - w^2 m + j w c) = (4 + 0.8j) / 0.8j
/// assert!((j.value() - (16.0 + 0.64) / 0.64).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn spectral_gradient<S: SecondOrderModel + ?Sized>(
    model: &S,
    output: &str,
    nodes: &[SpectralNode],
    parameters: &[&str],
) -> Result<SpectralGradient> {
    let one = [SpectralOutput {
        name: output,
        weights: None,
    }];
    let mut all = spectral_gradients(model, &one, nodes, parameters)?;
    all.pop().ok_or_else(|| Error::InvalidArgument {
        name: "outputs",
        reason: "no objective was computed".to_owned(),
    })
}

/// One output of [`spectral_gradients`]: its name, and the weights of its
/// `|H_k|^2` at each node, multiplying the node's own `weight` (`None`:
/// the node weights alone), so that outputs with different frequency
/// weightings (a weighted acceleration and an unweighted travel) share the
/// nodes' frequencies and inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralOutput<'a> {
    /// Output name, one of the model's
    /// [`output_names`](SecondOrderModel::output_names).
    pub name: &'a str,
    /// One non-negative weight per node, or `None`.
    pub weights: Option<&'a [f64]>,
}

/// The spectral objectives `J_o = sum_k weight_k w_ok |H_ok|^2` of several
/// outputs over the same `nodes`, and their gradients with respect to
/// `parameters`, in the order of `outputs`: [`SpectralGradient`]'s adjoint
/// formula with one factorization of `Z` per node for every output (each
/// output's adjoint reuses the factors), on buffers allocated once per call.
/// One output costs as much as [`spectral_gradient`]; each further output
/// adds two triangular solves per node, not a factorization.
///
/// # Errors
///
/// As [`spectral_gradient`]; [`Error::Shape`] when an output's `weights`
/// does not have one entry per node; [`Error::InvalidArgument`] for a
/// negative or non-finite output weight, or a product with the node weight
/// or a sum that overflows.
///
/// # Examples
///
/// ```
/// use lumped_model::sensitivity::{SpectralNode, SpectralOutput, spectral_gradients};
/// use lumped_model::{OutputMap, SecondOrderSystem};
/// use nalgebra::{Complex, DMatrix, DVector};
///
/// // a mass on a spring-damper over a moving base: its displacement and its
/// // displacement relative to the base (the travel)
/// let one = |v| DMatrix::from_element(1, 1, v);
/// let mut out = OutputMap::zeros(2, 1, 1, 0);
/// out.q[(0, 0)] = 1.0;
/// out.q[(1, 0)] = 1.0;
/// out.w[(1, 0)] = -1.0;
/// let sys = SecondOrderSystem::new(one(1.0), one(0.4), one(4.0))?
///     .with_displacement_inputs(["w"], one(-4.0), one(-0.4))?
///     .with_outputs(["x", "travel"], out)?;
/// let nodes = vec![SpectralNode { omega: 2.0, weight: 1.0, inputs: DVector::from_element(1, Complex::new(1.0, 0.0)) }];
/// let quarter = [0.25];
/// let both = spectral_gradients(
///     &sys,
///     &[
///         SpectralOutput { name: "x", weights: None },
///         SpectralOutput { name: "travel", weights: Some(&quarter) },
///     ],
///     &nodes,
///     &[],
/// )?;
/// // x: |T|^2 = 16.64 / 0.64; travel: x - w = (T - 1) w = 4 / 0.8j, |.|^2 = 25, weighted by 1/4
/// assert!((both[0].value() - 16.64 / 0.64).abs() < 1e-12);
/// assert!((both[1].value() - 25.0 / 4.0).abs() < 1e-12);
/// # Ok::<(), lumped_model::Error>(())
/// ```
pub fn spectral_gradients<S: SecondOrderModel + ?Sized>(
    model: &S,
    outputs: &[SpectralOutput<'_>],
    nodes: &[SpectralNode],
    parameters: &[&str],
) -> Result<Vec<SpectralGradient>> {
    let checked = CheckedModel::new(model)?;
    let rows = outputs
        .iter()
        .map(|o| position("output", &checked.output_names, o.name))
        .collect::<Result<Vec<_>>>()?;
    for o in outputs {
        check_output_weights(o, nodes)?;
    }
    let derivatives = parameters
        .iter()
        .map(|name| Ok(SparseDerivative::new(&model.derivative(name)?, &rows)))
        .collect::<Result<Vec<_>>>()?;
    let n_inputs = checked.kw.ncols() + checked.fu.ncols();
    let flat = FlatModel::new(&checked, &rows);
    let mut work = Workspace::new(&flat, parameters.len());
    let mut sums = Sums::new(outputs.len(), parameters.len());
    for (k, node) in nodes.iter().enumerate() {
        check_node(k, node, n_inputs)?;
        if !work.node(&flat, &derivatives, node.omega, node.inputs.as_slice()) {
            return Err(singular(k, node.omega));
        }
        sums.add(k, node, outputs, &work.h, &work.dh)?;
    }
    sums.finish(outputs, parameters)
}

/// The running sums `J_o = sum_k weight_k w_ok |H_ok|^2` and their
/// gradients, checked for overflow as they grow and at the end.
struct Sums {
    n_p: usize,
    values: Vec<f64>,
    gradients: Vec<f64>,
}

impl Sums {
    fn new(n_outputs: usize, n_parameters: usize) -> Self {
        Self {
            n_p: n_parameters,
            values: vec![0.0; n_outputs],
            gradients: vec![0.0; n_outputs * n_parameters],
        }
    }

    /// Adds node `k`'s responses `h[o]` and their derivatives
    /// `dh[o * n_p + p]`.
    fn add(
        &mut self,
        k: usize,
        node: &SpectralNode,
        outputs: &[SpectralOutput<'_>],
        h: &[Complex<f64>],
        dh: &[Complex<f64>],
    ) -> Result<()> {
        let n_p = self.n_p;
        for (o, out) in outputs.iter().enumerate() {
            let weight = node.weight * out.weights.map_or(1.0, |w| w[k]);
            if !weight.is_finite() {
                return Err(Error::InvalidArgument {
                    name: "weights",
                    reason: format!(
                        "node {k}, output {}: the weight overflows ({} x {})",
                        out.name,
                        node.weight,
                        out.weights.map_or(1.0, |w| w[k])
                    ),
                });
            }
            let h = h[o];
            self.values[o] += weight * h.norm_sqr();
            for (g, dh) in self.gradients[o * n_p..(o + 1) * n_p]
                .iter_mut()
                .zip(&dh[o * n_p..(o + 1) * n_p])
            {
                *g += weight * 2.0 * (h.conj() * dh).re;
            }
        }
        Ok(())
    }

    fn finish(
        self,
        outputs: &[SpectralOutput<'_>],
        parameters: &[&str],
    ) -> Result<Vec<SpectralGradient>> {
        let n_p = self.n_p;
        for (o, out) in outputs.iter().enumerate() {
            let sums =
                std::iter::once(&self.values[o]).chain(&self.gradients[o * n_p..(o + 1) * n_p]);
            if !sums.into_iter().all(|v| v.is_finite()) {
                return Err(Error::InvalidArgument {
                    name: "weights",
                    reason: format!(
                        "output {}: the weighted sum overflows (weights or response too large)",
                        out.name
                    ),
                });
            }
        }
        Ok(outputs
            .iter()
            .enumerate()
            .map(|(o, _)| SpectralGradient {
                value: self.values[o],
                parameters: parameters.iter().map(|p| (*p).to_owned()).collect(),
                gradient: self.gradients[o * n_p..(o + 1) * n_p].to_vec(),
            })
            .collect())
    }
}

fn check_output_weights(out: &SpectralOutput<'_>, nodes: &[SpectralNode]) -> Result<()> {
    let Some(weights) = out.weights else {
        return Ok(());
    };
    if weights.len() != nodes.len() {
        return Err(Error::Shape {
            what: "output weights",
            expected: format!("{}x1", nodes.len()),
            rows: weights.len(),
            cols: 1,
        });
    }
    match weights.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
        None => Ok(()),
        Some(k) => Err(Error::InvalidArgument {
            name: "weights",
            reason: format!(
                "output {}, node {k}: weight must be finite and non-negative, got {}",
                out.name, weights[k]
            ),
        }),
    }
}

fn check_node(k: usize, node: &SpectralNode, n_inputs: usize) -> Result<()> {
    if !(node.omega.is_finite() && node.omega >= 0.0) {
        return Err(Error::InvalidArgument {
            name: "omega",
            reason: format!(
                "node {k}: frequency must be finite and non-negative, got {}",
                node.omega
            ),
        });
    }
    if !(node.weight.is_finite() && node.weight >= 0.0) {
        return Err(Error::InvalidArgument {
            name: "weight",
            reason: format!(
                "node {k}: weight must be finite and non-negative, got {}",
                node.weight
            ),
        });
    }
    if node.inputs.len() != n_inputs {
        return Err(Error::Shape {
            what: "node inputs",
            expected: format!("{n_inputs}x1"),
            rows: node.inputs.len(),
            cols: 1,
        });
    }
    let finite = node
        .inputs
        .iter()
        .all(|c| c.re.is_finite() && c.im.is_finite());
    finite.then_some(()).ok_or(Error::NonFinite {
        what: "node inputs",
        row: node
            .inputs
            .iter()
            .position(|c| !(c.re.is_finite() && c.im.is_finite()))
            .unwrap_or(0),
        col: 0,
    })
}

fn singular(k: usize, omega: f64) -> Error {
    Error::InvalidArgument {
        name: "omega",
        reason: format!(
            "node {k}, {omega:e} rad/s: K - w^2 M + j w C is singular (an undamped mode) \
             or overflows, or the response overflows"
        ),
    }
}
