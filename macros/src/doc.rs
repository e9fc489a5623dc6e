//! Rendering of the symbolic matrices and the equations of motion, in plain
//! text (for rustdoc and `equations()`) and in LaTeX (`equations_latex()`).

use std::fmt::{self, Write};

use crate::differentiate::Partial;
use crate::matrices::{Matrices, Sparse};
use crate::model::{Model, Var};
use crate::symbolic::{Poly, Rational, Symbol};

/// Writing into a `String` cannot fail; the renderers below write with `?`
/// and the entry points state it once.
const INFALLIBLE: &str = "formatting into a String cannot fail";

/// Models up to this many coordinates get dense matrices in their docs.
const DENSE_DOC_LIMIT: usize = 12;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Style {
    Text,
    Latex,
}

/// `x`, member 3 -> `\mathit{x}_{3}`.
fn latex_name(base: &str, index: Option<usize>) -> String {
    let base = format!("\\mathit{{{}}}", base.replace('_', "\\_"));
    match index {
        Some(i) => format!("{base}_{{{i}}}"),
        None => base,
    }
}

fn symbol(model: &Model, s: Symbol, style: Style) -> String {
    match style {
        Style::Text => model.symbol_name(s),
        Style::Latex => latex_name(&model.param(s).name.to_string(), s.index),
    }
}

/// One term without its sign: `2*k*l1^2/3`.
fn term(model: &Model, mono: &[(Symbol, i32)], c: Rational, style: Style) -> String {
    let c = c.abs();
    let power = |s: Symbol, p: i32| {
        let name = symbol(model, s, style);
        match (p.unsigned_abs(), style) {
            (1, _) => name,
            (q, Style::Text) => format!("{name}^{q}"),
            (q, Style::Latex) => format!("{name}^{{{q}}}"),
        }
    };
    let up: Vec<String> = mono
        .iter()
        .filter(|(_, p)| *p > 0)
        .map(|(s, p)| power(*s, *p))
        .collect();
    let down: Vec<String> = mono
        .iter()
        .filter(|(_, p)| *p < 0)
        .map(|(s, p)| power(*s, *p))
        .collect();
    let mut num = Vec::new();
    if c.num() != 1 || up.is_empty() {
        num.push(c.num().to_string());
    }
    num.extend(up);
    let mut den = Vec::new();
    if c.den() != 1 {
        den.push(c.den().to_string());
    }
    den.extend(down);
    match style {
        Style::Text => {
            let mut out = num.join("*");
            for d in den {
                out.push('/');
                out.push_str(&d);
            }
            out
        }
        Style::Latex if den.is_empty() => num.join(" "),
        Style::Latex => format!("\\frac{{{}}}{{{}}}", num.join(" "), den.join(" ")),
    }
}

/// A polynomial with its sign: `ks + kus`, `-ks`.
fn poly(model: &Model, p: &Poly, style: Style) -> String {
    let mut out = String::new();
    for (i, (mono, c)) in p.terms().enumerate() {
        let t = term(model, mono, c, style);
        let sign = match (i, c.is_negative()) {
            (0, false) => "",
            (0, true) => "-",
            (_, false) => " + ",
            (_, true) => " - ",
        };
        out.push_str(sign);
        out.push_str(&t);
    }
    if out.is_empty() { "0".into() } else { out }
}

/// A polynomial in plain text, as `validate()` names a coefficient: `m1 - m2`.
pub fn poly_text(model: &Model, p: &Poly) -> String {
    poly(model, p, Style::Text)
}

/// `coef*var` appended to a sum, merging the sign of a single-term coefficient.
fn push_product(out: &mut String, model: &Model, coef: &Poly, var: &str, style: Style) {
    let single = coef.as_term();
    let negative = single.is_some_and(|(_, c)| c.is_negative());
    let magnitude = if negative {
        poly(model, &coef.neg(), style)
    } else {
        poly(model, coef, style)
    };
    let factor = match (single.is_some(), magnitude.as_str()) {
        (true, "1") => String::new(),
        (true, _) => magnitude,
        (false, _) => format!("({magnitude})"),
    };
    let joiner = match (style, factor.is_empty()) {
        (_, true) => "",
        (Style::Text, false) => "*",
        (Style::Latex, false) => "\\,",
    };
    let sign = match (out.is_empty(), negative) {
        (true, false) => "",
        (true, true) => "-",
        (false, false) => " + ",
        (false, true) => " - ",
    };
    for piece in [sign, &factor, joiner, var] {
        out.push_str(piece);
    }
}

