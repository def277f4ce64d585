//! cspace-scene's integration tests, one binary: a module per suite
//! (`cargo test -p cspace-scene --test integration MODULE::`).

mod bad_inputs;
mod occupancy;
mod roundtrip;
mod scenes;
mod seed;
