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
            const DEPENDENCIES: &str = "variable dependencies are declared in modelDescription.xml's ModelStructure";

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
                fmi3GetNumberOfVariableDependencies: DEPENDENCIES;
                fmi3GetVariableDependencies: DEPENDENCIES;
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
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging: Fmi3Boolean,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessage>,
            ) -> I {
                let (f, interface) = ("fmi3InstantiateModelExchange", Interface::ModelExchange);
                let expect = $crate::description::token::<M>;
                unsafe { e::instantiate::<M>(expect, f, interface, name, token, resources, logging, false, env, log) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                _early_return_allowed: Fmi3Boolean,
                _required_intermediate: *const Fmi3ValueReference,
                _n_required_intermediate: usize,
                env: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessage>,
                _intermediate_update: Option<Fmi3IntermediateUpdate>,
            ) -> I {
                let (f, interface) = ("fmi3InstantiateCoSimulation", Interface::CoSimulation);
                let (expect, events) = ($crate::description::token::<M>, event_mode_used != FMI3_FALSE);
                unsafe { e::instantiate::<M>(expect, f, interface, name, token, resources, logging, events, env, log) }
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

            $crate::fmi3_partials! {
                fmi3GetDirectionalDerivative: Directional;
                fmi3GetAdjointDerivative: Adjoint;
            }

            $crate::shared_exports!(fmi3: Fmi3Status, I, Fmi3Boolean, Fmi3FmuState, Fmi3Byte);
            $crate::typed_values! { Fmi3Status, I; (vr, nvr, nv: usize) => e::ARRAYS, e::scalars(nvr, nv);
                fmi3GetFloat64, fmi3SetFloat64: Fmi3Float64 => b::read_real, b::write_real;
                fmi3GetInt32, fmi3SetInt32: Fmi3Int32 => b::read_integer, b::write_integer;
                fmi3GetInt64, fmi3SetInt64: Fmi3Int64 => b::read_int64, b::write_int64;
                fmi3GetBoolean, fmi3SetBoolean: Fmi3Boolean => e::read_boolean, e::write_boolean;
                fmi3GetString, fmi3SetString: Fmi3String => b::read_string, b::write_string;
            }
            $crate::forward! { Fmi3Status;
                fmi3EnterInitializationMode(c: I, tol_on: Fmi3Boolean, tol: f64, t0: f64, end_on: Fmi3Boolean, end: f64)
                    => e::enter_initialization_mode(tol_on, tol, t0, end_on, end);
                fmi3ExitInitializationMode(c: I) => b::exit_initialization_mode();
                fmi3EnterEventMode(c: I) => b::enter_event_mode();
                fmi3Terminate(c: I) => b::terminate();
                fmi3Reset(c: I) => b::reset();

                fmi3UpdateDiscreteStates(
                    c: I,
                    needs_update: *mut Fmi3Boolean,
                    terminate: *mut Fmi3Boolean,
                    nominals: *mut Fmi3Boolean,
                    values: *mut Fmi3Boolean,
                    next_defined: *mut Fmi3Boolean,
                    next: *mut f64,
                ) => e::update_discrete_states([needs_update, terminate, nominals, values, next_defined], next);
                fmi3GetNumberOfEventIndicators(c: I, n: *mut usize) => e::count(true, n);
                fmi3GetNumberOfContinuousStates(c: I, n: *mut usize) => e::count(false, n);

                fmi3DoStep(
                    c: I,
                    t: f64,
                    h: f64,
                    _no_set_prior: Fmi3Boolean,
                    event_handling_needed: *mut Fmi3Boolean,
                    terminate: *mut Fmi3Boolean,
                    early_return: *mut Fmi3Boolean,
                    last_successful_time: *mut f64,
                ) => e::do_step(t, h, [event_handling_needed, terminate, early_return], last_successful_time);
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
            let out = (sensitivity, n_sensitivity);
            let p = b::Partials { unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, out: out.0, n_out: out.1 };
            unsafe { b::get_partial_derivatives::<M>(c, stringify!($name), b::Product::$product, p) }
        }
    )*};
}
