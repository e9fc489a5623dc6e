//! Code generation: the checked model and its symbolic matrices to Rust.
//!
//! Every path is absolute into the facade's hidden module
//! (`::lumped::__private`), so the generated code needs nothing in scope and
//! cannot clash with the user's names. Matrix entries are the symbolic
//! polynomials written as `f64` arithmetic on the parameter fields; only
//! nonzero entries are written, so the code grows with the number of
//! elements. Models with more than [`FIXED_SIZE_LIMIT`] coordinates get no
//! fixed-size (`SMatrix`) API, whose `n x n` arrays would not fit on the
//! stack; their trait impl assembles sparse entries into `DMatrix`. The
//! partial derivatives by each parameter are generated the same way
//! (`expand/derivatives`).

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote, quote_spanned};

use crate::differentiate::Partial;
use crate::doc;
use crate::linear::Signal;
use crate::matrices::{Matrices, Sparse};
use crate::model::{Model, ParamValue, Role};
use crate::symbolic::{Poly, Rational, Symbol};

mod derivatives;

/// Largest number of coordinates that gets `const fn` matrices of fixed size.
pub const FIXED_SIZE_LIMIT: usize = 32;

fn f64_lit(v: f64) -> Literal {
    Literal::f64_suffixed(v)
}

fn rational(c: Rational) -> TokenStream {
    // exact until here; the division below is the one rounding of the constant
    let num = f64_lit(c.num() as f64);
    if c.den() == 1 {
        quote!(#num)
    } else {
        let den = f64_lit(c.den() as f64);
        quote!((#num / #den))
    }
}

fn symbol(model: &Model, s: Symbol) -> TokenStream {
    let n = &model.param(s).name;
    match s.index {
        Some(i) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(self.#n[#i])
        }
        None => quote!(self.#n),
    }
}

/// `f64` expression of a polynomial in the parameter fields of `self`.
pub fn poly(model: &Model, p: &Poly) -> TokenStream {
    let mut sum = TokenStream::new();
    for (i, (mono, c)) in p.terms().enumerate() {
        let mut factors: Vec<TokenStream> = Vec::new();
        let mut divisors: Vec<TokenStream> = Vec::new();
        for (s, pow) in mono {
            let f = symbol(model, *s);
            for _ in 0..pow.unsigned_abs() {
                if *pow > 0 {
                    factors.push(f.clone())
                } else {
                    divisors.push(f.clone())
                }
            }
        }
        let magnitude = c.abs();
        let mut t = if magnitude == Rational::ONE && !factors.is_empty() {
            let first = factors.remove(0);
            quote!(#first)
        } else {
            rational(magnitude)
        };
        for f in factors {
            t = quote!(#t * #f);
        }
        for d in divisors {
            t = quote!(#t / #d);
        }
        sum = match (i, c.is_negative()) {
            (0, false) => t,
            (0, true) => quote!(-#t),
            (_, false) => quote!(#sum + #t),
            (_, true) => quote!(#sum - #t),
        };
    }
    // the zero polynomial has no terms
    if sum.is_empty() { quote!(0.0f64) } else { sum }
}

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// Body of a `const fn` returning the fixed-size matrix `m`.
fn fixed_matrix(model: &Model, m: &Sparse) -> TokenStream {
    let (r, c) = (lit(m.rows), lit(m.cols));
    let sets = m.entries.iter().map(|((i, j), p)| {
        let (i, j) = (lit(*i), lit(*j));
        let v = poly(model, p);
        quote!(a[#j][#i] = #v;)
    });
    let binding = if m.entries.is_empty() {
        quote!(let a)
    } else {
        quote!(let mut a)
    };
    quote! {
        #binding = [[0.0f64; #r]; #c];
        #(#sets)*
        ::lumped::__private::nalgebra::SMatrix::<f64, #r, #c>::from_array_storage(
            ::lumped::__private::nalgebra::ArrayStorage(a),
        )
    }
}

/// Body of a runtime fn assembling `m` into a `DMatrix` from its nonzero entries.
fn dynamic_matrix(model: &Model, m: &Sparse) -> TokenStream {
    let (r, c) = (lit(m.rows), lit(m.cols));
    let sets = m.entries.iter().map(|((i, j), p)| {
        let (i, j) = (lit(*i), lit(*j));
        let v = poly(model, p);
        quote!(a[(#i, #j)] = #v;)
    });
    let binding = if m.entries.is_empty() {
        quote!(let a)
    } else {
        quote!(let mut a)
    };
    quote! {
        #binding = ::lumped::__private::nalgebra::DMatrix::<f64>::zeros(#r, #c);
        #(#sets)*
        a
    }
}

fn names_const(doc: &str, ident: &proc_macro2::Ident, names: &[String]) -> TokenStream {
    let n = lit(names.len());
    quote! {
        #[doc = #doc]
        pub const #ident: [&'static str; #n] = [#(#names),*];
    }
}

fn param_struct(model: &Model, mx: &Matrices, partials: &[Partial]) -> TokenStream {
    let name = &model.name;
    let vis = &model.vis;
    let attrs = &model.attrs;
    let docs = doc::rustdoc(model, mx, partials);
    let generated = format!(
        "\n\nThe fields are the model's parameters; the matrices below are \
         generated from the declaration by `lumped::model!`.\n\n{docs}"
    );
    let fields = model.params.iter().map(|p| {
        let field = &p.name;
        let (ty, default) = match &p.value {
            ParamValue::Scalar(v) => (quote!(f64), format!("{v:?}")),
            ParamValue::Array(v) => {
                let n = lit(v.len());
                (quote!([f64; #n]), format!("{v:?}"))
            }
        };
        let role = match p.role {
            Role::Positive => "positive",
            Role::Finite => "finite",
            Role::NonZero => "finite and nonzero",
        };
        let own = p.attrs.iter().filter(|a| a.path().is_ident("doc"));
        let note = format!("Parameter `{field}` (must be {role}; default `{default}`).");
        let blank = if p.attrs.iter().any(|a| a.path().is_ident("doc")) {
            quote!(#[doc = ""])
        } else {
            quote!()
        };
        quote_spanned! {field.span()=>
            #(#own)*
            #blank
            #[doc = #note]
            pub #field: #ty
        }
    });
    let has_doc = attrs.iter().any(|a| a.path().is_ident("doc"));
    let fallback = if has_doc {
        quote!()
    } else {
        let s = format!("The model `{name}`.");
        quote!(#[doc = #s])
    };
    quote! {
        #(#attrs)*
        #fallback
        #[doc = #generated]
        #[derive(Debug, Clone, Copy, PartialEq)]
        #vis struct #name {
            #(#fields,)*
        }
    }
}

fn defaults(model: &Model) -> TokenStream {
    let fields = model.params.iter().map(|p| {
        let field = &p.name;
        match &p.value {
            ParamValue::Scalar(v) => {
                let v = f64_lit(*v);
                quote!(#field: #v)
            }
            ParamValue::Array(vs) => {
                let vs = vs.iter().map(|v| f64_lit(*v));
                quote!(#field: [#(#vs),*])
            }
        }
    });
    quote!(Self { #(#fields,)* })
}

fn validate(model: &Model) -> TokenStream {
    let checks = model.params.iter().map(|p| {
        let field = &p.name;
        let name = field.to_string();
        let (bad, reason) = match p.role {
            Role::Positive => (quote!(!v.is_finite() || v <= 0.0), "must be positive and finite"),
            Role::Finite => (quote!(!v.is_finite()), "must be finite"),
            Role::NonZero => (quote!(!v.is_finite() || v.abs() <= 0.0), "must be finite and nonzero"),
        };
        let error = |name: TokenStream| {
            quote! {
                return ::core::result::Result::Err(::lumped::__private::lumped_model::Error::InvalidParameter {
                    name: #name,
                    value: v,
                    reason: #reason,
                });
            }
        };
        match &p.value {
            ParamValue::Scalar(_) => {
                let err = error(quote!(::std::string::String::from(#name)));
                quote! { let v = self.#field; if #bad { #err } }
            }
            ParamValue::Array(_) => {
                let fmt = format!("{name}[{{}}]");
                let err = error(quote!(::std::format!(#fmt, i)));
                quote! { for (i, &v) in self.#field.iter().enumerate() { if #bad { #err } } }
            }
        }
    });
    let sums = model.constraints.iter().map(|c| {
        let value = poly(model, &c.expr);
        let name = doc::poly_text(model, &c.expr);
        quote! {
            let v = #value;
            if !v.is_finite() || v <= 0.0 {
                return ::core::result::Result::Err(::lumped::__private::lumped_model::Error::InvalidParameter {
                    name: ::std::string::String::from(#name),
                    value: v,
                    reason: "a coefficient: must be positive and finite",
                });
            }
        }
    });
    quote! {
        /// Checks every parameter: masses, inertias, stiffnesses and dampings
        /// must be positive and finite, divisors in ports finite and nonzero,
        /// the other parameters (lever arms) finite; then every coefficient
        /// written as a sum (`m1 - m2`) must be positive and finite; then
        /// every entry of the matrices (`M`, `C`, `K`, `Kw`, `Cw`, `Fu` and
        /// the output rows) must be finite, which parameters each in range
        /// can still break (a lever arm of `1e200` squares to infinity).
        ///
        /// # Errors
        ///
        /// `Error::InvalidParameter` naming the first parameter out of range,
        /// or the first coefficient (as its expression) that is not positive;
        /// `Error::NonFinite` naming the first matrix (`"M"`, `"C"`, `"K"`,
        /// `"Kw"`, `"Cw"`, `"Fu"`, `"outputs.q"`, `"outputs.v"`, `"outputs.a"`,
        /// `"outputs.w"`, `"outputs.wd"`, `"outputs.u"`) and the entry that
        /// overflowed.
        pub fn validate(&self) -> ::core::result::Result<(), ::lumped::__private::lumped_model::Error> {
            #(#checks)*
            #(#sums)*
            ::lumped::__private::lumped_model::__private::finite_matrices(self)
        }
    }
}

struct Named<'a> {
    ident: &'static str,
    doc: &'static str,
    /// What the matrix is, as the docs of its derivative name it.
    what: &'static str,
    trait_fn: &'static str,
    matrix: &'a Sparse,
}

fn matrices(mx: &Matrices) -> Vec<Named<'_>> {
    let o = &mx.out;
    vec![
        Named {
            ident: "mass",
            what: "the mass matrix `M`",
            doc: "Mass matrix `M` (symmetric).",
            trait_fn: "m",
            matrix: &mx.m,
        },
        Named {
            ident: "damping",
            what: "the damping matrix `C`",
            doc: "Damping matrix `C` (symmetric).",
            trait_fn: "c",
            matrix: &mx.c,
        },
        Named {
            ident: "stiffness",
            what: "the stiffness matrix `K`",
            doc: "Stiffness matrix `K` (symmetric).",
            trait_fn: "k",
            matrix: &mx.k,
        },
        Named {
            ident: "displacement_stiffness",
            what: "the stiffness coupling `Kw`",
            doc: "Stiffness coupling to the displacement inputs `Kw` (the equations carry `-Kw w`).",
            trait_fn: "kw",
            matrix: &mx.kw,
        },
        Named {
            ident: "displacement_damping",
            what: "the damping coupling `Cw`",
            doc: "Damping coupling to the displacement inputs `Cw` (the equations carry `-Cw w'`).",
            trait_fn: "cw",
            matrix: &mx.cw,
        },
        Named {
            ident: "force_input",
            what: "the force input distribution `Fu`",
            doc: "Force input distribution `Fu` (the equations carry `+Fu u`).",
            trait_fn: "fu",
            matrix: &mx.fu,
        },
        Named {
            ident: "output_q",
            what: "the output coefficients of `q`",
            doc: "Output coefficients of the coordinates `q`.",
            trait_fn: "q",
            matrix: &o.q,
        },
        Named {
            ident: "output_v",
            what: "the output coefficients of `q'`",
            doc: "Output coefficients of the velocities `q'`.",
            trait_fn: "v",
            matrix: &o.v,
        },
        Named {
            ident: "output_a",
            what: "the output coefficients of `q''`",
            doc: "Output coefficients of the accelerations `q''`.",
            trait_fn: "a",
            matrix: &o.a,
        },
        Named {
            ident: "output_w",
            what: "the output coefficients of `w`",
            doc: "Output coefficients of the displacement inputs `w`.",
            trait_fn: "w",
            matrix: &o.w,
        },
        Named {
            ident: "output_wd",
            what: "the output coefficients of `w'`",
            doc: "Output coefficients of the displacement-input rates `w'`.",
            trait_fn: "wd",
            matrix: &o.wd,
        },
        Named {
            ident: "output_u",
            what: "the output coefficients of `u`",
            doc: "Output coefficients of the force inputs `u`.",
            trait_fn: "u",
            matrix: &o.u,
        },
    ]
}

fn fixed_api(model: &Model, mx: &Matrices, partials: &[Partial]) -> TokenStream {
    let all = matrices(mx);
    let partial_fns = derivatives::fixed_fns(model, partials, &all);
    let fns = all.iter().map(|m| {
        let ident = format_ident!("{}", m.ident);
        let (r, c) = (lit(m.matrix.rows), lit(m.matrix.cols));
        let body = fixed_matrix(model, m.matrix);
        let doc = m.doc;
        quote! {
            #[doc = #doc]
            pub const fn #ident(&self) -> ::lumped::__private::nalgebra::SMatrix<f64, #r, #c> { #body }
        }
    });
    let (n, nw, nu, p) = (
        lit(model.n()),
        lit(model.n_w()),
        lit(model.n_u()),
        lit(model.n_y()),
    );
    let s = lit(2 * model.n());
    let phys_in = lit(2 * model.n_w() + model.n_u());
    let prop_in = lit(model.n_w() + model.n_u());
    let rows: Vec<usize> = mx
        .proper
        .iter()
        .enumerate()
        .filter(|(_, p)| **p)
        .map(|(i, _)| i)
        .collect();
    let pp = lit(rows.len());
    // `proper` has one entry per output
    let proper_names: Vec<String> = rows
        .iter()
        .map(|r| model.outputs[*r].name.to_string())
        .collect();
    let proper_const = names_const(
        "Outputs of the proper realization, in order: the outputs that need no `w'` there.",
        &format_ident!("PROPER_OUTPUTS"),
        &proper_names,
    );
    let rows = rows.iter().map(|r| lit(*r));
    let fs = quote!(::lumped::__private::lumped_model::FixedSecondOrder<#n, #nw, #nu, #p>);
    let ss = quote!(::lumped::__private::lumped_model::FixedStateSpace);
    quote! {
        #(#fns)*

        #partial_fns

        /// All matrices of the model and its outputs, of fixed size.
        pub const fn second_order(&self) -> #fs {
            ::lumped::__private::lumped_model::FixedSecondOrder {
                m: self.mass(), c: self.damping(), k: self.stiffness(),
                kw: self.displacement_stiffness(), cw: self.displacement_damping(), fu: self.force_input(),
                out_q: self.output_q(), out_v: self.output_v(), out_a: self.output_a(),
                out_w: self.output_w(), out_wd: self.output_wd(), out_u: self.output_u(),
            }
        }

        /// The realization with physical states `x = [q; q']` and inputs `[w; w'; u]`
        /// (see `FixedSecondOrder::physical`); every output is kept.
        ///
        /// # Errors
        ///
        /// `None` when the mass matrix is singular (a mass or inertia set to zero).
        pub const fn physical_state_space(&self) -> ::core::option::Option<#ss<#s, #phys_in, #p>> {
            self.second_order().physical::<#s, #phys_in>()
        }

        #proper_const

        /// The realization with states `x = [q; v]`, `v = q' + M^-1 Cw w`, and inputs
        /// `[w; u]` (see `FixedSecondOrder::proper`). Its outputs are `PROPER_OUTPUTS`:
        /// an output that needs `w'` in this realization is left out.
        ///
        /// # Errors
        ///
        /// `None` when the mass matrix is singular (a mass or inertia set to zero).
        pub const fn proper_state_space(&self) -> ::core::option::Option<#ss<#s, #prop_in, #pp>> {
            self.second_order().proper::<#s, #prop_in, #pp>([#(#rows),*])
        }
    }
}

fn trait_impl(model: &Model, mx: &Matrices, partials: &[Partial], fixed: bool) -> TokenStream {
    let name = &model.name;
    let dm = quote!(::lumped::__private::nalgebra::DMatrix<f64>);
    let all = matrices(mx);
    let derivative = derivatives::trait_fns(model, partials, &all, fixed);
    let body = |m: &Named| -> TokenStream {
        if fixed {
            let ident = format_ident!("{}", m.ident);
            quote!(::lumped::__private::dynamic(&self.#ident()))
        } else {
            let b = dynamic_matrix(model, m.matrix);
            quote!({ #b })
        }
    };
    let fns = all.iter().take(6).map(|m| {
        let f = format_ident!("{}", m.trait_fn);
        let b = body(m);
        quote!(fn #f(&self) -> #dm { #b })
    });
    let outs = all.iter().skip(6).map(|m| {
        let f = format_ident!("{}", m.trait_fn);
        let b = body(m);
        quote!(#f: #b)
    });
    let stops = end_stops(model);
    quote! {
        impl ::lumped::__private::lumped_model::SecondOrderModel for #name {
            #(#fns)*
            #stops
            fn coordinate_names(&self) -> ::std::vec::Vec<&str> { Self::COORDINATES.to_vec() }
            fn displacement_input_names(&self) -> ::std::vec::Vec<&str> { Self::DISPLACEMENT_INPUTS.to_vec() }
            fn force_input_names(&self) -> ::std::vec::Vec<&str> { Self::FORCE_INPUTS.to_vec() }
            fn output_names(&self) -> ::std::vec::Vec<&str> { Self::OUTPUTS.to_vec() }
            fn outputs(&self) -> ::lumped::__private::lumped_model::OutputMap {
                ::lumped::__private::lumped_model::OutputMap { #(#outs,)* }
            }
            #derivative
        }
    }
}

/// `SecondOrderModel::end_stops` of a model with end-stops; nothing for a
/// model without (the trait's default lists none).
fn end_stops(model: &Model) -> TokenStream {
    let stops = model.end_stops();
    if stops.is_empty() {
        return TokenStream::new();
    }
    let items = stops.iter().map(|stop| {
        let coefficient = |signal: Signal| {
            stop.element
                .deflection
                .get(&signal)
                .map_or_else(|| quote!(0.0f64), |p| poly(model, p))
        };
        let q = (0..model.n()).map(|i| coefficient(Signal::Q(i)));
        let w = (0..model.n_w()).map(|i| coefficient(Signal::W(i)));
        let name = &stop.name;
        let [k, c, lower, upper] = stop.coefficients.map(|p| poly(model, p));
        quote! {
            ::lumped::__private::lumped_model::EndStop {
                name: ::std::string::String::from(#name),
                q: ::std::vec![#(#q),*],
                w: ::std::vec![#(#w),*],
                k: #k,
                c: #c,
                lower: #lower,
                upper: #upper,
            }
        }
    });
    quote! {
        fn end_stops(&self) -> ::std::vec::Vec<::lumped::__private::lumped_model::EndStop> {
            ::std::vec![#(#items),*]
        }
    }
}

/// The generated items of one model, with the partial derivatives of its
/// matrices by each of `model.parameter_symbols()`.
pub fn expand(model: &Model, mx: &Matrices, partials: &[Partial]) -> TokenStream {
    let name = &model.name;
    let fixed = model.n() <= FIXED_SIZE_LIMIT;
    let strukt = param_struct(model, mx, partials);
    let default = defaults(model);
    let validate = validate(model);
    let coords: Vec<String> = model.coords.iter().map(|v| v.name.clone()).collect();
    let ws: Vec<String> = model.disp_inputs.iter().map(|v| v.name.clone()).collect();
    let us: Vec<String> = model.force_inputs.iter().map(|v| v.name.clone()).collect();
    let ys: Vec<String> = model.outputs.iter().map(|o| o.name.to_string()).collect();
    let consts = [
        names_const(
            "Names of the coordinates `q`, in order.",
            &format_ident!("COORDINATES"),
            &coords,
        ),
        names_const(
            "Names of the displacement inputs `w`, in order.",
            &format_ident!("DISPLACEMENT_INPUTS"),
            &ws,
        ),
        names_const(
            "Names of the force inputs `u`, in order.",
            &format_ident!("FORCE_INPUTS"),
            &us,
        ),
        names_const(
            "Names of the outputs, in order.",
            &format_ident!("OUTPUTS"),
            &ys,
        ),
    ];
    let (n, nw, nu, ny) = (
        lit(model.n()),
        lit(model.n_w()),
        lit(model.n_u()),
        lit(model.n_y()),
    );
    let api = if fixed {
        fixed_api(model, mx, partials)
    } else {
        TokenStream::new()
    };
    let text = doc::equations_text(model, mx);
    let latex = doc::equations_latex(model, mx);
    let imp = trait_impl(model, mx, partials, fixed);
    let parameters = derivatives::names(model);
    quote! {
        #strukt

        impl #name {
            /// The declared default parameters.
            pub const DEFAULT: Self = #default;
            /// Number of coordinates `n`.
            pub const N: usize = #n;
            /// Number of displacement inputs.
            pub const N_W: usize = #nw;
            /// Number of force inputs.
            pub const N_U: usize = #nu;
            /// Number of outputs.
            pub const N_Y: usize = #ny;
            #(#consts)*
            #parameters

            #validate

            #api

            /// The equations of motion in plain text, one line per coordinate
            /// (`'` marks a time derivative).
            pub const fn equations() -> &'static str { #text }

            /// The equations of motion as a LaTeX `aligned` environment.
            pub const fn equations_latex() -> &'static str { #latex }
        }

        // trait impls in an anonymous const: nothing they need can leak into the user's scope
        const _: () = {
            impl ::core::default::Default for #name {
                fn default() -> Self { Self::DEFAULT }
            }

            #imp
        };
    }
}

#[cfg(test)]
mod tests {
    use super::poly;
    use crate::symbolic::{Poly, Rational};
    use quote::quote;
    use std::time::Instant;

    /// A chain of `n` masses; with `arrays`, every station has parameters of
    /// its own (`m[i]`, `k[i]`, `c[i]`: `3n` parameters to differentiate by).
    fn chain(n: usize, arrays: bool) -> (usize, f64) {
        let last = n - 1;
        let values = |v: f64| vec![v; n];
        let (m, k, c) = (values(1.0), values(1000.0), values(2.0));
        let tokens = if arrays {
            quote! {
                struct Chain {
                    params { m: [#(#m),*], k: [#(#k),*], c: [#(#c),*] }
                    dofs { x[#n]: mass(m) }
                    inputs { w: displacement, u: force }
                    elements {
                        spring_damper(k[0], c[0]) between x[0], w;
                        for i in 0..#last { spring_damper(k[i + 1], c[i + 1]) between x[i], x[i + 1]; }
                        force(u) on x[#last];
                    }
                    outputs { tip: x[#last] }
                }
            }
        } else {
            quote! {
                struct Chain {
                    params { m: 1.0, k: 1000.0, c: 2.0 }
                    dofs { x[#n]: mass(m) }
                    inputs { w: displacement, u: force }
                    elements {
                        spring_damper(k, c) between x[0], w;
                        for i in 0..#last { spring_damper(k, c) between x[i], x[i + 1]; }
                        force(u) on x[#last];
                    }
                    outputs { tip: x[#last] }
                }
            }
        };
        let start = Instant::now();
        let code = crate::pipeline::compile(tokens)
            .map(|t| t.to_string())
            .unwrap_or_default();
        (code.len(), start.elapsed().as_secs_f64())
    }

    /// A model without end-stops generates no `end_stops` (the trait's default,
    /// so its code is what it was before stops existed); one with stops lists
    /// them with their coefficients as field expressions.
    #[test]
    fn end_stops_are_generated_only_for_models_with_stops() {
        let code = |elements: proc_macro2::TokenStream| {
            let tokens = quote! {
                struct Seat {
                    params { m: 1.0, k: 1000.0, ks: 1.0e5, cs: 10.0, gap: 0.05, l: 2.0 }
                    dofs { x: mass(m), y: mass(m) }
                    inputs { w: displacement }
                    elements { spring(k) between x, y; spring(k) between y, w; #elements }
                }
            };
            crate::pipeline::compile(tokens)
                .map(|t| t.to_string())
                .unwrap_or_else(|(e, _)| panic!("{e}"))
        };
        let plain = code(quote!());
        assert!(!plain.contains("end_stops"), "{plain}");
        assert!(!plain.contains("End-stops"));
        let stopped = code(quote!(travel: endstop(ks, cs, gap) between y, l*w;));
        assert!(stopped.contains("fn end_stops"));
        assert!(
            stopped.contains("name : :: std :: string :: String :: from (\"travel\")"),
            "{stopped}"
        );
        assert!(
            stopped.contains("w : :: std :: vec ! [- self . l]"),
            "{stopped}"
        );
        assert!(
            stopped.contains("lower : self . gap , upper : self . gap"),
            "{stopped}"
        );
        // the free regime: the same stiffness and damping with and without the stop
        let body = |c: &str, f: &str| {
            let start = c.find(&format!("pub const fn {f}")).expect(f);
            let end = c[start + 10..].find("pub const fn").expect(f) + start + 10;
            c[start..end].to_owned()
        };
        for f in [
            "stiffness (",
            "damping (",
            "displacement_stiffness (",
            "displacement_damping (",
        ] {
            assert_eq!(body(&plain, f), body(&stopped, f), "{f}");
        }
    }

    #[test]
    fn generated_code_grows_linearly_with_the_elements() {
        for arrays in [false, true] {
            let sizes: Vec<(usize, usize, f64)> = [10, 100, 1000]
                .iter()
                .map(|&n| {
                    let (bytes, secs) = chain(n, arrays);
                    (n, bytes, secs)
                })
                .collect();
            let what = if arrays {
                "parameters per station"
            } else {
                "three parameters"
            };
            for (n, bytes, secs) in &sizes {
                println!(
                    "chain of {n:>4} masses, {what}: {bytes:>9} bytes of generated code, expanded in {secs:.3} s"
                );
            }
            assert!(sizes.iter().all(|(_, b, _)| *b > 0));
            // both past the fixed-size limit: ten times the elements (and, with
            // arrays, the parameters), about ten times the code
            let ratio = sizes[2].1 as f64 / sizes[1].1 as f64;
            assert!(
                (8.0..13.0).contains(&ratio),
                "growth 100 -> 1000 masses, {what}: {ratio}"
            );
        }
    }

    /// The generated functions pair each matrix with its partials by position.
    #[test]
    fn named_matrices_follow_the_order_of_the_blocks() {
        let mx = crate::matrices::Matrices::default();
        let named = super::matrices(&mx);
        assert_eq!(named.len(), mx.blocks().len());
        for (n, b) in named.iter().zip(mx.blocks()) {
            assert!(std::ptr::eq(n.matrix, b), "{}", n.ident);
        }
    }

    #[test]
    fn polynomials_become_f64_arithmetic_on_fields() {
        use crate::symbolic::Symbol;
        let decl: crate::parse::ModelDecl = syn::parse_quote! {
            struct P { params { k: 1.0, l: [1.0, 2.0] } dofs { x: mass(k) } elements { spring(k) on x; } }
        };
        let model = crate::check::check(&decl).map_err(|e| e.errors.to_string());
        let Ok(model) = model else {
            panic!("{:?}", model.err())
        };
        let k = Poly::symbol(Symbol {
            param: 0,
            index: None,
        });
        let l1 = Poly::symbol(Symbol {
            param: 1,
            index: Some(1),
        });
        let half = Poly::constant(Rational::new(-1, 2).unwrap_or(Rational::ONE));
        let p = k.mul(&l1).and_then(|p| p.mul(&half)).unwrap_or_default();
        assert_eq!(
            poly(&model, &p).to_string(),
            "- (1f64 / 2f64) * self . k * self . l [1]"
        );
        assert_eq!(poly(&model, &Poly::zero()).to_string(), "0.0f64");
    }
}
