//! cspace-collision's integration tests, one binary: a module per suite
//! (`cargo test -p cspace-collide --test integration MODULE::`).

mod depth;
mod edge_cases;
mod many_obstacles;
mod properties;
mod small_worlds;
