//! What each element kind means, in one place: the arguments it takes, how
//! it is connected, the roles of its coefficients, its force and deflection
//! for outputs, and its contribution to `M`, `C`, `K`, `Kw`, `Cw`, `Fu`.
//!
//! The checker, the structural checks and the assembler ask the element;
//! none of them matches on the kind. Adding a kind touches this file, the
//! grammar (`parse`) and the language reference only.

use crate::linear::{Affine, Linear, Signal};
use crate::matrices::{Block, Matrices};
use crate::parse;
use crate::symbolic::{Overflow, Poly, Rational};

/// A checked element kind with its coefficients (a force element: the index of its input).
#[derive(Debug, Clone)]
pub enum ElementKind {
    Spring(Poly),
    Damper(Poly),
    SpringDamper(Poly, Poly),
    Force(usize),
    PointMass(Poly),
    /// Force `b (a'' - b'')` between its ports: inertance `b` [kg].
    Inerter(Poly),
    /// A unilateral stop beyond the clearances `-lower <= d <= upper`: force
    /// `max(0, k p + c p')` on the penetration `p`; nothing in the free
    /// regime's matrices, listed for the runtime (`SecondOrderModel::end_stops`).
    EndStop {
        k: Poly,
        c: Poly,
        lower: Poly,
        upper: Poly,
    },
}

/// One argument an element kind takes, as the checker lowers it.
#[derive(Debug, Clone, Copy)]
pub enum Arg {
    /// A coefficient that must be positive, named by its physical quantity.
    Coefficient(&'static str),
    /// A force input, `u` or `u[i]`.
    ForceInput,
}

/// A lowered argument, in the order of [`Spec::args`].
pub enum ArgValue {
    Coefficient(Poly),
    ForceInput(usize),
}

/// How an element is placed.
#[derive(Debug, Clone, Copy)]
pub enum Placement {
    /// `between a, b` or `on a` (against the ground).
    Ports,
    /// `at p`; the message says how to write it when another connection is used.
    Point { hint: &'static str },
}

/// What the checker needs to know of a kind before it has a checked element.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    pub args: &'static [Arg],
    pub placement: Placement,
    /// `Some(reason)` when its ports may hold coordinates only, not inputs.
    pub coordinates_only: Option<&'static str>,
}

impl parse::ElementKeyword {
    /// The arguments and connection this kind takes.
    pub fn spec(self) -> Spec {
        use parse::ElementKeyword as K;
        let ports = |args| Spec {
            args,
            placement: Placement::Ports,
            coordinates_only: None,
        };
        match self {
            K::Spring => ports(&[Arg::Coefficient("stiffness")]),
            K::Damper => ports(&[Arg::Coefficient("damping")]),
            K::SpringDamper => ports(&[Arg::Coefficient("stiffness"), Arg::Coefficient("damping")]),
            K::Force => ports(&[Arg::ForceInput]),
            K::Mass => Spec {
                args: &[Arg::Coefficient("mass")],
                placement: Placement::Point {
                    hint: "a point mass is placed `at` a port: `mass(m) at y + l*theta;`",
                },
                coordinates_only: Some("a point mass sits on coordinates only, not on inputs"),
            },
            K::Inerter => Spec {
                coordinates_only: Some(
                    "an inerter on a displacement input would need its acceleration `w''`, \
                     which is not an input of the model; connect it between coordinates or `on` one",
                ),
                ..ports(&[Arg::Coefficient("inertance")])
            },
            K::EndStop => ports(&[
                Arg::Coefficient("stiffness"),
                Arg::Coefficient("damping"),
                Arg::Coefficient("clearance"),
            ]),
            K::EndStopAsymmetric => ports(&[
                Arg::Coefficient("stiffness"),
                Arg::Coefficient("damping"),
                Arg::Coefficient("lower clearance"),
                Arg::Coefficient("upper clearance"),
            ]),
        }
    }
}

impl ElementKind {
    /// The checked kind from its lowered arguments.
    ///
    /// # Panics
    ///
    /// When `args` do not follow `kind.spec().args`: the checker lowers them from that list.
    pub fn build(kind: parse::ElementKeyword, args: Vec<ArgValue>) -> ElementKind {
        use ArgValue::{Coefficient as C, ForceInput as U};
        use parse::ElementKeyword as K;
        match (kind, args.as_slice()) {
            (K::Spring, [C(k)]) => ElementKind::Spring(k.clone()),
            (K::Damper, [C(c)]) => ElementKind::Damper(c.clone()),
            (K::SpringDamper, [C(k), C(c)]) => ElementKind::SpringDamper(k.clone(), c.clone()),
            (K::Force, [U(u)]) => ElementKind::Force(*u),
            (K::Mass, [C(m)]) => ElementKind::PointMass(m.clone()),
            (K::Inerter, [C(b)]) => ElementKind::Inerter(b.clone()),
            (K::EndStop, [C(k), C(c), C(gap)]) => ElementKind::EndStop {
                k: k.clone(),
                c: c.clone(),
                lower: gap.clone(),
                upper: gap.clone(),
            },
            (K::EndStopAsymmetric, [C(k), C(c), C(lower), C(upper)]) => ElementKind::EndStop {
                k: k.clone(),
                c: c.clone(),
                lower: lower.clone(),
                upper: upper.clone(),
            },
            _ => unreachable!("element arguments are lowered from the kind's spec"),
        }
    }

