//! The bodies of the exported `fmi2*` functions, generic over the model. `export_fmi2!` wraps each
//! in an `extern "C"` function of the right name.
//!
//! Every body checks its pointers before it touches them and runs under `catch_unwind`: a panic
//! becomes fmi2Fatal with a log line, and the instance refuses further calls except
//! fmi2FreeInstance.

use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use crate::instance::{CallResult, Core, Incoming, Instance, LIVE, Outgoing};
use crate::log::{Log, Logger};
use crate::model::{InstantiateContext, Interface, Model};
use crate::types::*;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_owned())
}

/// The instance behind a component pointer, if it is one of ours and alive.
///
/// # Safety
/// `c` must be null or a pointer returned by `instantiate::<M>` (it is read to check its marker).
unsafe fn instance<'a, M: Model>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    let inst = unsafe { (c as *mut Instance<M>).as_mut()? };
    (inst.live == LIVE).then_some(inst)
}

/// Runs `body` on the instance with a log for `function`, folding the logged statuses into the
/// return value.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn call<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Core<M>, &Log) -> CallResult,
) -> Fmi2Status {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return Fmi2Status::Error };
    let log = Log::new(&inst.logger, function);
    if inst.fatal {
        return log.error("the instance is unusable after a fatal error; free it with fmi2FreeInstance");
    }
    let core = &mut inst.core;
    match catch_unwind(AssertUnwindSafe(|| body(core, &log))) {
        Ok(Ok(())) => log.status(),
        Ok(Err(status)) => status.fold(log.status()),
        Err(payload) => {
            log.report(Fmi2Status::Fatal, &format!("internal error (panic): {}", panic_message(&*payload)));
            inst.fatal = true;
            Fmi2Status::Fatal
        }
    }
}

/// A `&[T]` from a C array: null is allowed only for an empty array.
fn slice<'a, T>(log: &Log, ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Fmi2Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(log.error(&format!("{what} is a null pointer but {n} elements were given")));
    }
    // SAFETY: the host promises `ptr` points to `n` elements; the null case is excluded above.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

fn slice_mut<'a, T>(log: &Log, ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fmi2Status> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(log.error(&format!("{what} is a null pointer but {n} elements were given")));
    }
    // SAFETY: as in `slice`, for a writable array.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A UTF-8 string from a C string.
fn text(log: &Log, ptr: *const c_char, what: &str) -> Result<String, Fmi2Status> {
    if ptr.is_null() {
        return Err(log.error(&format!("{what} is a null pointer")));
    }
    // SAFETY: the host promises a NUL-terminated string.
    let raw = unsafe { CStr::from_ptr(ptr) };
    raw.to_str().map(str::to_owned).map_err(|_| log.error(&format!("{what} is not valid UTF-8")))
}

fn out<'a, T>(log: &Log, ptr: *mut T, what: &str) -> Result<&'a mut T, Fmi2Status> {
    // SAFETY: the host promises a writable location; null is excluded.
    unsafe { ptr.as_mut() }.ok_or_else(|| log.error(&format!("{what} is a null pointer")))
}

/// The directory named by fmuResourceLocation. FMI 2.0 gives a URI; a plain absolute path is
/// accepted too, with a warning, since some hosts pass one.
fn resource_dir(log: &Log, location: &str) -> Result<Option<PathBuf>, String> {
    match url::Url::parse(location) {
        Ok(uri) if uri.scheme() == "file" => uri
            .to_file_path()
            .map(Some)
            .map_err(|()| format!("fmuResourceLocation '{location}' is a file URI that names no local path")),
        Ok(uri) => {
            log.warning(&format!(
                "fmuResourceLocation '{location}' has scheme '{}', not file: resources are unavailable",
                uri.scheme()
            ));
            Ok(None)
        }
        Err(_) if location.starts_with('/') => {
            log.warning(&format!("fmuResourceLocation '{location}' is a path, not a file URI; using it as a path"));
            Ok(Some(PathBuf::from(location)))
        }
        Err(e) => Err(format!("fmuResourceLocation '{location}' is not a URI: {e}")),
    }
}

