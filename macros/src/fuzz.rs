//! A fuzz test of the whole pipeline on random declarations, valid and
//! invalid: it never panics, it accepts exactly the valid ones, and for
//! those the assembled `M`, `C`, `K` evaluated at the defaults are symmetric,
//! `M` positive definite, and equal to what a tiny independent assembler
//! builds in `f64` from the same random element list; and the exact
//! derivative of every entry by every parameter matches the central
//! difference of the entry evaluated. Ports carry lever arms that multiply
//! or divide (`0.5 / l1 * x0`), so entries are Laurent polynomials.

use std::collections::BTreeMap;
use std::fmt::Write;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use crate::matrices::Sparse;
use crate::model::{Model, default_of};
use crate::symbolic::Symbol;
use crate::{assemble, check, differentiate, parse, pipeline};

/// Literal coefficients of port terms: exact in both `f64` and the compiler's rationals.
const LITERALS: [f64; 5] = [1.0, -1.0, 2.0, 0.5, -0.25];

/// Defaults of coefficients, including the ones a coefficient must not have.
const COEFFICIENTS: [f64; 9] = [0.0, -1.5, 1e-3, 0.5, 1.0, 2.0, 7.25, 1e6, 1e12];

/// Defaults of lever arms. Bounded, so that `M` stays positive definite in
/// `f64` too: with a lever of `1e6` an inerter's rank-one term swamps the
/// masses beyond the 16 digits of a Cholesky factorization.
const LEVERS: [f64; 8] = [0.0, -1.5, 1e-3, 0.5, 1.0, 2.0, 7.25, -40.0];

/// The mass of every coordinate (the declaration's `mq`).
const MQ: f64 = 1e6;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Sig {
    Q(usize),
    W(usize),
}

/// `literal * lever * signal` (or `literal / lever * signal`), `lever` an
/// index into the lever parameters.
#[derive(Debug, Clone)]
struct Term {
    sig: Sig,
    literal: usize,
    lever: Option<usize>,
    /// The lever divides; only for a lever whose default is not zero.
    divides: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Spring,
    Damper,
    SpringDamper,
    PointMass,
    Inerter,
}

/// A coefficient: one coefficient parameter, or the sum of two.
type Coef = (usize, Option<usize>);

#[derive(Debug, Clone)]
struct El {
    kind: Kind,
    coefs: (Coef, Coef),
    first: Vec<Term>,
    /// `None`: `on first` (or `at first` for a point mass).
    second: Option<Vec<Term>>,
}

/// A deliberate mistake, each of which makes the declaration invalid.
#[derive(Debug, Clone, Copy)]
enum Mistake {
    UnknownName,
    DuplicateName,
    NonlinearTerm,
    IdenticalPorts,
    EmptyElements,
    CancellingPort,
}

#[derive(Debug, Clone)]
struct Case {
    n: usize,
    n_w: usize,
    /// Defaults of the coefficient parameters `p0..`, then of the lever arms `l0..`.
    coef_defaults: Vec<f64>,
    lever_defaults: Vec<f64>,
    elements: Vec<El>,
    mistake: Option<Mistake>,
}

fn terms(n: usize, n_w: usize, n_l: usize) -> impl Strategy<Value = Vec<Term>> {
    // coordinates four times as often as inputs: most elements then connect coordinates
    let sig = (0..4 * n + n_w).prop_map(move |i| {
        if i < 4 * n {
            Sig::Q(i % n)
        } else {
            Sig::W(i - 4 * n)
        }
    });
    let lever = if n_l == 0 {
        Just(None).boxed()
    } else {
        proptest::option::of(0..n_l).boxed()
    };
    proptest::collection::vec(
        (sig, 0..LITERALS.len(), lever, proptest::bool::weighted(0.3)).prop_map(
            |(sig, literal, lever, divides)| Term {
                sig,
                literal,
                lever,
                divides,
            },
        ),
        1..=2,
    )
}

fn element(n: usize, n_w: usize, n_p: usize, n_l: usize) -> impl Strategy<Value = El> {
    let kind = prop_oneof![
        3 => Just(Kind::Spring),
        2 => Just(Kind::Damper),
        2 => Just(Kind::SpringDamper),
        1 => Just(Kind::PointMass),
        1 => Just(Kind::Inerter),
    ];
    let coef = || (0..n_p, proptest::option::weighted(0.2, 0..n_p));
    (
        kind,
        coef(),
        coef(),
        terms(n, n_w, n_l),
        proptest::option::weighted(0.7, terms(n, n_w, n_l)),
    )
        .prop_map(|(kind, a, b, first, second)| El {
            kind,
            coefs: (a, b),
            second: if kind == Kind::PointMass {
                None
            } else {
                second
            },
            first,
        })
}

