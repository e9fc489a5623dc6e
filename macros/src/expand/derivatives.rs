//! Code for the parameter derivatives: `PARAMETERS`, `parameter_index`, the
//! `*_derivative` const fns of fixed-size models and the trait's
//! `parameter_names` and `derivative`.
//!
//! Each function sets the nonzero entries of the partial asked for only (a
//! `match` over the parameter index; past the fixed-size limit, a table of
//! the constant entries and a `match` for the others): the code grows with
//! the entries of the partials (one per entry and symbol it contains), never
//! with parameters times `n^2`.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::{Named, lit, names_const, poly, rational, symbol};
use crate::differentiate::Partial;
use crate::model::Model;

/// `PARAMETERS` and `parameter_index`, for every model.
pub fn names(model: &Model) -> TokenStream {
    let names: Vec<String> = model
        .parameter_symbols()
        .into_iter()
        .map(|s| model.symbol_name(s))
        .collect();
    let list = names_const(
        "Names of the parameters, each member of an array parameter on its own \
         (`\"mw[0]\"`), in declaration order: what `derivative` and the \
         `*_derivative` functions differentiate by.",
        &format_ident!("PARAMETERS"),
        &names,
    );
    quote! {
        #list

        /// The index of the parameter `name` in `PARAMETERS` (`"ks"`, `"mw[2]"`),
        /// `None` for a name that is not one; usable in `const` items.
        pub const fn parameter_index(name: &str) -> ::core::option::Option<usize> {
            // byte by byte: comparing `str`s is not available in `const fn`
            let name = name.as_bytes();
            let mut k = 0;
            while k < Self::PARAMETERS.len() {
                let known = Self::PARAMETERS[k].as_bytes();
                if known.len() == name.len() {
                    let mut i = 0;
                    while i < name.len() && known[i] == name[i] {
                        i += 1;
                    }
                    if i == name.len() {
                        return ::core::option::Option::Some(k);
                    }
                }
                k += 1;
            }
            ::core::option::Option::None
        }
    }
}

