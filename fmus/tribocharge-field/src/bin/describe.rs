//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the native fmpy reference run (`--reference`) of the tribocharge field FMU.

fn main() {
    fmu_glue::describe_main::<fmu_tribocharge_field::TribochargeFieldUnit>(
        "tribocharge_field",
        fmu_tribocharge_field::fmpy_scenario,
    );
}
