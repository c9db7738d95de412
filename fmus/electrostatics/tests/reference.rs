//! The committed regression reference (tests/data/electrostatics_in.csv and
//! electrostatics_ref.csv) is reproduced by a native run of the fixed scenario,
//! within its stated tolerance (`fmu_electrostatics::reference_scenario`). A change that
//! moves it regenerates it with `cargo xtask references` in the same commit
//! and says why (docs/regression-references.md).

fmu_glue::reference_test!(
    fmu_electrostatics::ElectrostaticsUnit,
    "electrostatics",
    fmu_electrostatics::reference_scenario
);
