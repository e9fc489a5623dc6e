#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub use lumped_fixed as fixed;
pub use lumped_macros::model;
// With the cargo feature `plot` this carries `lumped::plot` (the runtime's
// `plot` module): the examples and tests get it through the dev-dependency on
// `lumped-model` with that feature, a user's build only through `plot`.
pub use lumped_model::*;
pub use nalgebra;

// The code `model!` generates names `::lumped::...`; this lets the crate's own models use it.
extern crate self as lumped;

pub mod models;

/// Items used by the code that `model!` generates. Not part of the public API.
#[doc(hidden)]
pub mod __private {
    pub use lumped_model;
    pub use lumped_model::__private::dynamic;
    pub use nalgebra;
}

/// The user guide: each page is also doc-tested. Start with [`start`](guide::start).
pub mod guide {
    #[doc = include_str!("../docs/start.md")]
    pub mod start {}
    #[doc = include_str!("../docs/dsl.md")]
    pub mod dsl {}
    #[doc = include_str!("../docs/theory.md")]
    pub mod theory {}
    #[doc = include_str!("../docs/validation.md")]
    pub mod validation {}
    #[doc = include_str!("../docs/performance.md")]
    pub mod performance {}
    #[doc = include_str!("../docs/comfort.md")]
    pub mod comfort {}
    #[doc = include_str!("../docs/architecture.md")]
    pub mod architecture {}
    #[doc = include_str!("../docs/reliability.md")]
    pub mod reliability {}
    #[doc = include_str!("../docs/fixed.md")]
    pub mod fixed {}
}
