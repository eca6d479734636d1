//! Why a call of the glue failed, before it is put in words.
//!
//! The core's errors name parameters by their keys ([`rtoc::ParamError`]:
//! the core's names, which are the translational FMUs' variable names). A
//! [`Failure`] keeps them so, and each FMU renders it in its own names when
//! it hands it to the FMI layer: the translational FMUs with the keys as
//! they are, the rotational twins through their mapping
//! ([`crate::rotational`]). No message is patched after it is written.

use fmi_runtime::ModelError;
use rtoc::ParamError;
use rtoc::control::controller::InputError;
use rtoc::plant::StepError;

/// A failure of the glue: a parameter or input by its keys, or a message
/// that names no variable. Boxed: the calls' results stay one word wide on
/// the paths that succeed.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure(Box<Kind>);

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    /// An invalid parameter or input.
    Param(ParamError),
    /// A message in words that name no variable (the integrator's, for one).
    Message(String),
}

impl Failure {
    /// The failure in words, each key named by `name`.
    pub fn render(&self, name: impl Fn(&'static str) -> &'static str) -> ModelError {
        match &*self.0 {
            Kind::Param(e) => ModelError::new(e.render(name)),
            Kind::Message(m) => ModelError::new(m.clone()),
        }
    }

    /// The failure in the core's names, those of the translational FMUs.
    pub fn translational(self) -> ModelError {
        self.render(|key| key)
    }
}

impl From<ParamError> for Failure {
    fn from(e: ParamError) -> Self {
        Self(Box::new(Kind::Param(e)))
    }
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Self {
        e.0.into()
    }
}

impl From<StepError> for Failure {
    fn from(e: StepError) -> Self {
        match e.as_param() {
            Some(p) => p.into(),
            None => Self(Box::new(Kind::Message(e.to_string()))),
        }
    }
}

/// The calls of an FMU's model that can fail, failing with keyed
/// [`Failure`]s: the glue of both FMUs. Each FMI model built on it (the
/// FMU's own, [`translational_calls!`](crate::translational_calls), and its rotational twin's,
/// [`crate::rotational::Rotational`]) renders them in its own names.
pub trait Keyed: fmi_runtime::Model {
    /// [`Model::initialize`](fmi_runtime::Model::initialize), failing by keys.
    fn initialize_keyed(
        v: &fmi_runtime::Values,
        experiment: &fmi_runtime::Experiment,
        log: &fmi_runtime::Logger,
    ) -> Result<Self, Failure>;

    /// [`Model::restore`](fmi_runtime::Model::restore), failing by keys.
    fn restore_keyed(
        v: &fmi_runtime::Values,
        experiment: &fmi_runtime::Experiment,
        memory: Self::Memory,
        log: &fmi_runtime::Logger,
    ) -> Result<Self, Failure>;

    /// [`Model::calculate_outputs`](fmi_runtime::Model::calculate_outputs),
    /// failing by keys.
    fn calculate_outputs_keyed(
        &mut self,
        v: &mut fmi_runtime::Values,
        time: f64,
        log: &fmi_runtime::Logger,
    ) -> Result<(), Failure>;

    /// [`Model::do_step`](fmi_runtime::Model::do_step), failing by keys.
    fn do_step_keyed(
        &mut self,
        v: &mut fmi_runtime::Values,
        time: f64,
        step: f64,
        log: &fmi_runtime::Logger,
    ) -> Result<(), Failure>;
}

/// Inside `impl Model for M` of a [`Keyed`] model `M`: the four calls that
/// can fail, their failures in the core's names (the translational FMU's).
#[macro_export]
macro_rules! translational_calls {
    () => {
        fn initialize(
            v: &fmi_runtime::Values,
            experiment: &fmi_runtime::Experiment,
            log: &fmi_runtime::Logger,
        ) -> Result<Self, fmi_runtime::ModelError> {
            <Self as $crate::failure::Keyed>::initialize_keyed(v, experiment, log)
                .map_err($crate::failure::Failure::translational)
        }

        fn restore(
            v: &fmi_runtime::Values,
            experiment: &fmi_runtime::Experiment,
            memory: Self::Memory,
            log: &fmi_runtime::Logger,
        ) -> Result<Self, fmi_runtime::ModelError> {
            <Self as $crate::failure::Keyed>::restore_keyed(v, experiment, memory, log)
                .map_err($crate::failure::Failure::translational)
        }

        #[inline]
        fn calculate_outputs(
            &mut self,
            v: &mut fmi_runtime::Values,
            time: f64,
            log: &fmi_runtime::Logger,
        ) -> Result<(), fmi_runtime::ModelError> {
            <Self as $crate::failure::Keyed>::calculate_outputs_keyed(self, v, time, log)
                .map_err($crate::failure::Failure::translational)
        }

        #[inline]
        fn do_step(
            &mut self,
            v: &mut fmi_runtime::Values,
            time: f64,
            step: f64,
            log: &fmi_runtime::Logger,
        ) -> Result<(), fmi_runtime::ModelError> {
            <Self as $crate::failure::Keyed>::do_step_keyed(self, v, time, step, log)
                .map_err($crate::failure::Failure::translational)
        }
    };
}
