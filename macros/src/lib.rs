//! The `model!` compiler of `lumped`. Use it through the facade crate: `lumped::model!`.

use proc_macro::TokenStream;

/// Compiles a declaration of a lumped-parameter model into Rust (see the `lumped` crate docs).
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    let _ = input;
    TokenStream::new()
}