fn var(v: &Var, dots: usize, style: Style) -> String {
    match style {
        Style::Text => format!("{}{}", v.name, "'".repeat(dots)),
        Style::Latex => {
            let n = latex_name(&v.base, v.family.map(|(_, member)| member));
            match dots {
                0 => n,
                1 => format!("\\dot{{{n}}}"),
                _ => format!("\\ddot{{{n}}}"),
            }
        }
    }
}

/// One block of a row of the equations: a matrix, the names of its columns,
/// the derivative order of the variable and whether the block is negated.
struct Block<'a> {
    m: &'a Sparse,
    vars: &'a [Var],
    dots: usize,
    negate: bool,
}

fn row_terms(out: &mut String, model: &Model, row: usize, b: Block<'_>, style: Style) {
    let Block {
        m,
        vars,
        dots,
        negate,
    } = b;
    for ((_, j), p) in m.entries.range((row, 0)..(row + 1, 0)) {
        let p = if negate { p.neg() } else { p.clone() };
        // a matrix has one column per variable of its block
        push_product(out, model, &p, &var(&vars[*j], dots, style), style);
    }
}

fn names(vars: &[crate::model::Var]) -> Vec<String> {
    vars.iter().map(|v| v.name.clone()).collect()
}

fn equation_rows(model: &Model, mx: &Matrices, style: Style) -> Vec<String> {
    let (q, w, u) = (&model.coords, &model.disp_inputs, &model.force_inputs);
    (0..model.n())
        .map(|i| {
            let mut lhs = String::new();
            let block = |m, vars, dots, negate| Block {
                m,
                vars,
                dots,
                negate,
            };
            row_terms(&mut lhs, model, i, block(&mx.m, q, 2, false), style);
            row_terms(&mut lhs, model, i, block(&mx.c, q, 1, false), style);
            row_terms(&mut lhs, model, i, block(&mx.k, q, 0, false), style);
            let mut rhs = String::new();
            row_terms(&mut rhs, model, i, block(&mx.kw, w, 0, true), style);
            row_terms(&mut rhs, model, i, block(&mx.cw, w, 1, true), style);
            row_terms(&mut rhs, model, i, block(&mx.fu, u, 0, false), style);
            if rhs.is_empty() {
                rhs.push('0');
            }
            match style {
                Style::Text => format!("{lhs} = {rhs}"),
                Style::Latex => format!("{lhs} &= {rhs}"),
            }
        })
        .collect()
}

/// The equations of motion, one line per coordinate.
pub fn equations_text(model: &Model, mx: &Matrices) -> String {
    equation_rows(model, mx, Style::Text).join("\n")
}

/// The equations of motion as a LaTeX `aligned` environment.
pub fn equations_latex(model: &Model, mx: &Matrices) -> String {
    let rows = equation_rows(model, mx, Style::Latex);
    format!(
        "\\begin{{aligned}}\n{}\n\\end{{aligned}}",
        rows.join(" \\\\\n")
    )
}

fn dense(model: &Model, m: &Sparse) -> String {
    let cells: Vec<Vec<String>> = (0..m.rows)
        .map(|r| {
            (0..m.cols)
                .map(|c| {
                    m.get(r, c)
                        .map_or("0".into(), |p| poly(model, p, Style::Text))
                })
                .collect()
        })
        .collect();
    let widths: Vec<usize> = (0..m.cols)
        .map(|c| {
            cells
                .iter()
                .filter_map(|row| row.get(c).map(String::len))
                .fold(1, usize::max)
        })
        .collect();
    let mut out = String::new();
    for row in &cells {
        let padded: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(s, w)| format!("{s:<w$}"))
            .collect();
        out.push_str(&format!("    [ {} ]\n", padded.join("  ")));
    }
    out
}

fn sparse(model: &Model, m: &Sparse, rows: &[String], cols: &[String]) -> String {
    let mut out = String::new();
    for ((r, c), p) in &m.entries {
        // entries index the matrix's rows and columns, named one each
        let (rn, cn) = (&rows[*r], &cols[*c]);
        out.push_str(&format!(
            "    ({rn}, {cn}): {}\n",
            poly(model, p, Style::Text)
        ));
    }
    if out.is_empty() {
        out.push_str("    (all zero)\n");
    }
    out
}

