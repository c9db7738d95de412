//! FMI 3.0 Co-Simulation FMU of the tribocharging unit.
