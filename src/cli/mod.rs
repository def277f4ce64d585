//! The `cspace` command line: one module per subcommand.

pub mod args;
pub mod bench;
pub mod check;
pub mod common;
pub mod compare;
pub mod demo;
pub mod error;
#[cfg(feature = "gui")]
pub mod explore;
pub mod map;
pub mod maps;
pub mod memory;
pub mod output;
pub mod plan;
pub mod progress;
pub mod request;
pub mod show;
pub mod study;
pub mod trajectory;
