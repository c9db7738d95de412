//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the regression reference (`--write-reference DIR`, `--tolerance`) of the tribocharge field FMU.

fn main() {
    fmu_glue::describe_main::<fmu_tribocharge_field::TribochargeFieldUnit>(
        "tribocharge_field",
        fmu_tribocharge_field::reference_scenario,
    );
}
