//! The reference `Decay` unit as an FMU shared library (packaged by
//! `cargo xtask fmus` into target/fmus/decay.fmu).

fmu_glue::export_fmu!(fmu_glue::reference::Decay);
