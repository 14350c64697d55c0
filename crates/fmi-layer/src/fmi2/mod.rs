//! The FMI 2.0 front end: its C types, the bodies of its 44 functions and their export.

pub mod entry;
pub mod types;
pub mod xml;

/// Exports the FMI 2.0 functions of both interfaces for a [`crate::Model`] (a Model Exchange
/// function of a Co-Simulation-only model returns fmi2Error: no instance of it is ever in Model
/// Exchange). Invoke it once, in the cdylib of one FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            #![allow(non_snake_case)]
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::boundary as b;
            use $crate::capabilities as caps;
            use $crate::fmi2::entry as e;
            use $crate::fmi2::types::*;
            type M = $model;
            type C = Fmi2Component;
            type Vr = *const Fmi2ValueReference;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                TYPES_PLATFORM.as_ptr()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                FMI_VERSION.as_ptr()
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

            $crate::shared_exports!(fmi2: Fmi2Status, C, Fmi2Boolean, Fmi2FmuState, Fmi2Byte);
            $crate::typed_values! { Fmi2Status, C; (vr, n) => e::ARRAYS, e::unguarded;
                fmi2GetReal, fmi2SetReal: Fmi2Real => b::read_real, b::write_real;
                fmi2GetInteger, fmi2SetInteger: Fmi2Integer => b::read_integer, b::write_integer;
                fmi2GetBoolean, fmi2SetBoolean: Fmi2Boolean => b::read_boolean, b::write_boolean;
                fmi2GetString, fmi2SetString: Fmi2String => b::read_string, b::write_string;
            }
            $crate::forward! { Fmi2Status;
                fmi2SetupExperiment(
                    c: C,
                    tol_given: Fmi2Boolean,
                    tol: f64,
                    start: f64,
                    stop_given: Fmi2Boolean,
                    stop: f64,
                ) => b::setup_experiment(
                    (tol_given != FMI2_FALSE).then_some(tol),
                    start,
                    (stop_given != FMI2_FALSE).then_some(stop),
                );
                fmi2EnterInitializationMode(c: C) => b::enter_initialization_mode();
                fmi2ExitInitializationMode(c: C) => b::exit_initialization_mode();
                fmi2Terminate(c: C) => b::terminate();
                fmi2Reset(c: C) => b::reset();

                fmi2GetDirectionalDerivative(
                    c: C,
                    unknowns: Vr,
                    n_unknowns: usize,
                    knowns: Vr,
                    n_knowns: usize,
                    dv_known: *const Fmi2Real,
                    dv_unknown: *mut Fmi2Real,
                ) => b::get_partial_derivatives(b::Product::Directional, b::Partials {
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed: dv_known,
                    n_seed: n_knowns,
                    out: dv_unknown,
                    n_out: n_unknowns,
                });
                fmi2SetRealInputDerivatives(c: C, _vr: Vr, _n: usize, _order: *const Fmi2Integer, _v: *const Fmi2Real)
                    => b::unsupported(&caps::INTERPOLATE_INPUTS.refusal(&e::DIALECT));
                fmi2GetRealOutputDerivatives(c: C, _vr: Vr, _n: usize, _order: *const Fmi2Integer, _v: *mut Fmi2Real)
                    => b::unsupported(&caps::MAX_OUTPUT_DERIVATIVE_ORDER.refusal(&e::DIALECT));
                fmi2DoStep(c: C, t: f64, h: f64, _no_set_prior: Fmi2Boolean) => b::do_step(t, h);
                fmi2CancelStep(c: C) => b::unsupported(&caps::RUN_ASYNCHRONOUSLY.refusal(&e::DIALECT));

                fmi2EnterEventMode(c: C) => b::enter_event_mode();
                fmi2NewDiscreteStates(c: C, info: *mut Fmi2EventInfo) => e::new_discrete_states(info);

                fmi2GetStatus(c: C, kind: c_int, v: *mut c_int) => e::get_status(kind, v);
                fmi2GetRealStatus(c: C, kind: c_int, v: *mut Fmi2Real) => e::get_real_status(kind, v);
                fmi2GetIntegerStatus(c: C, kind: c_int, v: *mut Fmi2Integer) => e::get_integer_status(kind, v);
                fmi2GetBooleanStatus(c: C, kind: c_int, v: *mut Fmi2Boolean) => e::get_boolean_status(kind, v);
                fmi2GetStringStatus(c: C, kind: c_int, v: *mut Fmi2String) => e::get_string_status(kind, v);
            }
        }
    };
}