/// The rustdoc section of a model: order of coordinates and inputs, symbolic
/// matrices (dense for small models, nonzero entries otherwise), the
/// equations and, for small models, the partial derivatives.
pub fn rustdoc(model: &Model, mx: &Matrices, partials: &[Partial]) -> String {
    let mut out = String::new();
    write_rustdoc(&mut out, model, mx).expect(INFALLIBLE);
    write_partials(&mut out, model, partials).expect(INFALLIBLE);
    out
}

/// Labels of the blocks of [`Matrices::blocks`], in that order: the
/// equations' matrices, then `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u`.
const BLOCK_LABELS: [&str; 12] = [
    "M", "C", "K", "Kw", "Cw", "Fu", "Cq", "Cv", "Ca", "Dw", "Dwd", "Du",
];

/// One line per parameter and block it changes, `dK/dks: (u1, u1) 1; ...`,
/// `M`, `C`, `K` by their upper triangle; a line `d/dp: 0` for a parameter
/// nothing depends on. Listed for the models whose equations are listed.
fn write_partials(out: &mut String, model: &Model, partials: &[Partial]) -> fmt::Result {
    if partials.is_empty() {
        return Ok(());
    }
    out.push_str(
        "\n# Parameter derivatives\n\nThe partial derivatives by each parameter of `PARAMETERS` \
         (exact, as `derivative` and the `*_derivative` functions evaluate them), \
         their nonzero entries as `(row, column) value`; `M`, `C`, `K` by their upper \
         triangle, the outputs as `y = Cq q + Cv q' + Ca q'' + Dw w + Dwd w' + Du u`.\n\n",
    );
    if model.n() > DENSE_DOC_LIMIT {
        out.push_str("(not listed for models of this size: see `derivative`)\n");
        return Ok(());
    }
    let (q, w, u) = (
        names(&model.coords),
        names(&model.disp_inputs),
        names(&model.force_inputs),
    );
    let y: Vec<String> = model.outputs.iter().map(|o| o.name.clone()).collect();
    let axes: [(&[String], &[String]); 12] = [
        (&q, &q),
        (&q, &q),
        (&q, &q),
        (&q, &w),
        (&q, &w),
        (&q, &u),
        (&y, &q),
        (&y, &q),
        (&y, &q),
        (&y, &w),
        (&y, &w),
        (&y, &u),
    ];
    out.push_str("```text\n");
    for partial in partials {
        let p = model.symbol_name(partial.symbol);
        if partial.is_zero() {
            writeln!(out, "d/d{p}: 0")?;
            continue;
        }
        for (b, block) in partial.blocks.iter().enumerate() {
            let entries: Vec<String> = block
                .entries
                .iter()
                .filter(|((i, j), _)| b >= 3 || i <= j)
                .map(|((i, j), e)| {
                    // entries index their block's rows and columns, named one each
                    let (rows, cols) = axes[b];
                    format!(
                        "({}, {}) {}",
                        rows[*i],
                        cols[*j],
                        poly(model, e, Style::Text)
                    )
                })
                .collect();
            if !entries.is_empty() {
                writeln!(out, "d{}/d{p}: {}", BLOCK_LABELS[b], entries.join("; "))?;
            }
        }
    }
    out.push_str("```\n");
    Ok(())
}

fn write_rustdoc(out: &mut String, model: &Model, mx: &Matrices) -> fmt::Result {
    let (q, w, u) = (
        names(&model.coords),
        names(&model.disp_inputs),
        names(&model.force_inputs),
    );
    if !model.declared.is_empty() {
        out.push_str(
            "# Coordinates, inputs and outputs\n\n| kind | name | description |\n|---|---|---|\n",
        );
        for d in &model.declared {
            let doc = d.doc.replace('|', "\\|");
            writeln!(out, "| {} | `{}` | {doc} |", d.kind, d.name)?;
        }
        out.push('\n');
    }
    out.push_str(
        "# Equations of motion\n\n`M q'' + C q' + K q = -Kw w - Cw w' + Fu u`, with\n\n```text\n",
    );
    writeln!(out, "q = [{}]", q.join(", "))?;
    writeln!(out, "w = [{}]", w.join(", "))?;
    writeln!(out, "u = [{}]\n", u.join(", "))?;
    let small = model.n() <= DENSE_DOC_LIMIT;
    for (label, m, cols) in [
        ("M", &mx.m, &q),
        ("C", &mx.c, &q),
        ("K", &mx.k, &q),
        ("Kw", &mx.kw, &w),
        ("Cw", &mx.cw, &w),
        ("Fu", &mx.fu, &u),
    ] {
        if m.cols == 0 {
            continue;
        }
        writeln!(out, "{label} =")?;
        out.push_str(&if small {
            dense(model, m)
        } else {
            sparse(model, m, &q, cols)
        });
        out.push('\n');
    }
    if small {
        out.push_str(&equations_text(model, mx));
        out.push('\n');
    } else {
        out.push_str("(equations: see `equations()`)\n");
    }
    out.push_str("```\n");
    write_end_stops(out, model)
}

