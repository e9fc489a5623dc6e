//! The stages of `model!` run in order on every declaration of one
//! invocation; the errors of all declarations are reported together.

use proc_macro2::TokenStream;

use crate::lower::OVERFLOW;
use crate::parse::{Input, ModelDecl};
use crate::{assemble, check, expand};

/// Compiles the tokens of one `model!` invocation to Rust, or to the errors found.
pub fn compile(input: TokenStream) -> syn::Result<TokenStream> {
    let input: Input = syn::parse2(input)?;
    let mut out = TokenStream::new();
    let mut errors: Option<syn::Error> = None;
    for decl in &input.models {
        match compile_model(decl) {
            Ok(tokens) => out.extend(tokens),
            Err(e) => match &mut errors {
                Some(all) => all.combine(e),
                None => errors = Some(e),
            },
        }
    }
    errors.map_or(Ok(out), Err)
}

fn compile_model(decl: &ModelDecl) -> syn::Result<TokenStream> {
    let model = check::check(decl)?;
    // each expression was lowered without overflow; their sums in the
    // matrices can still leave the exact range
    let matrices = assemble::assemble(&model).map_err(|_| {
        syn::Error::new_spanned(
            &decl.name,
            format!("model `{}`: {OVERFLOW} in its matrices", decl.name),
        )
    })?;
    Ok(expand::expand(&model, &matrices))
}
