//! The integration tests, one module per subject, in one test binary: one link of the library
//! instead of one per file, and the two test threads keep both cores busy while the long claims
//! runs finish. The SIMD-level comparison (`tests/simd_levels.rs`) is its own binary because the
//! level it sets is global to the process.
//!
//! Run one subject with `cargo test --release --test suite claims::`.

#[path = "../common/mod.rs"]
mod common;

mod bad_input;
mod claims;
mod cluster;
mod cost;
mod disordered;
mod dynamics;
mod exact;
mod figures;
mod gradients;
mod hard_cases;
mod linear_response;
mod mechanics;
mod optional_terms;
mod properties;
mod scenes;
mod state_files;
mod topology;
