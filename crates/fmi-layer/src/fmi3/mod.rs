//! The FMI 3.0 front end: its C types, the bodies of the functions it does not share with FMI 2.0
//! and their export.

pub mod entry;
pub mod types;
pub mod xml;

/// Exports the FMI 3.0 functions of Co-Simulation and Model Exchange for a [`crate::Model`], beside
/// `export_fmi2!`'s in the same library (their names differ): the FMI 3.0 FMU packs the same
/// binary. A Model Exchange function of a Co-Simulation-only model returns fmi3Error, and so does
/// every function of what the FMU does not provide (Scheduled Execution, clocks, configuration
/// mode, intermediate updates, output derivatives), with the reason.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::{c_char, c_void};
            use $crate::boundary as b;
            use $crate::fmi3::entry as e;
            use $crate::fmi3::types::*;
            use $crate::model::Interface;
            type M = $model;
            type I = Fmi3Instance;
            type Vr = *const Fmi3ValueReference;

            $crate::fmi3_other_types! {
                fmi3GetFloat32, fmi3SetFloat32, "Float32";
                fmi3GetInt8, fmi3SetInt8, "Int8";
                fmi3GetUInt8, fmi3SetUInt8, "UInt8";
                fmi3GetInt16, fmi3SetInt16, "Int16";
                fmi3GetUInt16, fmi3SetUInt16, "UInt16";
                fmi3GetUInt32, fmi3SetUInt32, "UInt32";
                fmi3GetUInt64, fmi3SetUInt64, "UInt64";
                fmi3GetBinary, fmi3SetBinary, "Binary";
            }

            $crate::fmi3_unsupported! {
                fmi3GetNumberOfVariableDependencies: "variable dependencies are declared in modelDescription.xml's ModelStructure";
                fmi3GetVariableDependencies: "variable dependencies are declared in modelDescription.xml's ModelStructure";
                fmi3EnterConfigurationMode: "this FMU has no structural parameters";
                fmi3ExitConfigurationMode: "this FMU has no structural parameters";
                fmi3GetClock: "this FMU has no clocks";
                fmi3SetClock: "this FMU has no clocks";
                fmi3GetIntervalDecimal: "this FMU has no clocks";
                fmi3GetIntervalFraction: "this FMU has no clocks";
                fmi3GetShiftDecimal: "this FMU has no clocks";
                fmi3GetShiftFraction: "this FMU has no clocks";
                fmi3SetIntervalDecimal: "this FMU has no clocks";
                fmi3SetIntervalFraction: "this FMU has no clocks";
                fmi3SetShiftDecimal: "this FMU has no clocks";
                fmi3SetShiftFraction: "this FMU has no clocks";
                fmi3EvaluateDiscreteStates: &$crate::capabilities::EVALUATE_DISCRETE_STATES.refusal(&e::DIALECT);
                fmi3EnterStepMode: &$crate::capabilities::HAS_EVENT_MODE.refusal(&e::DIALECT);
                fmi3GetOutputDerivatives: &$crate::capabilities::MAX_OUTPUT_DERIVATIVE_ORDER.refusal(&e::DIALECT);
                fmi3ActivateModelPartition: "this FMU has no Scheduled Execution interface";
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                FMI_VERSION.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: I,
                on: Fmi3Boolean,
                n: usize,
                cats: *const Fmi3String,
            ) -> Fmi3Status {
                unsafe { b::set_debug_logging::<M>(c, "fmi3SetDebugLogging", on != FMI3_FALSE, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessage>,
            ) -> I {
                let f = "fmi3InstantiateModelExchange";
                unsafe { e::instantiate::<M>($crate::description::token::<M>, f, Interface::ModelExchange, name, token, resources, logging_on, false, env, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                _early_return_allowed: Fmi3Boolean,
                _required_intermediate: *const Fmi3ValueReference,
                _n_required_intermediate: usize,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessage>,
                _intermediate_update: Option<Fmi3IntermediateUpdate>,
            ) -> I {
                let (f, events) = ("fmi3InstantiateCoSimulation", event_mode_used != FMI3_FALSE);
                unsafe { e::instantiate::<M>($crate::description::token::<M>, f, Interface::CoSimulation, name, token, resources, logging_on, events, env, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                _logging_on: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessage>,
            ) -> I {
                if let Some(log) = log {
                    let message = c"fmi3InstantiateScheduledExecution: this FMU has no Scheduled Execution interface";
                    unsafe { log(env, Fmi3Status::Error as i32, c"logStatusError".as_ptr(), message.as_ptr()) };
                }
                std::ptr::null_mut()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: I) {
                unsafe { b::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: I,
                tol_defined: Fmi3Boolean,
                tol: f64,
                start: f64,
                stop_defined: Fmi3Boolean,
                stop: f64,
            ) -> Fmi3Status {
                unsafe { e::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: I) -> Fmi3Status {
                unsafe { b::exit_initialization_mode::<M>(c, "fmi3ExitInitializationMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: I) -> Fmi3Status {
                unsafe { b::enter_event_mode::<M>(c, "fmi3EnterEventMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: I) -> Fmi3Status {
                unsafe { b::terminate::<M>(c, "fmi3Terminate") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: I) -> Fmi3Status {
                unsafe { b::reset::<M>(c, "fmi3Reset") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(c: I, vr: Vr, nvr: usize, v: *mut f64, nv: usize) -> Fmi3Status {
                unsafe { e::get_float64::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(c: I, vr: Vr, nvr: usize, v: *const f64, nv: usize) -> Fmi3Status {
                unsafe { e::set_float64::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(c: I, vr: Vr, nvr: usize, v: *mut i32, nv: usize) -> Fmi3Status {
                unsafe { e::get_int32::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(c: I, vr: Vr, nvr: usize, v: *const i32, nv: usize) -> Fmi3Status {
                unsafe { e::set_int32::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt64(c: I, vr: Vr, nvr: usize, v: *mut i64, nv: usize) -> Fmi3Status {
                unsafe { e::get_int64::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt64(c: I, vr: Vr, nvr: usize, v: *const i64, nv: usize) -> Fmi3Status {
                unsafe { e::set_int64::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: I,
                vr: Vr,
                nvr: usize,
                v: *mut Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { e::get_boolean::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: I,
                vr: Vr,
                nvr: usize,
                v: *const Fmi3Boolean,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { e::set_boolean::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(c: I, vr: Vr, nvr: usize, v: *mut Fmi3String, nv: usize) -> Fmi3Status {
                unsafe { e::get_string::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                c: I,
                vr: Vr,
                nvr: usize,
                v: *const Fmi3String,
                nv: usize,
            ) -> Fmi3Status {
                unsafe { e::set_string::<M>(c, vr, nvr, v, nv) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(c: I, s: *mut Fmi3FmuState) -> Fmi3Status {
                unsafe { b::get_fmu_state::<M>(c, "fmi3GetFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(c: I, s: Fmi3FmuState) -> Fmi3Status {
                unsafe { b::set_fmu_state::<M>(c, "fmi3SetFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: I, s: *mut Fmi3FmuState) -> Fmi3Status {
                unsafe { b::free_fmu_state::<M>(c, "fmi3FreeFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: I, s: Fmi3FmuState, size: *mut usize) -> Fmi3Status {
                unsafe { b::serialized_fmu_state_size::<M>(c, "fmi3SerializedFMUStateSize", s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: I,
                s: Fmi3FmuState,
                bytes: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status {
                unsafe { b::serialize_fmu_state::<M>(c, "fmi3SerializeFMUState", s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: I,
                bytes: *const Fmi3Byte,
                size: usize,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                unsafe { b::deserialize_fmu_state::<M>(c, "fmi3DeserializeFMUState", bytes, size, s) }
            }
            $crate::fmi3_partials! {
                fmi3GetDirectionalDerivative: Directional;
                fmi3GetAdjointDerivative: Adjoint;
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: I,
                needs_update: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean,
                values_changed: *mut Fmi3Boolean,
                next_defined: *mut Fmi3Boolean,
                next: *mut f64,
            ) -> Fmi3Status {
                unsafe {
                    e::update_discrete_states::<M>(c, needs_update, terminate, nominals_changed, values_changed, next_defined, next)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: I) -> Fmi3Status {
                unsafe { b::enter_continuous_time_mode::<M>(c, "fmi3EnterContinuousTimeMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: I,
                _no_set_prior: Fmi3Boolean,
                enter_event_mode: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                unsafe { b::completed_integrator_step::<M, Fmi3Boolean>(c, "fmi3CompletedIntegratorStep", enter_event_mode, terminate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(c: I, time: f64) -> Fmi3Status {
                unsafe { b::set_time::<M>(c, "fmi3SetTime", time) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: I, x: *const f64, nx: usize) -> Fmi3Status {
                unsafe { b::set_continuous_states::<M>(c, "fmi3SetContinuousStates", x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: I, dx: *mut f64, nx: usize) -> Fmi3Status {
                unsafe { b::get_derivatives::<M>(c, "fmi3GetContinuousStateDerivatives", dx, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: I, z: *mut f64, ni: usize) -> Fmi3Status {
                unsafe { b::get_event_indicators::<M>(c, "fmi3GetEventIndicators", z, ni) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: I, x: *mut f64, nx: usize) -> Fmi3Status {
                unsafe { b::get_continuous_states::<M>(c, "fmi3GetContinuousStates", x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: I, x: *mut f64, nx: usize) -> Fmi3Status {
                unsafe { b::get_nominals_of_continuous_states::<M>(c, "fmi3GetNominalsOfContinuousStates", x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: I, n: *mut usize) -> Fmi3Status {
                unsafe { e::count::<M>(c, "fmi3GetNumberOfEventIndicators", true, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: I, n: *mut usize) -> Fmi3Status {
                unsafe { e::count::<M>(c, "fmi3GetNumberOfContinuousStates", false, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: I,
                t: f64,
                h: f64,
                _no_set_prior: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut f64,
            ) -> Fmi3Status {
                unsafe { e::do_step::<M>(c, t, h, event_handling_needed, terminate, early_return, last_successful_time) }
            }
        }
    };
}

/// The get and set functions of the FMI 3.0 types no variable of this layer has, inside
/// `export_fmi3!`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_other_types {
    ($($get:ident, $set:ident, $type_name:literal;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(c: I, vr: Vr, nvr: usize, _v: *mut c_void, _nv: usize) -> Fmi3Status {
            unsafe { e::other_type::<M>(c, stringify!($get), $type_name, false, vr, nvr) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(c: I, vr: Vr, nvr: usize, _v: *const c_void, _nv: usize) -> Fmi3Status {
            unsafe { e::other_type::<M>(c, stringify!($set), $type_name, true, vr, nvr) }
        }
    )*};
}

/// The FMI 3.0 functions of what the FMU does not provide, inside `export_fmi3!`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_unsupported {
    ($($name:ident: $why:expr;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: I) -> Fmi3Status {
            unsafe { b::unsupported::<M>(c, stringify!($name), $why) }
        }
    )*};
}

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative, inside `export_fmi3!`: the same
/// arguments, two products of the Jacobian.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_partials {
    ($($name:ident: $product:ident;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: I,
            unknowns: Vr,
            n_unknowns: usize,
            knowns: Vr,
            n_knowns: usize,
            seed: *const f64,
            n_seed: usize,
            sensitivity: *mut f64,
            n_sensitivity: usize,
        ) -> Fmi3Status {
            let p = b::Partials { unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, out: sensitivity, n_out: n_sensitivity };
            unsafe { b::get_partial_derivatives::<M>(c, stringify!($name), b::Product::$product, p) }
        }
    )*};
}
