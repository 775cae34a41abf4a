//! The command line: arguments, commands and progress reporting of the `monolayer` binary.

pub mod args;
pub mod commands;
pub mod progress;