/// # Safety
/// Pointer arguments as in the FMI 2.0 standard; each is checked for null.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    // Without callbacks there is nobody to tell what went wrong.
    let Some(callbacks) = (unsafe { functions.as_ref() }).copied() else { return std::ptr::null_mut() };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: the host promises a NUL-terminated string.
            Some(unsafe { CStr::from_ptr(instance_name) }.to_string_lossy().into_owned())
        };
        let info = M::info();
        let logger =
            Logger::new(callbacks, name.as_deref().unwrap_or("?"), &info.log_categories, logging_on != FMI2_FALSE);
        let log = Log::new(&logger, "fmi2Instantiate");
        let fail = |m: &str| {
            log.error(m);
            None
        };
        let name = match name {
            Some(n) if !n.is_empty() => n,
            _ => return fail("instanceName must be a non-empty string"),
        };
        let interface = match fmu_type {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE if M::provides_model_exchange() => Interface::ModelExchange,
            FMI2_MODEL_EXCHANGE => {
                return fail(&format!(
                    "fmuType fmi2ModelExchange (0) requested, but {} is a Co-Simulation FMU (fmi2CoSimulation = 1) only",
                    info.model_identifier
                ));
            }
            _ => {
                return fail(&format!("fmuType {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
            }
        };
        let expected = crate::xml::guid::<M>();
        let given = match text(&log, guid, "fmuGUID") {
            Ok(g) => g,
            Err(_) => return None,
        };
        if given != expected {
            return fail(&format!(
                "fmuGUID {given} does not match this binary's {expected}: modelDescription.xml and binary come from different builds"
            ));
        }
        let resource_dir = if resource_location.is_null() {
            None
        } else {
            match text(&log, resource_location, "fmuResourceLocation").map(|loc| resource_dir(&log, &loc)) {
                Ok(Ok(dir)) => dir,
                Ok(Err(m)) => return fail(&m),
                Err(_) => return None,
            }
        };
        let ctx = InstantiateContext { instance_name: name, interface, resource_dir };
        match Instance::<M>::new(logger, expected, &ctx) {
            Ok(inst) => {
                let resources = ctx.resource_dir.as_ref().map_or("none".into(), |d| d.display().to_string());
                Log::new(&inst.logger, "fmi2Instantiate").event(&format!(
                    "instantiated '{}' for {}; resources: {resources}",
                    ctx.instance_name,
                    interface.name()
                ));
                Some(Box::new(inst))
            }
            Err((logger, message)) => {
                Log::new(&logger, "fmi2Instantiate").error(&message);
                None
            }
        }
    }));
    match result {
        Ok(Some(inst)) => Box::into_raw(inst) as Fmi2Component,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `c` is null or a component of this model that is not used after this call.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return };
    inst.live = 0;
    // SAFETY: `c` came from Box::into_raw in `instantiate` and is released exactly once: the marker
    // was cleared above, so a second call is refused.
    let boxed = unsafe { Box::from_raw(inst as *mut Instance<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return Fmi2Status::Error };
    let names: Result<Vec<String>, Fmi2Status> = {
        let log = Log::new(&inst.logger, "fmi2SetDebugLogging");
        slice(&log, categories, n, "categories")
            .and_then(|ptrs| ptrs.iter().map(|&p| text(&log, p, "a category")).collect())
    };
    let Ok(names) = names else { return Fmi2Status::Error };
    match inst.logger.set_debug_logging(on != FMI2_FALSE, &names) {
        Ok(()) => Fmi2Status::Ok,
        Err(m) => Log::new(&inst.logger, "fmi2SetDebugLogging").error(&m),
    }
}

macro_rules! getter {
    ($fn_name:ident, $fmi:literal, $t:ty, $variant:ident) => {
        /// # Safety
        /// Pointers as in the FMI 2.0 standard.
        pub unsafe fn $fn_name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            values: *mut $t,
        ) -> Fmi2Status {
            unsafe {
                call::<M>(c, $fmi, |core, log| {
                    let vrs = slice(log, vr, n, "vr")?;
                    let values = slice_mut(log, values, n, "value")?;
                    core.get_values(log, vrs, Outgoing::$variant(values))
                })
            }
        }
    };
}

getter!(get_real, "fmi2GetReal", Fmi2Real, Real);
getter!(get_integer, "fmi2GetInteger", Fmi2Integer, Integer);
getter!(get_boolean, "fmi2GetBoolean", Fmi2Boolean, Boolean);
getter!(get_string, "fmi2GetString", Fmi2String, String);

macro_rules! setter {
    ($fn_name:ident, $fmi:literal, $t:ty, $variant:ident) => {
        /// # Safety
        /// Pointers as in the FMI 2.0 standard.
        pub unsafe fn $fn_name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            values: *const $t,
        ) -> Fmi2Status {
            unsafe {
                call::<M>(c, $fmi, |core, log| {
                    let vrs = slice(log, vr, n, "vr")?;
                    let values = slice(log, values, n, "value")?;
                    core.set_values(log, vrs, Incoming::$variant(values))
                })
            }
        }
    };
}