fn case() -> impl Strategy<Value = Case> {
    (1..=4usize, 0..=1usize, 1..=4usize, 0..=3usize).prop_flat_map(|(n, n_w, n_p, n_l)| {
        // mostly positive coefficient defaults, so that valid cases are common
        let coef_default = prop_oneof![
            6 => proptest::sample::select(vec![0.5, 1.0, 2.0, 7.25, 1e6]),
            1 => proptest::sample::select(COEFFICIENTS.to_vec()),
        ];
        let mistake = proptest::option::weighted(
            0.25,
            proptest::sample::select(vec![
                Mistake::UnknownName,
                Mistake::DuplicateName,
                Mistake::NonlinearTerm,
                Mistake::IdenticalPorts,
                Mistake::EmptyElements,
                Mistake::CancellingPort,
            ]),
        );
        (
            proptest::collection::vec(coef_default, n_p),
            proptest::collection::vec(proptest::sample::select(LEVERS.to_vec()), n_l),
            proptest::collection::vec(element(n, n_w, n_p, n_l), 1..=10),
            mistake,
        )
            .prop_map(
                move |(coef_defaults, lever_defaults, mut elements, mistake)| {
                    // a lever divides only where its default is not zero
                    for e in &mut elements {
                        for t in e.first.iter_mut().chain(e.second.iter_mut().flatten()) {
                            t.divides &= t.lever.is_some_and(|l| lever_defaults[l] != 0.0);
                        }
                    }
                    Case {
                        n,
                        n_w,
                        coef_defaults,
                        lever_defaults,
                        elements,
                        mistake,
                    }
                },
            )
    })
}

fn sig_name(s: Sig) -> String {
    match s {
        Sig::Q(i) => format!("x{i}"),
        Sig::W(j) => format!("w{j}"),
    }
}

fn port_text(terms: &[Term]) -> String {
    let parts: Vec<String> = terms
        .iter()
        .map(|t| {
            let op = if t.divides { "/" } else { "*" };
            let lever = t.lever.map(|l| format!(" {op} l{l}")).unwrap_or_default();
            format!("{:?}{lever} * {}", LITERALS[t.literal], sig_name(t.sig))
        })
        .collect();
    parts.join(" + ")
}

fn coef_text((a, b): Coef) -> String {
    match b {
        Some(b) => format!("p{a} + p{b}"),
        None => format!("p{a}"),
    }
}

impl Case {
    /// The declaration as source text.
    fn source(&self) -> String {
        let mut params: Vec<String> = self
            .coef_defaults
            .iter()
            .enumerate()
            .map(|(i, v)| format!("p{i}: {v:?}"))
            .chain(
                self.lever_defaults
                    .iter()
                    .enumerate()
                    .map(|(i, v)| format!("l{i}: {v:?}")),
            )
            .collect();
        // every coordinate gets a mass of its own: `M` is positive definite when valid
        params.push(format!("mq: {MQ:?}"));
        if matches!(self.mistake, Some(Mistake::DuplicateName)) {
            params.push("p0: 1.0".into());
        }
        let dofs: Vec<String> = (0..self.n).map(|i| format!("x{i}: mass(mq)")).collect();
        let inputs: Vec<String> = (0..self.n_w)
            .map(|j| format!("w{j}: displacement"))
            .collect();
        let mut elements = String::new();
        for e in &self.elements {
            let kw = match e.kind {
                Kind::Spring => "spring",
                Kind::Damper => "damper",
                Kind::SpringDamper => "spring_damper",
                Kind::PointMass => "mass",
                Kind::Inerter => "inerter",
            };
            let args = match e.kind {
                Kind::SpringDamper => format!("{}, {}", coef_text(e.coefs.0), coef_text(e.coefs.1)),
                _ => coef_text(e.coefs.0),
            };
            let first = port_text(&e.first);
            let connection = match (&e.second, e.kind) {
                (_, Kind::PointMass) => format!("at {first}"),
                (Some(second), _) => format!("between {first}, {}", port_text(second)),
                (None, _) => format!("on {first}"),
            };
            writeln!(elements, "{kw}({args}) {connection};").expect("a String accepts writes");
        }
        let extra = match self.mistake {
            Some(Mistake::UnknownName) => "spring(zz) on x0;".to_string(),
            Some(Mistake::NonlinearTerm) => format!("spring(p0) on x0 * x{};", self.n - 1),
            Some(Mistake::IdenticalPorts) => "damper(p0) between x0, x0;".to_string(),
            Some(Mistake::CancellingPort) => "spring(p0) between x0 - x0, x0;".to_string(),
            _ => String::new(),
        };
        if matches!(self.mistake, Some(Mistake::EmptyElements)) {
            elements.clear();
        }
        elements.push_str(&extra);
        format!(
            "struct Fuzz {{ params {{ {} }} dofs {{ {} }} inputs {{ {} }} elements {{ {elements} }} }}",
            params.join(", "),
            dofs.join(", "),
            inputs.join(", "),
        )
    }

