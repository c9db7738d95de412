//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the regression reference (`--write-reference DIR`, `--tolerance`) of the tribocharging FMU.

fn main() {
    fmu_glue::describe_main::<fmu_tribocharging::TribochargingUnit>(
        "tribocharging",
        fmu_tribocharging::reference_scenario,
    );
}