setter!(set_real, "fmi2SetReal", Fmi2Real, Real);
setter!(set_integer, "fmi2SetInteger", Fmi2Integer, Integer);
setter!(set_boolean, "fmi2SetBoolean", Fmi2Boolean, Boolean);

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    values: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetString", |core, log| {
            let vrs = slice(log, vr, n, "vr")?;
            let strings = slice(log, values, n, "value")?
                .iter()
                .map(|&p| text(log, p, "a string value"))
                .collect::<Result<Vec<_>, _>>()?;
            core.set_values(log, vrs, Incoming::String(&strings))
        })
    }
}

/// # Safety
/// `c` as in the FMI 2.0 standard.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tol_defined: Fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: Fmi2Boolean,
    stop: f64,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", |core, log| {
            core.setup_experiment(
                log,
                (tol_defined != FMI2_FALSE).then_some(tol),
                start,
                (stop_defined != FMI2_FALSE).then_some(stop),
            )
        })
    }
}

macro_rules! simple {
    ($fn_name:ident, $fmi:literal, $method:ident) => {
        /// # Safety
        /// `c` as in the FMI 2.0 standard.
        pub unsafe fn $fn_name<M: Model>(c: Fmi2Component) -> Fmi2Status {
            unsafe { call::<M>(c, $fmi, |core, log| core.$method(log)) }
        }
    };
}

simple!(enter_initialization_mode, "fmi2EnterInitializationMode", enter_initialization_mode);
simple!(exit_initialization_mode, "fmi2ExitInitializationMode", exit_initialization_mode);
simple!(terminate, "fmi2Terminate", terminate);
simple!(reset, "fmi2Reset", reset);

/// # Safety
/// `c` as in the FMI 2.0 standard.
pub unsafe fn do_step<M: Model>(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    unsafe { call::<M>(c, "fmi2DoStep", |core, log| core.do_step(log, t, h)) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_directional_derivative<M: Model>(
    c: Fmi2Component,
    unknowns: *const u32,
    n_unknowns: usize,
    knowns: *const u32,
    n_knowns: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetDirectionalDerivative", |core, log| {
            let unknowns = slice(log, unknowns, n_unknowns, "vUnknown_ref")?;
            let knowns = slice(log, knowns, n_knowns, "vKnown_ref")?;
            let seed = slice(log, dv_known, n_knowns, "dvKnown")?;
            let out = slice_mut(log, dv_unknown, n_unknowns, "dvUnknown")?;
            core.directional_derivative(log, unknowns, knowns, seed, out)
        })
    }
}

/// A function this FMU does not provide (its capability flags say so).
///
/// # Safety
/// `c` as in the FMI 2.0 standard.
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, function: &'static str, why: &'static str) -> Fmi2Status {
    unsafe { call::<M>(c, function, |_, log| Err(log.error(&format!("not supported: {why}")))) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStatus", |core, log| {
            let value = out(log, value, "value")?;
            if kind != FMI2_DO_STEP_STATUS {
                core.require_status_phase(log)?;
                log.report(
                    Fmi2Status::Discard,
                    &format!("status kind {kind} has no fmi2Status value; only fmi2DoStepStatus (0) does"),
                );
                return Err(Fmi2Status::Discard);
            }
            *value = core.last_step_status(log)? as c_int;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |core, log| {
            let value = out(log, value, "value")?;
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                core.require_status_phase(log)?;
                log.report(
                    Fmi2Status::Discard,
                    &format!("status kind {kind} has no Real value; only fmi2LastSuccessfulTime (2) does"),
                );
                return Err(Fmi2Status::Discard);
            }
            *value = core.last_successful_time(log)?;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_integer_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut c_int) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetIntegerStatus", |core, log| {
            out(log, value, "value")?;
            core.require_status_phase(log)?;
            log.report(Fmi2Status::Discard, &format!("status kind {kind} has no Integer value in FMI 2.0"));
            Err(Fmi2Status::Discard)
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_boolean_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |core, log| {
            let value = out(log, value, "value")?;
            core.require_status_phase(log)?;
            if kind != FMI2_TERMINATED {
                log.report(
                    Fmi2Status::Discard,
                    &format!("status kind {kind} has no Boolean value; only fmi2Terminated (3) does"),
                );
                return Err(Fmi2Status::Discard);
            }
            // The models of this layer never ask the master to end the simulation.
            *value = FMI2_FALSE;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_string_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetStringStatus", |core, log| {
            out(log, value, "value")?;
            core.require_status_phase(log)?;
            let why = if kind == FMI2_PENDING_STATUS {
                "no asynchronous step is ever pending"
            } else {
                "this status kind has no String value"
            };
            log.report(Fmi2Status::Discard, &format!("status kind {kind}: {why}"));
            Err(Fmi2Status::Discard)
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetFMUstate", |core, log| {
            let slot = out(log, state, "FMUstate")?;
            *slot = core.get_state(log, *slot as usize)? as Fmi2FmuState;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetFMUstate", |core, log| {
            if state.is_null() {
                return Err(log.error("FMUstate is a null pointer"));
            }
            core.set_state(log, state as usize)
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2FreeFMUstate", |core, log| {
            let slot = out(log, state, "FMUstate")?;
            core.free_state(log, *slot as usize)?;
            *slot = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SerializedFMUstateSize", |core, log| {
            let size = out(log, size, "size")?;
            *size = core.serialize_state(log, state as usize)?.len();
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SerializeFMUstate", |core, log| {
            let blob = core.serialize_state(log, state as usize)?;
            if size < blob.len() {
                return Err(log.error(&format!(
                    "buffer of {size} bytes is too small for the {}-byte state; ask fmi2SerializedFMUstateSize",
                    blob.len()
                )));
            }
            let buffer = slice_mut(log, bytes as *mut u8, size, "serializedState")?;
            buffer[..blob.len()].copy_from_slice(&blob);
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2DeSerializeFMUstate", |core, log| {
            let blob = slice(log, bytes as *const u8, size, "serializedState")?;
            let slot = out(log, state, "FMUstate")?;
            *slot = core.deserialize_state(log, blob, *slot as usize)? as Fmi2FmuState;
            Ok(())
        })
    }
}

