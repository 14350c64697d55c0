//! The FMI 2.0-only bodies of the exported `fmi2*` functions (the rest are the shared ones of
//! `boundary`): instantiation, the status functions and fmi2NewDiscreteStates' event info.

use std::ffi::{CStr, c_int};
use std::path::PathBuf;

use crate::boundary::{self, ArrayNames, Request, call, out, text};
use crate::fmi2::types::*;
use crate::instance::{Call, CallResult, Core, Dialect, Values, allowed_in_both};
use crate::log::{Log, LogSink};
use crate::model::VarType;
use crate::model::{Interface, Model};
use crate::state::Phase::{self, *};

/// FMI 2.0's rules and names, where they differ from FMI 3.0's.
pub static DIALECT: Dialect = Dialect {
    name: "FMI 2.0",
    prefix: "fmi2",
    allowed,
    phase_name: Phase::name,
    lists_phase: |_| true,
    type_name: |ty: &VarType| ty.base().name(),
    values_name: |values| match values {
        Values::Real => "Real",
        Values::Integer | Values::Int64 => "Integer",
        Values::Boolean => "Boolean",
        Values::String => "String",
    },
    attribute_name: |fmi2, _| fmi2,
    enumerations_as_integers: true,
    independent: None,
    continuous_time_sets_reals_only: true,
    discard_fails_step: true,
};

/// FMI 2.0's call-state table (sections 3.2.3 and 4.2.4): its own rows where FMI 3.0's differ,
/// the shared ones otherwise.
pub fn allowed(call: Call) -> &'static [Phase] {
    match call {
        // Initialization Mode on: FMI 2.0 reads no start values in Instantiated.
        Call::Get => &[InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error],
        // fmi2EnterEventMode may repeat in Event Mode.
        Call::EnterEventMode => &[EventMode, ContinuousTimeMode],
        // fmi2SetTime in Event Mode for a pure discrete-time FMU only: see `Core::set_time`.
        Call::SetTime => &[EventMode, ContinuousTimeMode],
        Call::GetNominals => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error],
        shared => allowed_in_both(shared).unwrap_or(&[]),
    }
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
/// Pointer arguments as in the FMI 2.0 standard; each is checked for null. `expected_guid` is the
/// model's own (`description::guid`, which the export macro passes from above the front end).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    expected_guid: crate::model::Token<M>,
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
    let id = M::info().model_identifier;
    let interface = match fmu_type {
        FMI2_CO_SIMULATION => Ok(Interface::CoSimulation),
        FMI2_MODEL_EXCHANGE if M::provides_model_exchange() => Ok(Interface::ModelExchange),
        FMI2_MODEL_EXCHANGE => Err(format!(
            "fmuType fmi2ModelExchange (0) requested, but {id} is a Co-Simulation FMU (fmi2CoSimulation = 1) only"
        )),
        _ => Err(format!("fmuType {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)")),
    };
    let resources = move |log: &Log| {
        if resource_location.is_null() {
            return Ok(None);
        }
        let location = text(log, resource_location, "fmuResourceLocation").map_err(|_| ())?;
        resource_dir(log, &location).map_err(|m| {
            log.error(&m);
        })
    };
    unsafe {
        boundary::instantiate::<M>(Request {
            function: "fmi2Instantiate",
            dialect: &DIALECT,
            sink: Box::new(Fmi2Sink(callbacks)),
            instance_name,
            token: guid,
            expected_token: expected_guid,
            token_name: "fmuGUID",
            interface,
            resources,
            logging_on: logging_on != FMI2_FALSE,
        })
    }
}

/// A status function of the one kind that has a value of its type: `answer` gives it; any
/// other kind is refused with Discard and a message naming the kind that has one.
///
/// # Safety
/// Pointers as in the FMI 2.0 standard.
#[allow(clippy::too_many_arguments)]
unsafe fn one_kind<M: Model, T>(
    c: Fmi2Component,
    function: &'static str,
    kind: c_int,
    value: *mut T,
    (answered, answered_name): (c_int, &str),
    type_name: &str,
    answer: impl FnOnce(&mut Core<M>, &Log) -> Result<T, Fmi2Status>,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let value = out(log, value, "value")?;
            core.require_status_phase(log)?;
            if kind != answered {
                let message =
                    format!("status kind {kind} has no {type_name} value; only {answered_name} ({answered}) does");
                log.report(Fmi2Status::Discard, &message);
                return Err(Fmi2Status::Discard);
            }
            *value = answer(core, log)?;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_status<M: Model>(c: Fmi2Component, f: &'static str, kind: c_int, value: *mut c_int) -> Fmi2Status {
    let answered = (FMI2_DO_STEP_STATUS, "fmi2DoStepStatus");
    unsafe {
        one_kind::<M, _>(
            c,
            f,
            kind,
            value,
            answered,
            "fmi2Status",
            |core, log| Ok(core.last_step_status(log)? as c_int),
        )
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, f: &'static str, kind: c_int, value: *mut f64) -> Fmi2Status {
    let answered = (FMI2_LAST_SUCCESSFUL_TIME, "fmi2LastSuccessfulTime");
    unsafe { one_kind::<M, _>(c, f, kind, value, answered, "Real", |core, log| core.last_successful_time(log)) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    f: &'static str,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // The models of this layer never ask the master to end the simulation.
    unsafe {
        one_kind::<M, _>(c, f, kind, value, (FMI2_TERMINATED, "fmi2Terminated"), "Boolean", |_, _| Ok(FMI2_FALSE))
    }
}

/// A status function of a type no status kind has a value of: Discard, with `why`.
///
/// # Safety
/// Pointers as in the FMI 2.0 standard.
unsafe fn no_kind<M: Model, T>(c: Fmi2Component, function: &'static str, value: *mut T, why: String) -> Fmi2Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            out(log, value, "value")?;
            core.require_status_phase(log)?;
            log.report(Fmi2Status::Discard, &why);
            Err(Fmi2Status::Discard)
        })
    }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe { no_kind::<M, _>(c, function, value, format!("status kind {kind} has no Integer value in FMI 2.0")) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    kind: c_int,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let why = if kind == FMI2_PENDING_STATUS {
        "no asynchronous step is ever pending"
    } else {
        "this status kind has no String value"
    };
    unsafe { no_kind::<M, _>(c, function, value, format!("status kind {kind}: {why}")) }
}

/// # Safety
/// Pointers as in the FMI 2.0 standard.
pub unsafe fn new_discrete_states<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    unsafe {
        call::<M>(c, function, |core, log| {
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

/// FMI 2.0's logger: printf-style, with the instance name. The format is always "%s", so a '%'
/// in a message is printed, not parsed.
struct Fmi2Sink(Fmi2CallbackFunctions);

impl LogSink for Fmi2Sink {
    fn send(&self, status: Status, instance_name: &CStr, category: &CStr, message: &CStr) {
        let Some(logger) = self.0.logger else { return };
        // SAFETY: the host gave this function pointer for exactly this call signature; every
        // string argument is a valid NUL-terminated string that outlives the call.
        unsafe {
            logger(
                self.0.component_environment,
                instance_name.as_ptr(),
                status as i32,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// FMI 2.0's names of a get's or set's arrays.
pub const ARRAYS: ArrayNames = ("vr", "value");

/// No check beyond the pointers (FMI 2.0).
pub fn unguarded(_: &Log) -> CallResult {
    Ok(())
}
