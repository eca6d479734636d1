//! The `RandomFrictionPlant` FMU: the shared library importers load.
//!
//! All of it is the FMI 2.0 front (`fmi-runtime`'s `fmi2`) instantiated for the plant model;
//! `cargo xtask build` packages it as `RandomFrictionPlant.fmu`.

fmi_runtime::export_fmi2!(rtoc_fmus::plant::Plant);
