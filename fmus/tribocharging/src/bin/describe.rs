//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the native fmpy reference run (`--reference`) of the tribocharging FMU.

fn main() {
    fmu_glue::describe_main::<fmu_tribocharging::TribochargingUnit>(
        "tribocharging",
        fmu_tribocharging::fmpy_scenario,
    );
}
