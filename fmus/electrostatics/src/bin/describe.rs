//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the regression reference (`--write-reference DIR`, `--tolerance`) of the electrostatics FMU.

fn main() {
    fmu_glue::describe_main::<fmu_electrostatics::ElectrostaticsUnit>(
        "electrostatics",
        fmu_electrostatics::reference_scenario,
    );
}
