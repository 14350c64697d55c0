//! The FMI 2.0 front end: its C types, the bodies of its 44 functions and their export.

pub mod entry;
pub mod types;
pub mod xml;

/// Exports the FMI 2.0 functions of both interfaces for a [`crate::Model`] (a Model Exchange function of
/// a Co-Simulation-only model returns fmi2Error: no instance of it is ever in Model Exchange). Invoke it once, in the cdylib of
/// one FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case)]
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::boundary as b;
            use $crate::fmi2::entry as e;
            use $crate::fmi2::types::*;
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
                unsafe { b::set_debug_logging::<M>(c, "fmi2SetDebugLogging", on != FMI2_FALSE, n, cats) }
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
                let expected = $crate::description::token::<M>;
                unsafe {
                    e::instantiate::<M>(expected, name, fmu_type, guid, resources, functions, visible, logging_on)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { b::free_instance::<M>(c) }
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
                unsafe {
                    b::setup_experiment::<M>(
                        c,
                        "fmi2SetupExperiment",
                        (tol_defined != FMI2_FALSE).then_some(tol),
                        start,
                        (stop_defined != FMI2_FALSE).then_some(stop),
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::enter_initialization_mode::<M>(c, "fmi2EnterInitializationMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::exit_initialization_mode::<M>(c, "fmi2ExitInitializationMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::terminate::<M>(c, "fmi2Terminate") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::reset::<M>(c, "fmi2Reset") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { e::get_real::<M>(c, "fmi2GetReal", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { e::get_integer::<M>(c, "fmi2GetInteger", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::get_boolean::<M>(c, "fmi2GetBoolean", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::get_string::<M>(c, "fmi2GetString", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { e::set_real::<M>(c, "fmi2SetReal", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { e::set_integer::<M>(c, "fmi2SetInteger", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { e::set_boolean::<M>(c, "fmi2SetBoolean", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { e::set_string::<M>(c, "fmi2SetString", vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { b::get_fmu_state::<M>(c, "fmi2GetFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, s: Fmi2FmuState) -> Fmi2Status {
                unsafe { b::set_fmu_state::<M>(c, "fmi2SetFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, s: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { b::free_fmu_state::<M>(c, "fmi2FreeFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { b::serialized_fmu_state_size::<M>(c, "fmi2SerializedFMUstateSize", s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { b::serialize_fmu_state::<M>(c, "fmi2SerializeFMUstate", s, bytes.cast(), size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { b::deserialize_fmu_state::<M>(c, "fmi2DeSerializeFMUstate", bytes.cast(), size, s) }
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
                    b::get_partial_derivatives::<M>(
                        c,
                        "fmi2GetDirectionalDerivative",
                        b::Product::Directional,
                        b::Partials {
                            unknowns,
                            n_unknowns,
                            knowns,
                            n_knowns,
                            seed: dv_known,
                            n_seed: n_knowns,
                            out: dv_unknown,
                            n_out: n_unknowns,
                        },
                    )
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
                    b::unsupported::<M>(
                        c,
                        "fmi2SetRealInputDerivatives",
                        &$crate::capabilities::INTERPOLATE_INPUTS.refusal(&e::DIALECT),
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
                unsafe {
                    b::unsupported::<M>(
                        c,
                        "fmi2GetRealOutputDerivatives",
                        &$crate::capabilities::MAX_OUTPUT_DERIVATIVE_ORDER.refusal(&e::DIALECT),
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: f64,
                h: f64,
                _no_set_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { b::do_step::<M>(c, "fmi2DoStep", t, h) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    b::unsupported::<M>(
                        c,
                        "fmi2CancelStep",
                        &$crate::capabilities::RUN_ASYNCHRONOUSLY.refusal(&e::DIALECT),
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::enter_event_mode::<M>(c, "fmi2EnterEventMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
                unsafe { e::new_discrete_states::<M>(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { b::enter_continuous_time_mode::<M>(c, "fmi2EnterContinuousTimeMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                _no_set_prior: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    b::completed_integrator_step::<M, Fmi2Boolean>(
                        c,
                        "fmi2CompletedIntegratorStep",
                        enter_event_mode,
                        terminate_simulation,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
                unsafe { b::set_time::<M>(c, "fmi2SetTime", time) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { b::set_continuous_states::<M>(c, "fmi2SetContinuousStates", x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: Fmi2Component, dx: *mut Fmi2Real, nx: usize) -> Fmi2Status {
                unsafe { b::get_derivatives::<M>(c, "fmi2GetDerivatives", dx, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                z: *mut Fmi2Real,
                ni: usize,
            ) -> Fmi2Status {
                unsafe { b::get_event_indicators::<M>(c, "fmi2GetEventIndicators", z, ni) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe { b::get_continuous_states::<M>(c, "fmi2GetContinuousStates", x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x_nominal: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                unsafe {
                    b::get_nominals_of_continuous_states::<M>(c, "fmi2GetNominalsOfContinuousStates", x_nominal, nx)
                }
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
