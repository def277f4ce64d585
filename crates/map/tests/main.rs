//! cspace-map's integration tests, one binary: a module per suite
//! (`cargo test -p cspace-map --test integration MODULE::`).

mod common;
mod cspace;
mod sweep;
mod task;