/// The end-stops, one line each: name, deflection, clearances, stiffness and
/// damping (nothing for a model without).
fn write_end_stops(out: &mut String, model: &Model) -> fmt::Result {
    let stops = model.end_stops();
    if stops.is_empty() {
        return Ok(());
    }
    out.push_str(
        "\n# End-stops\n\nThe matrices above are those of the free regime. Beyond its \
         clearance on the deflection `d` a stop pushes back with `max(0, k p + c p')`, \
         `p = d - upper` or `-lower - d` (`SecondOrderModel::end_stops`, \
         `simulate::piecewise`):\n\n```text\n",
    );
    for stop in &stops {
        let mut d = String::new();
        for (signal, coef) in &stop.element.deflection {
            let v = match signal {
                crate::linear::Signal::Q(i) => &model.coords[*i],
                crate::linear::Signal::W(i) => &model.disp_inputs[*i],
                _ => continue,
            };
            push_product(&mut d, model, coef, &var(v, 0, Style::Text), Style::Text);
        }
        let [k, c, lower, upper] = stop.coefficients.map(|p| poly(model, p, Style::Text));
        let clearance = if lower == upper {
            format!("|d| <= {lower}")
        } else {
            let lower = if lower.contains(' ') {
                format!("({lower})")
            } else {
                lower
            };
            format!("-{lower} <= d <= {upper}")
        };
        writeln!(
            out,
            "{}: d = {d}, free for {clearance}; k = {k}, c = {c}",
            stop.name
        )?;
    }
    out.push_str("```\n");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{equations_latex, equations_text, rustdoc};
    use syn::parse_quote;

    /// End-stops are listed after the equations, and only when there are some.
    #[test]
    fn end_stops_listing() {
        let decl: crate::parse::ModelDecl = parse_quote! {
            struct Stops {
                params { m: 1.0, k: 10.0, ks: 1.0e5, cs: 300.0, gap: 0.05, lo: 0.02, l: 0.5 }
                dofs { y: mass(m), z: mass(m) }
                inputs { w: displacement }
                elements {
                    spring(k) between y, z; spring(k) between z, w;
                    travel: endstop(ks, cs, gap) between y, z + l*w;
                    endstop(ks, cs, lo, gap + lo) on z;
                }
            }
        };
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        let Ok(model) = model else {
            panic!("{model:?}", model = model.err())
        };
        let mx = crate::assemble::assemble(&model).unwrap_or_default();
        // the free regime: the stops add nothing to the matrices
        assert_eq!(mx.k.entries.len(), 4); // [k, -k; -k, 2k]
        assert!(mx.c.entries.is_empty());
        let doc = rustdoc(&model, &mx, &[]);
        let listing = doc
            .split("# End-stops")
            .nth(1)
            .expect("an end-stop section");
        assert!(
            listing.contains("travel: d = y - z - l*w, free for |d| <= gap; k = ks, c = cs\n"),
            "{listing}"
        );
        assert!(
            listing.contains("endstop[1]: d = z, free for -lo <= d <= gap + lo; k = ks, c = cs\n"),
            "{listing}"
        );
        // without stops, no section
        let plain: crate::parse::ModelDecl = parse_quote! {
            struct Plain {
                params { m: 1.0, k: 10.0 }
                dofs { y: mass(m) }
                elements { spring(k) on y; }
            }
        };
        let plain = crate::check::check(&plain)
            .map_err(|e| e.errors.to_string())
            .unwrap_or_else(|e| panic!("{e}"));
        let mx = crate::assemble::assemble(&plain).unwrap_or_default();
        assert!(!rustdoc(&plain, &mx, &[]).contains("End-stops"));
    }

    /// The listing of the derivatives as the language reference shows it for its `Beam`.
    #[test]
    fn beam_derivatives_listing() {
        let decl: crate::parse::ModelDecl = parse_quote! {
            pub struct Beam {
                params { m: 100.0, j: 20.0, k: [1_000.0, 2_000.0], l: 1.2, r: 2.0 }
                dofs { y: mass(m), theta: inertia(j) }
                inputs { w: displacement }
                elements {
                    front: spring(k[0]) between y - l*theta, w;
                    spring(k[1]) on y + l*theta/r;
                }
                outputs { front_force: force(front) }
            }
        };
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        let Ok(model) = model else {
            panic!("{model:?}", model = model.err())
        };
        let mx = crate::assemble::assemble(&model).unwrap_or_default();
        let partials = crate::differentiate::differentiate(&model, &mx).unwrap_or_default();
        let doc = rustdoc(&model, &mx, &partials);
        let listing = doc
            .split("# Parameter derivatives")
            .nth(1)
            .and_then(|d| d.split("```text\n").nth(1))
            .and_then(|d| d.split("```").next())
            .unwrap_or_default();
        let expected = "\
dM/dm: (y, y) 1
dM/dj: (theta, theta) 1
dK/dk[0]: (y, y) 1; (y, theta) -l; (theta, theta) l^2
dKw/dk[0]: (y, w) -1; (theta, w) l
dCq/dk[0]: (front_force, y) 1; (front_force, theta) -l
dDw/dk[0]: (front_force, w) -1
dK/dk[1]: (y, y) 1; (y, theta) l/r; (theta, theta) l^2/r^2
dK/dl: (y, theta) -k[0] + k[1]/r; (theta, theta) 2*k[0]*l + 2*k[1]*l/r^2
dKw/dl: (theta, w) k[0]
dCq/dl: (front_force, theta) -k[0]
dK/dr: (y, theta) -k[1]*l/r^2; (theta, theta) -2*k[1]*l^2/r^3
";
        assert_eq!(listing, expected, "{doc}");
    }

    #[test]
    fn crew_seat_equations() {
        let decl: crate::parse::ModelDecl = parse_quote! {
            struct CrewSeat {
                params { ms: 61.0, mus: 10.0, ks: 49_340.0, kus: 90_000.0, cs: 2_475.0, cus: 400.0, l: 0.5 }
                dofs   { u1: mass(ms), u2: mass(mus) }
                inputs { w: displacement, u: force }
                elements {
                    spring(ks)  between u1, u2;   damper(cs)  between u1, u2;
                    spring(kus) between u2, w;    damper(cus) between u2, l*w/2;
                    force(u)    between u1, u2;
                }
            }
        };
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        let Ok(model) = model else {
            panic!("{model:?}", model = model.err())
        };
        let mx = crate::assemble::assemble(&model).unwrap_or_default();
        let text = equations_text(&model, &mx);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "ms*u1'' + cs*u1' - cs*u2' + ks*u1 - ks*u2 = u");
        assert_eq!(
            lines[1],
            "mus*u2'' - cs*u1' + (cs + cus)*u2' - ks*u1 + (ks + kus)*u2 = kus*w + cus*l/2*w' - u"
        );
        let latex = equations_latex(&model, &mx);
        assert!(
            latex.contains("\\mathit{ms}\\,\\ddot{\\mathit{u1}}"),
            "{latex}"
        );
        assert!(
            latex.contains("\\frac{\\mathit{cus} \\mathit{l}}{2}"),
            "{latex}"
        );
        let partials = crate::differentiate::differentiate(&model, &mx).unwrap_or_default();
        let doc = rustdoc(&model, &mx, &partials);
        assert!(doc.contains("[ ms  0   ]"), "{doc}");
        assert!(
            doc.contains("dK/dks: (u1, u1) 1; (u1, u2) -1; (u2, u2) 1\n"),
            "{doc}"
        );
        assert!(
            doc.contains("dK/dkus: (u2, u2) 1\ndKw/dkus: (u2, w) -1\n"),
            "{doc}"
        );
        // Cw(u2, w) = -cus*l/2
        assert!(doc.contains("dCw/dl: (u2, w) -cus/2\n"), "{doc}");
        assert!(doc.contains("dM/dms: (u1, u1) 1\n"), "{doc}");
    }
}
