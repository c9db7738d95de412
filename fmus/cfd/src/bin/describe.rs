//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the regression reference (`--write-reference DIR`, `--tolerance`) of the CFD FMU.

fn main() {
    fmu_glue::describe_main::<fmu_cfd::CfdUnit>("cfd", fmu_cfd::reference_scenario);
}
