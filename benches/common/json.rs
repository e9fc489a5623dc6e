//! Minimal JSON writing for the comparison harness (no serde in the facade's
//! dev-dependencies; the output is a handful of numbers and strings).

/// A finite number as JSON (non-finite numbers become `null`).
pub fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".to_owned()
    }
}

/// A string literal (the harness only writes plain ASCII names).
pub fn string(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// An array of numbers.
pub fn nums<I: IntoIterator<Item = f64>>(xs: I) -> String {
    let items: Vec<String> = xs.into_iter().map(num).collect();
    format!("[{}]", items.join(","))
}

/// An object from `(key, already-encoded value)` pairs.
pub fn object(fields: &[(&str, String)]) -> String {
    let items: Vec<String> = fields
        .iter()
        .map(|(k, v)| format!("{}:{v}", string(k)))
        .collect();
    format!("{{{}}}", items.join(","))
}