    /// The coefficients that must be positive (the parameters' `Positive` role).
    pub fn coefficients(&self) -> Vec<&Poly> {
        match self {
            ElementKind::Spring(p)
            | ElementKind::Damper(p)
            | ElementKind::PointMass(p)
            | ElementKind::Inerter(p) => vec![p],
            ElementKind::SpringDamper(k, c) => vec![k, c],
            ElementKind::Force(_) => Vec::new(),
            ElementKind::EndStop { k, c, lower, upper } => vec![k, c, lower, upper],
        }
    }

    /// The force input it applies.
    pub fn force_input(&self) -> Option<usize> {
        match self {
            ElementKind::Force(u) => Some(*u),
            _ => None,
        }
    }

    /// Whether it couples the coordinates of its ports (a point mass only adds inertia).
    pub fn connects(&self) -> bool {
        !matches!(self, ElementKind::PointMass(_))
    }

    /// Whether it adds inertia to the coordinates of its ports.
    pub fn gives_inertia(&self) -> bool {
        matches!(self, ElementKind::PointMass(_) | ElementKind::Inerter(_))
    }

    /// The deflection `d` of an element with ports `d` as `deflection(label)`
    /// gives it; `None` for a point mass, which has one port.
    pub fn deflection(&self, d: &Affine) -> Option<Affine> {
        (!matches!(self, ElementKind::PointMass(_))).then(|| d.clone())
    }

    /// The force it transmits at deflection `d`, as `force(label)` gives it;
    /// `None` for a point mass, which has no force of its own, and for an
    /// end-stop, whose force is not linear.
    pub fn force(&self, d: &Affine) -> Result<Option<Affine>, Overflow> {
        Ok(match self {
            ElementKind::Spring(k) => Some(d.scale(k)?),
            ElementKind::Damper(c) => Some(rate(d).scale(c)?),
            ElementKind::SpringDamper(k, c) => Some(d.scale(k)?.add(&rate(d).scale(c)?)?),
            ElementKind::Inerter(b) => Some(rate(&rate(d)).scale(b)?),
            ElementKind::Force(u) => {
                let mut s = Linear::new();
                s.insert(Signal::U(*u), Poly::constant(Rational::ONE));
                Some(Affine::from_linear(s))
            }
            ElementKind::PointMass(_) | ElementKind::EndStop { .. } => None,
        })
    }

    /// Adds its contribution at deflection (or port) `d = g'q + h'w`:
    /// `k g g'` to `K` and `k g h'` to `Kw`, dampers likewise to `C`, `Cw`,
    /// point masses and inerters `m g g'` to `M`, a force `g` to its column of `Fu`.
    pub fn contribute(&self, d: &Linear, mx: &mut Matrices) -> Result<(), Overflow> {
        match self {
            ElementKind::Spring(k) => mx.add_outer(Block::Stiffness, k, d),
            ElementKind::Damper(c) => mx.add_outer(Block::Damping, c, d),
            ElementKind::SpringDamper(k, c) => {
                mx.add_outer(Block::Stiffness, k, d)?;
                mx.add_outer(Block::Damping, c, d)
            }
            ElementKind::PointMass(m) | ElementKind::Inerter(m) => mx.add_outer(Block::Mass, m, d),
            ElementKind::Force(u) => mx.add_force(*u, d),
            // open in the free regime: the runtime adds it in contact
            ElementKind::EndStop { .. } => Ok(()),
        }
    }
}

/// The rate of a deflection: each signal by its rate (`q -> q'`, `q' -> q''`, `w -> w'`).
///
/// # Panics
///
/// On a signal without a rate in the model (`q''`, `w'`, `u`): deflections
/// hold `q` and `w`, and only coordinate-only ports are differentiated twice.
fn rate(d: &Affine) -> Affine {
    let signals = d
        .signals
        .iter()
        .map(|(s, p)| {
            let ds = match s {
                Signal::Q(i) => Signal::V(*i),
                Signal::V(i) => Signal::A(*i),
                Signal::W(i) => Signal::Wd(*i),
                other => unreachable!("rate of {other:?}: deflections hold coordinates and inputs"),
            };
            (ds, p.clone())
        })
        .collect();
    Affine::from_linear(signals)
}
