//! The `TimeOptimalControllerRotational` FMU: the rotational twin of `TimeOptimalController`, the
//! shared library importers load.
//!
//! The FMI 2.0 front (`fmi-runtime`'s `fmi2`) instantiated for the controller model behind
//! its rotational table (`rtoc_fmus::rotational`); `cargo xtask build`
//! packages it as `TimeOptimalControllerRotational.fmu`.

fmi_runtime::export_fmi2!(rtoc_fmus::rotational::ControllerRotational);
