//! The `TimeOptimalController` FMU for FMI 3.0: the shared library FMI 3.0
//! importers load.
//!
//! All of it is the FMI 3.0 front of the layer (`fmi-runtime`'s `fmi3`)
//! instantiated for the controller model; `cargo xtask build` packages it
//! as `fmi3/TimeOptimalController.fmu`.

fmi_runtime::export_fmi3!(rtoc_fmus::controller::Controller);