    fn coef_value(&self, (a, b): Coef) -> f64 {
        self.coef_defaults[a] + b.map_or(0.0, |b| self.coef_defaults[b])
    }

    /// A port symbolically: `(signal, lever, divides) -> sum of literals`, zero sums dropped.
    fn symbolic(terms: &[Term], sign: f64, into: &mut BTreeMap<(Sig, Option<usize>, bool), f64>) {
        for t in terms {
            *into.entry((t.sig, t.lever, t.divides)).or_default() += sign * LITERALS[t.literal];
        }
        into.retain(|_, v| *v != 0.0);
    }

    /// Whether the compiler must accept the declaration, decided from the
    /// element list the way the language reference states the rules.
    fn valid(&self) -> bool {
        if self.mistake.is_some() {
            return false;
        }
        let mut connected = vec![false; self.n];
        let mut used_w = vec![false; self.n_w];
        for e in &self.elements {
            let coefs = match e.kind {
                Kind::SpringDamper => vec![e.coefs.0, e.coefs.1],
                _ => vec![e.coefs.0],
            };
            if coefs.iter().any(|c| self.coef_value(*c) <= 0.0) {
                return false;
            }
            let mut ports = vec![&e.first];
            ports.extend(&e.second);
            let mut d = BTreeMap::new();
            for (port, sign) in ports.iter().zip([1.0, -1.0]) {
                let mut own = BTreeMap::new();
                Self::symbolic(port, 1.0, &mut own);
                let has_input = own.keys().any(|(s, _, _)| matches!(s, Sig::W(_)));
                let coordinates_only = matches!(e.kind, Kind::PointMass | Kind::Inerter);
                if own.is_empty() || (coordinates_only && has_input) {
                    return false;
                }
                Self::symbolic(port, sign, &mut d);
            }
            if !d.keys().any(|(s, _, _)| matches!(s, Sig::Q(_))) {
                return false;
            }
            for (s, _, _) in d.keys() {
                match *s {
                    Sig::Q(i) if e.kind != Kind::PointMass => connected[i] = true,
                    Sig::W(j) => used_w[j] = true,
                    Sig::Q(_) => {}
                }
            }
        }
        connected.iter().all(|c| *c) && used_w.iter().all(|u| *u)
    }

    /// `M`, `C`, `K` built directly in `f64` from the element list.
    fn oracle(&self) -> [Vec<Vec<f64>>; 3] {
        let n = self.n;
        let mut m = vec![vec![0.0; n]; n];
        let (mut c, mut k) = (m.clone(), m.clone());
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = MQ;
        }
        for e in &self.elements {
            let mut g = vec![0.0; n];
            let mut ports = vec![(&e.first, 1.0)];
            ports.extend(e.second.iter().map(|p| (p, -1.0)));
            for (port, sign) in ports {
                for t in port {
                    if let Sig::Q(i) = t.sig {
                        let lever = t.lever.map_or(1.0, |l| self.lever_defaults[l]);
                        let lever = if t.divides { 1.0 / lever } else { lever };
                        g[i] += sign * LITERALS[t.literal] * lever;
                    }
                }
            }
            let add = |target: &mut Vec<Vec<f64>>, coef: f64| {
                for i in 0..n {
                    for j in 0..n {
                        target[i][j] += coef * g[i] * g[j];
                    }
                }
            };
            let (a, b) = (self.coef_value(e.coefs.0), self.coef_value(e.coefs.1));
            match e.kind {
                Kind::Spring => add(&mut k, a),
                Kind::Damper => add(&mut c, a),
                Kind::SpringDamper => {
                    add(&mut k, a);
                    add(&mut c, b);
                }
                Kind::PointMass | Kind::Inerter => add(&mut m, a),
            }
        }
        [m, c, k]
    }
}

fn evaluate(model: &Model, s: &Sparse) -> Vec<Vec<f64>> {
    let mut out = vec![vec![0.0; s.cols]; s.rows];
    for (&(i, j), p) in &s.entries {
        out[i][j] = p.eval(|sym| default_of(&model.params, sym));
    }
    out
}

/// Whether `a` is positive definite, by a Cholesky factorization.
fn positive_definite(a: &[Vec<f64>]) -> bool {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = a[i][i] - s;
                if d <= 0.0 || !d.is_finite() {
                    return false;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    true
}

fn close(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    let scale = a
        .iter()
        .chain(b)
        .flatten()
        .fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| (x - y).abs() <= 1e-12 * scale)
}

