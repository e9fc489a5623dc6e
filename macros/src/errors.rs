//! The error collector: every stage reports into one, so the user sees all
//! errors of an invocation in one compile (as serde's `Ctxt` does).

use proc_macro2::Span;
use quote::ToTokens;

/// Errors collected so far; [`Errors::finish`] combines them into one `syn::Error`.
#[derive(Default)]
pub struct Errors {
    inner: Option<syn::Error>,
}

impl Errors {
    /// An error spanning `tokens`, the user's offending construct.
    pub fn at(&mut self, tokens: &dyn ToTokens, message: impl std::fmt::Display) {
        self.push(syn::Error::new_spanned(tokens, message));
    }

    /// An error at one span (a keyword or an identifier kept without its tokens).
    pub fn at_span(&mut self, span: Span, message: impl std::fmt::Display) {
        self.push(syn::Error::new(span, message));
    }

    /// Adds an error (itself possibly several combined).
    pub fn push(&mut self, err: syn::Error) {
        match &mut self.inner {
            Some(all) => all.combine(err),
            None => self.inner = Some(err),
        }
    }

    /// Number of single errors collected.
    pub fn count(&self) -> usize {
        self.inner.as_ref().map_or(0, |e| e.into_iter().count())
    }

    /// `Ok` when nothing was reported, otherwise every error combined.
    pub fn finish(self) -> syn::Result<()> {
        self.inner.map_or(Ok(()), Err)
    }
}

/// The known name closest to `name` in edit distance, if one is close: at
/// most one edit per three characters (at least one), and not a rewrite of
/// a whole name (`z` is not close to `x`, `k9` not to `k`). Ties go to the
/// name first in alphabetical order, so that messages do not depend on the
/// order of declarations.
pub fn nearest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = name.chars().count().max(3) / 3;
    known
        .into_iter()
        .filter(|k| *k != name)
        .filter_map(|k| {
            let d = edit_distance(name, k);
            let whole = d >= name.chars().count().min(k.chars().count());
            (d <= limit && !whole).then_some((d, k))
        })
        .min()
        .map(|(_, k)| k)
}

/// The suffix naming the nearest known name, or nothing (see [`nearest`]).
pub fn suggestion<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    nearest(name, known).map_or_else(String::new, |k| format!("; a similar name is `{k}`"))
}

/// Edit distance counting insertions, deletions, substitutions and swaps of
/// two neighbouring characters (`raod` is one edit from `road`), over
/// characters (the optimal string alignment distance).
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    // d[i][j]: distance between the first i characters of a and j of b
    let mut d: Vec<Vec<usize>> = (0..=a.len())
        .map(|i| (0..=b.len()).map(|j| if i == 0 { j } else { i }).collect())
        .collect();
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let substitute = d[i - 1][j - 1] + usize::from(a[i - 1] != b[j - 1]);
            let mut best = substitute.min(d[i - 1][j] + 1).min(d[i][j - 1] + 1);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::{Errors, edit_distance, nearest};

    #[test]
    fn nearest_names_are_close_and_not_rewrites() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "ab"), 2);
        assert_eq!(edit_distance("raod", "road"), 1);
        assert_eq!(nearest("raod", ["road", "y"]), Some("road"));
        assert_eq!(nearest("levr", ["lever", "m", "k"]), Some("lever"));
        assert_eq!(
            nearest("stiffnes", ["stiffness", "mass"]),
            Some("stiffness")
        );
        // one character replaced whole, or a name of one character: no hint
        assert_eq!(nearest("z", ["x", "m"]), None);
        assert_eq!(nearest("k9", ["k", "m"]), None);
        assert_eq!(nearest("lr", ["m", "j", "k"]), None);
        // ties by name, whatever the order given
        assert_eq!(nearest("lr", ["lf", "kr"]), Some("kr"));
        assert_eq!(nearest("lr", ["kr", "lf"]), Some("kr"));
        // too far
        assert_eq!(nearest("damping", ["stiffness"]), None);
    }
    use proc_macro2::Span;

    #[test]
    fn errors_combine_in_order() {
        let mut errors = Errors::default();
        assert!(errors.count() == 0);
        errors.at_span(Span::call_site(), "first");
        errors.at(&quote::quote!(x), "second");
        assert_eq!(errors.count(), 2);
        let all: Vec<String> = errors
            .finish()
            .err()
            .into_iter()
            .flat_map(|e| e.into_iter().map(|e| e.to_string()).collect::<Vec<_>>())
            .collect();
        assert_eq!(all, ["first", "second"]);
    }
}
