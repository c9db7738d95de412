//! The tribocharge field FMU's shared library: the 75 fmi3 functions.

fmu_glue::export_fmu!(fmu_tribocharge_field::TribochargeFieldUnit);
