//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the native fmpy reference run (`--reference`) of the CFD FMU.

fn main() {
    fmu_glue::describe_main::<fmu_cfd::CfdUnit>("cfd", fmu_cfd::fmpy_scenario);
}
