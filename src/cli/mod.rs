//! One file per subcommand.

pub mod check;
pub mod demo;
pub mod fit_kinetics;
pub mod run;
pub mod umf;
