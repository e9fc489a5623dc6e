//! The crew-seat designs moved to `lumped::models::paper_seat`; this file
//! remains for `examples/comfort` and `tests/comfort_vehicle.rs`, which
//! include it with `#[path]` (they may use `lumped::models::paper_seat`
//! directly and this file can go).

#![allow(unused_imports)]

pub use lumped::models::paper_seat::*;
