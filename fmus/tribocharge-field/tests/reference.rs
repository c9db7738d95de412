//! The committed regression reference (tests/data/tribocharge_field_in.csv and
//! tribocharge_field_ref.csv) is reproduced by a native run of the fixed scenario,
//! within its stated tolerance (`fmu_tribocharge_field::reference_scenario`). A change that
//! moves it regenerates it with `cargo xtask references` in the same commit
//! and says why (docs/regression-references.md).

fmu_glue::reference_test!(
    fmu_tribocharge_field::TribochargeFieldUnit,
    "tribocharge_field",
    fmu_tribocharge_field::reference_scenario
);
