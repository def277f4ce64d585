//! The cspace package's integration tests, one binary (linking the workspace once): a module per
//! suite. Run one suite with `cargo test --release --test integration fuzz::` (its module name).

mod bad_scenes;
mod bounds;
mod cli_bench;
mod cli_check;
mod cli_outputs;
mod cli_study;
mod common;
mod edge_cases;
mod every_scene;
mod figures;
mod fuzz;
// Interrupts at chosen points need the binary's signal hook.
#[cfg(feature = "test-hooks")]
mod interrupt;
mod npy;
mod output_paths;
mod pass_through;
mod planning;
mod unused_options;
