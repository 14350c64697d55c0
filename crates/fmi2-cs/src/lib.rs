//! A generic FMI 2.0 export layer: Co-Simulation, and Model Exchange for models that provide it.
//!
//! A model implements [`Model`] (its variable table, getters and setters, initialization and
//! `do_step`; for Model Exchange its state derivatives, event indicators and discrete update);
//! [`export_fmi2!`] then generates the 44 `fmi2*` functions of an FMI 2.0 FMU over it, and
//! [`xml::model_description`] writes its modelDescription.xml. The layer owns everything the
//! standard asks of an FMU and nothing about the model:
//!
//! - the call-sequence state machines of both interfaces in one allowed-state table
//!   (`instance`): a call in the wrong state (or of the other interface), an unknown value
//!   reference, a variable that may not be set now, a non-finite Real, a step that does not start
//!   at the FMU's time, or a non-positive step size is refused with fmi2Error and a message, and
//!   has no effect;
//! - pointer checks and `catch_unwind` at every entry point (`entry`): no panic crosses the C ABI;
//! - logging with declared categories through the host's logger, always as `"%s"` + message, and
//!   folding of the statuses reported in a call into its return value (`log`);
//! - FMU states: snapshots owned by the instance, and a versioned, length- and checksum-guarded
//!   serialized form that restores in a fresh process (`state`);
//! - no process-wide mutable state: instances are independent and may live on different threads.

pub mod entry;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;
pub mod types;
pub mod xml;

pub use instance::Named;
pub use log::Log;
pub use model::{
    Causality, EnumItem, EventUpdate, Experiment, Initial, InstantiateContext, Interface, Model, ModelInfo, StepError,
    Unit, VarType, Variability, Variable,
};
pub use types::Fmi2Status;

/// Exports the FMI 2.0 functions of both interfaces for a [`Model`] (a Model Exchange function of
/// a Co-Simulation-only model returns fmi2Error: no instance of it is ever in Model Exchange). Invoke it once, in the cdylib of
/// one FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case)]
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::entry as e;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                TYPES_PLATFORM.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                FMI_VERSION.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                fmu_type: c_int,
                guid: Fmi2String,
                resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { e::instantiate::<M>(name, fmu_type, guid, resources, functions, visible, logging_on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { e::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tol_defined: Fmi2Boolean,
                tol: f64,
                start: f64,
                stop_defined: Fmi2Boolean,
                stop: f64,
            ) -> Fmi2Status {
                unsafe { e::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { e::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { e::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { e::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { e::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { e::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
                unsafe { e::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { e::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { e::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { e::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { e::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                unknowns: *const Fmi2ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi2ValueReference,
                n_knowns: usize,
                dv_known: *const Fmi2Real,
                dv_unknown: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    e::get_directional_derivative::<M>(c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _value: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    e::unsupported::<M>(
                        c,
                        "fmi2SetRealInputDerivatives",
                        "canInterpolateInputs is false; inputs are held constant over a step",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _value: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { e::unsupported::<M>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: f64,
                h: f64,
                no_set_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::do_step::<M>(c, t, h, no_set_prior) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    e::unsupported::<M>(
                        c,
                        "fmi2CancelStep",
                        "fmi2DoStep always completes before it returns (canRunAsynchronuously is false)",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::enter_event_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
                unsafe { e::new_discrete_states::<M>(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { e::enter_continuous_time_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                no_set_prior: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate_simulation) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
                unsafe { e::set_time::<M>(c, time) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { e::set_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: Fmi2Component, dx: *mut Fmi2Real, nx: usize) -> Fmi2Status {
                unsafe { e::get_derivatives::<M>(c, dx, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                z: *mut Fmi2Real,
                ni: usize,
            ) -> Fmi2Status {
                unsafe { e::get_event_indicators::<M>(c, z, ni) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { e::get_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x_nominal: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { e::get_nominals_of_continuous_states::<M>(c, x_nominal, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, v: *mut c_int) -> Fmi2Status {
                unsafe { e::get_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, v: *mut Fmi2Real) -> Fmi2Status {
                unsafe { e::get_real_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: c_int,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { e::get_integer_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: c_int,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::get_boolean_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: c_int,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::get_string_status::<M>(c, kind, v) }
            }
        }
    };
}
