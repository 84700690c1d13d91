//! # rbd-cli
//!
//! The `rbd-sim` command line as a library: the argument structs and the work of every
//! subcommand ([`commands`]), and the benchmarks behind `rbd-sim bench` ([`mod@bench`],
//! [`scaling`]). The binary (`src/main.rs`) parses the arguments, calls one function here and
//! prints its error on one line. Messages are formatted here and nowhere below.

#![warn(missing_docs)]

pub mod bench;
pub mod commands;
pub mod scaling;
