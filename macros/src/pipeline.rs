//! The stages of `model!` run in order on every declaration of one
//! invocation; the errors of all declarations are reported together.
//!
//! A declaration with errors still expands to a stand-in of the same name
//! (see `check::stand_in`), so the user sees the declaration's errors and
//! not, in addition, one error for every later use of the model; after a
//! syntax error, the sections that parse give the stand-in its shape (see
//! `parse::recover`).

use proc_macro2::TokenStream;

use crate::model::Model;
use crate::parse::{self, ModelDecl, Parsed};
use crate::{assemble, check, differentiate, expand};

/// Compiles the tokens of one `model!` invocation to Rust and the errors found.
///
/// The result is `Ok` with the generated items when nothing is wrong, else
/// `Err` with the errors and the items to emit next to them (the stand-ins
/// of the declarations with errors, the full items of the others).
pub fn compile(input: TokenStream) -> Result<TokenStream, (syn::Error, TokenStream)> {
    let (decls, mut errors) = parse::parse_input(input);
    let mut out = TokenStream::new();
    for Parsed { decl, syntax } in &decls {
        let compiled = compile_model(decl);
        match (syntax, compiled) {
            (None, Ok(tokens)) => out.extend(tokens),
            (None, Err((e, stand_in))) => {
                errors.push(e);
                out.extend(stand_in);
            }
            // what a broken section declared is unknown: checking the rest
            // would report its missing names, so only the syntax errors show
            (Some(syntax), compiled) => {
                errors.push(syntax.clone());
                out.extend(match compiled {
                    Ok(_) => stand_in_of(decl),
                    Err((_, stand_in)) => stand_in,
                });
            }
        }
    }
    match errors.finish() {
        Ok(()) => Ok(out),
        Err(e) => Err((e, out)),
    }
}

fn compile_model(decl: &ModelDecl) -> Result<TokenStream, (syn::Error, TokenStream)> {
    let model = check::check(decl).map_err(|failed| {
        let check::Failed { errors, stand_in } = *failed;
        (errors, expand_stand_in(&stand_in))
    })?;
    let assembled = assemble::assemble(&model).and_then(|matrices| {
        let partials = differentiate::differentiate(&model, &matrices)?;
        Ok((matrices, partials))
    });
    match assembled {
        Ok((matrices, partials)) => Ok(expand::expand(&model, &matrices, &partials)),
        Err(e) => Err((e, expand_stand_in(&model.stand_in()))),
    }
}

/// The stand-in of a declaration that checks, for one whose syntax failed.
fn stand_in_of(decl: &ModelDecl) -> TokenStream {
    match check::check(decl) {
        Ok(model) => expand_stand_in(&model.stand_in()),
        Err(failed) => expand_stand_in(&failed.stand_in),
    }
}

fn expand_stand_in(stand_in: &Model) -> TokenStream {
    // a stand-in has no coefficient, so nothing can overflow
    let matrices =
        assemble::assemble(stand_in).expect("a stand-in model has no coefficients to overflow");
    let partials = differentiate::differentiate(stand_in, &matrices)
        .expect("a stand-in model has no coefficients to differentiate");
    expand::expand(stand_in, &matrices, &partials)
}

/// The tokens `model!` expands to: the generated items, preceded by
/// `compile_error!`s when something is wrong.
pub fn expand(input: TokenStream) -> TokenStream {
    match compile(input) {
        Ok(items) => items,
        Err((errors, items)) => {
            let mut out = errors.into_compile_error();
            out.extend(items);
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::compile;

    #[test]
    fn a_declaration_with_errors_still_defines_its_stand_in() {
        let out = compile(quote::quote! {
            pub struct Broken {
                params { m: 1.0, k: 2.0 }
                dofs { x: mass(m) }
                elements { spring(k9) on x; }
            }
            pub struct Fine { params { m: 1.0 } dofs { x: mass(m) } elements { spring(m) on x; } }
        });
        let Err((errors, items)) = out else {
            panic!("a declaration with an unknown parameter compiled")
        };
        let errors: Vec<String> = errors.into_iter().map(|e| e.to_string()).collect();
        assert_eq!(errors, ["spring: unknown parameter `k9`"]);
        let items = items.to_string();
        for expected in [
            "pub struct Broken",
            "pub k : f64",
            "SecondOrderModel for Broken",
            "pub struct Fine",
        ] {
            assert!(items.contains(expected), "no `{expected}` in {items}");
        }
    }
}
