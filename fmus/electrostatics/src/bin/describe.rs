//! Prints modelDescription.xml (no argument), documentation (`--html`) or
//! the native fmpy reference run (`--reference`) of the electrostatics FMU.

fn main() {
    fmu_glue::describe_main::<fmu_electrostatics::ElectrostaticsUnit>(
        "electrostatics",
        fmu_electrostatics::fmpy_scenario,
    );
}