/// `match parameter { k => { sets }, ... }` over the partials of block `b`
/// with a nonzero entry; `None` when no parameter changes the block.
fn arms(
    model: &Model,
    partials: &[Partial],
    b: usize,
    set: impl Fn(usize, usize, TokenStream) -> TokenStream,
) -> Option<TokenStream> {
    let arms: Vec<TokenStream> = partials
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.blocks[b].entries.is_empty())
        .map(|(k, p)| {
            let k = lit(k);
            let sets = p.blocks[b]
                .entries
                .iter()
                .map(|(&(i, j), e)| set(i, j, poly(model, e)));
            quote!(#k => { #(#sets)* })
        })
        .collect();
    (!arms.is_empty()).then(|| quote!(match parameter { #(#arms)* _ => {} }))
}

/// The `*_derivative` const fns of a fixed-size model, one per matrix.
pub fn fixed_fns(model: &Model, partials: &[Partial], all: &[Named]) -> TokenStream {
    let fns = all.iter().enumerate().map(|(b, m)| {
        let ident = format_ident!("{}_derivative", m.ident);
        let (r, c) = (lit(m.matrix.rows), lit(m.matrix.cols));
        let doc = format!(
            "The partial derivative of {} by the parameter `PARAMETERS[parameter]`, \
             at the current values (exact: the symbolic derivative evaluated).\n\n\
             # Panics\n\nWhen `parameter` is not an index into `PARAMETERS` (in `const` \
             items, a compile error); `parameter_index` finds it by name, and \
             `SecondOrderModel::derivative` is the checked form.",
            m.what
        );
        let body = match arms(model, partials, b, |i, j, v| {
            let (i, j) = (lit(i), lit(j));
            quote!(a[#j][#i] = #v;)
        }) {
            Some(arms) => quote! { let mut a = [[0.0f64; #r]; #c]; #arms },
            None => quote! { let a = [[0.0f64; #r]; #c]; },
        };
        quote! {
            #[doc = #doc]
            pub const fn #ident(&self, parameter: usize) -> ::lumped::__private::nalgebra::SMatrix<f64, #r, #c> {
                if parameter >= Self::PARAMETERS.len() {
                    ::core::panic!("parameter index out of range of `PARAMETERS`");
                }
                #body
                ::lumped::__private::nalgebra::SMatrix::<f64, #r, #c>::from_array_storage(
                    ::lumped::__private::nalgebra::ArrayStorage(a),
                )
            }
        }
    });
    quote!(#(#fns)*)
}

/// The value of a nonzero constant `p` (`dK/dk` of a spring: `1`, `-1`);
/// `None` when `p` depends on a parameter.
fn constant(p: &crate::symbolic::Poly) -> Option<TokenStream> {
    // a nonzero constant is one term, with the empty monomial
    let (mono, c) = p.as_term()?;
    if !mono.is_empty() {
        return None;
    }
    let v = rational(c.abs());
    Some(if c.is_negative() { quote!(-#v) } else { v })
}

/// Body of the trait's `derivative` for a model past the fixed-size limit:
/// twelve `DMatrix` zeros, the constant entries of the partial from a table
/// sorted by parameter (data, which costs the compiler far less than one
/// statement per entry: most entries of large models are `1` or `-1`), then
/// the entries that depend on the parameters from one `match`.
fn dynamic_body(model: &Model, partials: &[Partial], all: &[Named]) -> TokenStream {
    let mut table = Vec::new();
    let mut arms = Vec::new();
    for (k, partial) in partials.iter().enumerate() {
        let mut sets = Vec::new();
        for (b, block) in partial.blocks.iter().enumerate() {
            for (&(i, j), e) in &block.entries {
                let (kl, bl, il, jl) = (lit(k), lit(b), lit(i), lit(j));
                match constant(e) {
                    Some(v) => table.push(quote!((#kl, #bl, #il, #jl, #v))),
                    None => {
                        let v = poly(model, e);
                        sets.push(quote!(d[#bl][(#il, #jl)] = #v;));
                    }
                }
            }
        }
        if !sets.is_empty() {
            let kl = lit(k);
            arms.push(quote!(#kl => { #(#sets)* }));
        }
    }
    let zeros = all.iter().map(|m| {
        let (r, c) = (lit(m.matrix.rows), lit(m.matrix.cols));
        quote!(::lumped::__private::nalgebra::DMatrix::<f64>::zeros(#r, #c))
    });
    let binding = if table.is_empty() && arms.is_empty() {
        quote!(let d)
    } else {
        quote!(let mut d)
    };
    let from_table = if table.is_empty() {
        quote!()
    } else {
        let len = lit(table.len());
        quote! {
            // (parameter, block, row, column, value), sorted by parameter
            const CONSTANT: [(usize, usize, usize, usize, f64); #len] = [#(#table),*];
            let first = CONSTANT.partition_point(|e| e.0 < parameter);
            for &(_, b, i, j, v) in CONSTANT[first..].iter().take_while(|e| e.0 == parameter) {
                d[b][(i, j)] = v;
            }
        }
    };
    let from_match = if arms.is_empty() {
        quote!()
    } else {
        quote!(match parameter { #(#arms)* _ => {} })
    };
    quote! {
        #binding = [#(#zeros),*];
        #from_table
        #from_match
    }
}

/// The trait's `parameter_names` and `derivative`: from the const fns of a
/// fixed-size model, else from [`dynamic_body`].
pub fn trait_fns(model: &Model, partials: &[Partial], all: &[Named], fixed: bool) -> TokenStream {
    let lm = quote!(::lumped::__private::lumped_model);
    let build = if fixed {
        let calls = all.iter().map(|m| {
            let f = format_ident!("{}_derivative", m.ident);
            quote!(::lumped::__private::dynamic(&self.#f(parameter)))
        });
        quote!(let d = [#(#calls),*];)
    } else {
        dynamic_body(model, partials, all)
    };
    let reads = model
        .parameter_symbols()
        .into_iter()
        .enumerate()
        .map(|(k, s)| {
            let (kl, field) = (lit(k), symbol(model, s));
            quote!(::core::option::Option::Some(#kl) => ::core::result::Result::Ok(#field),)
        });
    let writes = model
        .parameter_symbols()
        .into_iter()
        .enumerate()
        .map(|(k, s)| {
            let kl = lit(k);
            let n = &model.param(s).name;
            let field = match s.index {
                Some(i) => {
                    let i = lit(i);
                    quote!(next.#n[#i])
                }
                None => quote!(next.#n),
            };
            quote!(::core::option::Option::Some(#kl) => { #field = value; true })
        });
    quote! {
        fn parameter(&self, name: &str) -> #lm::Result<f64> {
            match Self::parameter_index(name) {
                #(#reads)*
                _ => ::core::result::Result::Err(#lm::__private::unknown_parameter(name, &Self::PARAMETERS)),
            }
        }
        fn with_parameter(&self, name: &str, value: f64) -> #lm::Result<Self>
        where
            Self: ::core::marker::Sized,
        {
            let mut next = *self;
            let known = match Self::parameter_index(name) {
                #(#writes)*
                _ => false,
            };
            if !known {
                return ::core::result::Result::Err(#lm::__private::unknown_parameter(name, &Self::PARAMETERS));
            }
            next.validate()?;
            ::core::result::Result::Ok(next)
        }
        fn parameter_names(&self) -> ::std::vec::Vec<&str> { Self::PARAMETERS.to_vec() }
        fn derivative(&self, name: &str) -> #lm::Result<#lm::ModelDerivative> {
            let ::core::option::Option::Some(parameter) = Self::parameter_index(name) else {
                return ::core::result::Result::Err(#lm::__private::unknown_parameter(name, &Self::PARAMETERS));
            };
            #build
            let [m, c, k, kw, cw, fu, q, v, a, w, wd, u] = d;
            #lm::ModelDerivative::new(
                Self::PARAMETERS[parameter], m, c, k, kw, cw, fu,
                #lm::OutputMap { q, v, a, w, wd, u },
            )
        }
    }
}
