//! One file per subcommand; [`output`] carries everything they print.

#[macro_use]
pub mod output;

pub mod check;
pub mod demo;
pub mod fit_kinetics;
pub mod manifest;
pub mod process_time;
pub mod run;
pub mod umf;
