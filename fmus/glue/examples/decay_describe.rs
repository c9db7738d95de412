//! Prints the modelDescription.xml (or `--html` documentation, or the
//! `--write-reference DIR` regression reference) of the reference `Decay` FMU.

fn main() {
    fmu_glue::describe_main::<fmu_glue::reference::Decay>(
        "decay",
        fmu_glue::reference::reference_scenario,
    );
}
