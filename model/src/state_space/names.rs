//! Signal names carried by a [`StateSpace`](crate::StateSpace): one per
//! state, input and output.
//!
//! Defaults are `x0, x1, ...`, `u0, u1, ...`, `y0, y1, ...` (python-control
//! writes `x[0]`; brackets are avoided here so that a name is also a valid
//! identifier-like label in plots and CSV headers). Names are unique within
//! each of the three lists.

use crate::{Error, Result};

/// The three name lists of a system.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Names {
    pub(crate) states: Vec<String>,
    pub(crate) inputs: Vec<String>,
    pub(crate) outputs: Vec<String>,
}

impl Names {
    /// Default names for `n` states, `m` inputs and `p` outputs.
    pub(crate) fn generated(n: usize, m: usize, p: usize) -> Self {
        Self {
            states: numbered("x", n),
            inputs: numbered("u", m),
            outputs: numbered("y", p),
        }
    }
}

/// `prefix0, prefix1, ...`, `len` of them.
pub(crate) fn numbered(prefix: &str, len: usize) -> Vec<String> {
    (0..len).map(|i| format!("{prefix}{i}")).collect()
}

/// The position of `name` in `names`, or [`Error::UnknownName`] listing the known ones.
pub(crate) fn position<S: AsRef<str>>(
    kind: &'static str,
    names: &[S],
    name: &str,
) -> Result<usize> {
    names
        .iter()
        .position(|n| n.as_ref() == name)
        .ok_or_else(|| Error::UnknownName {
            kind,
            name: name.to_owned(),
            known: names.iter().map(|n| n.as_ref().to_owned()).collect(),
        })
}

/// The positions of every name of `wanted` in `names`, in the order asked.
pub(crate) fn positions(
    kind: &'static str,
    names: &[String],
    wanted: &[&str],
) -> Result<Vec<usize>> {
    wanted.iter().map(|w| position(kind, names, w)).collect()
}

/// The names at `indices`, a repeated index giving `name#2`, `name#3`, ...
/// for its second, third, ... occurrence so that the list stays unique.
pub(crate) fn picked(names: &[String], indices: &[usize]) -> Vec<String> {
    indices
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let earlier = indices[..k].iter().filter(|&&j| j == i).count();
            if earlier == 0 {
                names[i].clone()
            } else {
                format!("{}#{}", names[i], earlier + 1)
            }
        })
        .collect()
}

/// The first name that occurs twice in `names`.
pub(crate) fn first_duplicate<S: AsRef<str>>(names: &[S]) -> Option<&str> {
    names
        .iter()
        .enumerate()
        .find(|(i, a)| names[..*i].iter().any(|b| b.as_ref() == a.as_ref()))
        .map(|(_, a)| a.as_ref())
}

/// Fails with [`Error::InvalidArgument`] unless `names` has `expected`
/// entries.
pub(crate) fn length(what: &'static str, names: &[String], expected: usize) -> Result<()> {
    if names.len() == expected {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            name: what,
            reason: format!(
                "{} names for {expected} signals (a matrix was edited without renaming?)",
                names.len()
            ),
        })
    }
}

/// Fails with [`Error::InvalidArgument`] unless `names` has `expected`
/// entries, all distinct (the check shared with second-order models).
pub(crate) use crate::second_order::checked::names as check;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeated_picks_get_numbered_copies() {
        let names = numbered("u", 2);
        assert_eq!(picked(&names, &[1, 0, 1, 1]), ["u1", "u0", "u1#2", "u1#3"]);
        assert_eq!(first_duplicate(&["a", "b", "a"]), Some("a"));
        assert_eq!(first_duplicate(&["a", "b"]), None);
    }
}
