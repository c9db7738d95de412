//! The committed regression reference (tests/data/cfd_in.csv and
//! cfd_ref.csv) is reproduced by a native run of the fixed scenario,
//! within its stated tolerance (`fmu_cfd::reference_scenario`). A change that
//! moves it regenerates it with `cargo xtask references` in the same commit
//! and says why (docs/regression-references.md).

fmu_glue::reference_test!(fmu_cfd::CfdUnit, "cfd", fmu_cfd::reference_scenario);