fn run(case: &Case) -> Result<(), TestCaseError> {
    let source = case.source();
    let tokens: proc_macro2::TokenStream = source
        .parse()
        .map_err(|e| TestCaseError::fail(format!("{e}: {source}")))?;
    let expected = case.valid();
    let compiled = pipeline::compile(tokens.clone());
    prop_assert_eq!(
        compiled.is_ok(),
        expected,
        "{}\n{:?}",
        source,
        compiled.err().map(|e| e.0.to_string())
    );
    if !expected {
        return Ok(());
    }
    let decl: parse::ModelDecl =
        syn::parse2(tokens).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let model = check::check(&decl).map_err(|e| TestCaseError::fail(e.errors.to_string()))?;
    let mx = assemble::assemble(&model).map_err(|e| TestCaseError::fail(e.to_string()))?;
    for s in [&mx.m, &mx.c, &mx.k] {
        for (&(i, j), p) in &s.entries {
            // symmetric exactly, as polynomials
            prop_assert_eq!(s.get(j, i), Some(p), "{}", source);
        }
    }
    let [m, c, k] = [&mx.m, &mx.c, &mx.k].map(|s| evaluate(&model, s));
    let [om, oc, ok] = case.oracle();
    prop_assert!(
        positive_definite(&m),
        "M not positive definite: {:?}\n{}",
        m,
        source
    );
    prop_assert!(close(&m, &om), "M {:?} != {:?}\n{}", m, om, source);
    prop_assert!(close(&c, &oc), "C {:?} != {:?}\n{}", c, oc, source);
    prop_assert!(close(&k, &ok), "K {:?} != {:?}\n{}", k, ok, source);
    derivatives_match_central_differences(&model, &mx, &source)
}

/// For every parameter and every entry of every block, the exact
/// derivative against `(f(p + h) - f(p - h)) / 2h`, `h = 1e-6 |p|` (`1e-6`
/// at zero), to 1e-6 relative (plus the rounding of the difference itself,
/// `1e-14 |f| / h`); the partials have no entry where the block has none.
/// Levers that divide make entries rational: the small relative step keeps
/// the truncation error `O(h^2)` far below the tolerance.
fn derivatives_match_central_differences(
    model: &Model,
    mx: &crate::matrices::Matrices,
    source: &str,
) -> Result<(), TestCaseError> {
    let partials =
        differentiate::differentiate(model, mx).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(partials.len(), model.parameter_symbols().len());
    let at = |s: Symbol| default_of(&model.params, s);
    for partial in &partials {
        let p = partial.symbol;
        let x = at(p);
        let h = if x == 0.0 { 1e-6 } else { 1e-6 * x.abs() };
        let moved = |by: f64| move |s: Symbol| if s == p { x + by } else { at(s) };
        for (block, d_block) in mx.blocks().iter().zip(&partial.blocks) {
            for key in d_block.entries.keys() {
                prop_assert!(block.entries.contains_key(key), "{:?}\n{}", key, source);
            }
            for (&(i, j), f) in &block.entries {
                let exact = d_block.get(i, j).map_or(0.0, |d| d.eval(at));
                let central = (f.eval(moved(h)) - f.eval(moved(-h))) / (2.0 * h);
                let scale = d_block.get(i, j).map_or(0.0, |d| d.magnitude(at));
                let tol = 1e-6 * scale + 1e-14 * f.magnitude(at) / h;
                prop_assert!(
                    (exact - central).abs() <= tol,
                    "d/d{} at ({}, {}): {} vs central difference {}\n{}",
                    model.symbol_name(p),
                    i,
                    j,
                    exact,
                    central,
                    source
                );
            }
        }
    }
    Ok(())
}

#[test]
fn random_declarations_compile_exactly_when_valid_and_assemble_like_the_oracle() {
    const CASES: u32 = 256;
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let valid = std::cell::Cell::new(0usize);
    let dividing = std::cell::Cell::new(0usize);
    let result = runner.run(&case(), |case| {
        let divides = case
            .elements
            .iter()
            .flat_map(|e| e.first.iter().chain(e.second.iter().flatten()))
            .any(|t| t.divides);
        valid.set(valid.get() + usize::from(case.valid()));
        dividing.set(dividing.get() + usize::from(case.valid() && divides));
        run(&case)
    });
    let (valid, dividing) = (valid.get(), dividing.get());
    if let Err(e) = result {
        panic!("{e}");
    }
    // both kinds occur in numbers, and divisors among the valid ones
    println!("{valid} of {CASES} random declarations valid, {dividing} of them with a divisor");
    assert!(valid >= 64, "only {valid} valid cases");
    assert!(dividing >= 16, "only {dividing} valid cases with a divisor");
}
