//! The `model!` compiler of `lumped`. Use it through the facade crate: `lumped::model!`.
//!
//! The pipeline runs in one direction, one module per stage:
//!
//! * `parse`: tokens to a syntax tree that keeps every token (the grammar),
//!   with `parse/recover` parsing sections one by one after a syntax error;
//! * `check`: the syntax tree to the checked `model`, with spans: `check/lower`
//!   gives expressions their meaning, `check/budget` bounds the loops before
//!   they are expanded, `check/elements`, `check/outputs`, `check/structure`
//!   check the sections, `check/stand_in` is what a declaration with errors
//!   still defines;
//! * `assemble`: exact symbolic `matrices` over `symbolic` polynomials;
//! * `differentiate`: their exact partial derivatives by every parameter;
//! * `expand`: Rust code, with `expand/derivatives` generating the partials'
//!   functions and `doc` rendering the equations.
//!
//! Below the stages, shared by them and depending on none of them but the
//! grammar's keywords: `model` (the checked model), `element` (what each
//! element kind means: arguments, connection, roles of its coefficients,
//! force, deflection, contribution to the matrices, asked by `check` and
//! `assemble`), `linear` (linear and affine forms over the signals),
//! `matrices` (the assembled matrices) and `symbolic` (exact polynomials).
//! `errors` collects the errors of every stage; `pipeline` runs the stages.
//!
//! A module with children is `name/mod.rs`, a leaf `name.rs`, as in the
//! rest of the workspace.

#![forbid(unsafe_code)]

mod assemble;
mod check;
mod differentiate;
mod doc;
mod element;
mod errors;
mod expand;
#[cfg(test)]
mod fixtures;
#[cfg(test)]
mod fuzz;
mod linear;
mod matrices;
mod model;
mod parse;
mod pipeline;
mod symbolic;

use proc_macro::TokenStream;

/// Compiles declarations of lumped-parameter models into Rust (see the
/// language reference in the `lumped` crate, `lumped::guide::dsl`).
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    pipeline::expand(input.into()).into()
}
