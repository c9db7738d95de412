//! Prints the modelDescription.xml of the reference `Decay` FMU.

fn main() {
    fmu_glue::describe_main::<fmu_glue::reference::Decay>("decay");
}