// Model Exchange.

simple!(enter_event_mode, "fmi2EnterEventMode", enter_event_mode);
simple!(enter_continuous_time_mode, "fmi2EnterContinuousTimeMode", enter_continuous_time_mode);

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn new_discrete_states<M: Model>(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2NewDiscreteStates", |core, log| {
            let info = out(log, info, "fmi2EventInfo")?;
            let update = core.new_discrete_states(log)?;
            *info = Fmi2EventInfo {
                new_discrete_states_needed: FMI2_FALSE,
                terminate_simulation: FMI2_FALSE,
                nominals_of_continuous_states_changed: FMI2_FALSE,
                values_of_continuous_states_changed: Fmi2Boolean::from(update.states_changed),
                next_event_time_defined: Fmi2Boolean::from(update.next_event_time.is_some()),
                next_event_time: update.next_event_time.unwrap_or(0.0),
            };
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn completed_integrator_step<M: Model>(
    c: Fmi2Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2CompletedIntegratorStep", |core, log| {
            let enter = out(log, enter_event_mode, "enterEventMode")?;
            let terminate = out(log, terminate_simulation, "terminateSimulation")?;
            core.completed_integrator_step(log)?;
            (*enter, *terminate) = (FMI2_FALSE, FMI2_FALSE);
            Ok(())
        })
    }
}

/// # Safety
/// `c` as in the FMI 2.0 standard.
pub unsafe fn set_time<M: Model>(c: Fmi2Component, time: f64) -> Fmi2Status {
    unsafe { call::<M>(c, "fmi2SetTime", |core, log| core.set_time(log, time)) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn set_continuous_states<M: Model>(c: Fmi2Component, x: *const f64, nx: usize) -> Fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetContinuousStates", |core, log| {
            let x = slice(log, x, nx, "x")?;
            core.set_continuous_states(log, x)
        })
    }
}

macro_rules! me_array {
    ($fn_name:ident, $fmi:literal, $method:ident, $what:literal) => {
        /// # Safety
        /// Pointers as in the FMI 2.0 standard.
        pub unsafe fn $fn_name<M: Model>(c: Fmi2Component, values: *mut f64, n: usize) -> Fmi2Status {
            unsafe {
                call::<M>(c, $fmi, |core, log| {
                    let values = slice_mut(log, values, n, $what)?;
                    core.$method(log, values)
                })
            }
        }
    };
}

me_array!(get_continuous_states, "fmi2GetContinuousStates", get_continuous_states, "x");
me_array!(get_derivatives, "fmi2GetDerivatives", get_derivatives, "derivatives");
me_array!(get_event_indicators, "fmi2GetEventIndicators", get_event_indicators, "eventIndicators");
me_array!(get_nominals_of_continuous_states, "fmi2GetNominalsOfContinuousStates", get_nominals, "x_nominal");
