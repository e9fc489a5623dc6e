//! The `model!` compiler of `lumped`. Use it through the facade crate: `lumped::model!`.
//!
//! The pipeline runs in one direction, one module per stage:
//! `parse` (tokens to syntax tree) -> `check` with `lower` (names, loops,
//! expressions, structural checks; the checked `model`) -> `assemble` (exact
//! symbolic matrices over `symbolic` polynomials) -> `expand` (Rust code),
//! with `doc` rendering the equations; `pipeline` runs the stages.

mod assemble;
mod check;
mod doc;
mod expand;
mod lower;
mod model;
mod parse;
mod pipeline;
mod symbolic;

use proc_macro::TokenStream;

/// Compiles declarations of lumped-parameter models into Rust (see the
/// language reference in the `lumped` crate, `lumped::guide::dsl`).
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    pipeline::compile(input.into())
        .unwrap_or_else(syn::Error::into_compile_error)
        .into()
}
