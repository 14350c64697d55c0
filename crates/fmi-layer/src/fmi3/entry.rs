//! The FMI 3.0-only bodies of the exported `fmi3*` functions (the rest are the shared ones of
//! `boundary`): instantiation, array counts (`nValues`), `fmi3Boolean` bytes, Enumerations as
//! Int64, the combined fmi3EnterInitializationMode, and the out-arguments of fmi3DoStep,
//! fmi3UpdateDiscreteStates and the count queries.

use std::ffi::CStr;
use std::path::PathBuf;

use crate::boundary::{self, ArrayNames, Handle, Request, call, out, slice};
use crate::fmi3::types::*;
use crate::instance::{Call, CallResult, Core, Dialect, Incoming, Outgoing, Values, allowed_in_both};
use crate::log::{Log, LogSink};
use crate::model::{Interface, Model};
use crate::model::{TIME_VR, VarType};
use crate::state::Phase::{self, *};

/// FMI 3.0's rules and names, where they differ from FMI 2.0's.
pub static DIALECT: Dialect = Dialect {
    name: "FMI 3.0",
    prefix: "fmi3",
    allowed,
    // Step Complete is Step Mode; the state an Error leaves is Terminated (section 2.3.1).
    phase_name: |phase| match phase {
        Phase::StepComplete => "Step Mode",
        Phase::Error => "Terminated (after an Error)",
        other => other.name(),
    },
    // A discarded step stays in Step Mode (section 2.2.3): no Step Failed.
    lists_phase: |phase| !matches!(phase, Phase::StepFailed | Phase::Error),
    type_name: |ty: &VarType| match ty {
        VarType::Real { .. } => "Float64",
        VarType::Integer { .. } => "Int32",
        VarType::Enumeration { .. } => "Enumeration (Int64)",
        VarType::Boolean { .. } => "Boolean",
        VarType::String { .. } => "String",
    },
    values_name: |values| match values {
        Values::Real => "Float64",
        Values::Integer => "Int32",
        Values::Int64 => "Enumeration (Int64)",
        Values::Boolean => "Boolean",
        Values::String => "String",
    },
    attribute_name: |_, fmi3| fmi3,
    enumerations_as_integers: false,
    independent: Some(TIME_VR),
    continuous_time_sets_reals_only: false,
    discard_fails_step: false,
};

/// FMI 3.0's call-state table: its own rows where FMI 2.0's differ, the shared ones otherwise.
pub fn allowed(call: Call) -> &'static [Phase] {
    match call {
        // Instantiated reads start values (section 2.3.2); Step Failed is no state of FMI 3.0.
        Call::Get => {
            &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete, Terminated, Error]
        }
        // Event Mode is entered from Continuous-Time Mode only (section 3.2.1).
        Call::EnterEventMode => &[ContinuousTimeMode],
        Call::SetTime => &[ContinuousTimeMode],
        // The nominals from Initialization Mode on (sections 2.3.3, 2.3.4, 2.3.8).
        Call::GetNominals => &[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error],
        shared => allowed_in_both(shared).unwrap_or(&[]),
    }
}

/// # Safety
/// Pointer arguments as in the FMI 3.0 standard; each is checked for null. `expected_token` is the
/// model's own (`description::guid`, which the export macro passes from above the front end).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    expected_token: crate::model::Token<M>,
    function: &'static str,
    interface: Interface,
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    logging_on: Fmi3Boolean,
    event_mode_used: bool,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessage>,
) -> Handle {
    let id = M::info().model_identifier;
    let interface = match interface {
        Interface::ModelExchange if !M::provides_model_exchange() => {
            Err(format!("{id} is a Co-Simulation FMU only: it has no Model Exchange interface"))
        }
        Interface::CoSimulation if event_mode_used && !crate::capabilities::HAS_EVENT_MODE.value => {
            Err(format!("eventModeUsed is true, but {}", crate::capabilities::HAS_EVENT_MODE.refusal(&DIALECT)))
        }
        i => Ok(i),
    };
    let resources = move |log: &Log| {
        if resource_path.is_null() {
            return Ok(None);
        }
        let path = boundary::text(log, resource_path, "resourcePath").map_err(|_| ())?;
        Ok((!path.is_empty()).then(|| PathBuf::from(path)))
    };
    unsafe {
        boundary::instantiate::<M>(Request {
            function,
            dialect: &DIALECT,
            sink: Box::new(Fmi3Sink { log_message, environment }),
            instance_name,
            token,
            expected_token,
            token_name: "instantiationToken",
            interface,
            resources,
            logging_on: logging_on != FMI3_FALSE,
        })
    }
}

/// FMI 3.0's names of a get's or set's arrays.
pub const ARRAYS: ArrayNames = ("valueReferences", "values");

/// Refuses `nValues` other than `nvr`: every variable of this layer is a scalar.
pub fn scalars(nvr: usize, n_values: usize) -> impl FnOnce(&Log) -> CallResult {
    move |log| {
        if n_values == nvr {
            return Ok(());
        }
        Err(log.error(&format!(
            "nValues = {n_values} for {nvr} value references: every variable of this FMU is a scalar, so they must be \
             equal"
        )))
    }
}

/// fmi3GetBoolean's read: FMI 2.0's 0 or 1, as the core holds a Boolean, narrowed to a byte.
pub fn read_boolean<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &mut [Fmi3Boolean]) -> CallResult {
    let mut read = vec![0; vrs.len()];
    core.get_values(log, vrs, Outgoing::Boolean(&mut read))?;
    values.iter_mut().zip(read).for_each(|(v, r)| *v = u8::from(r == 1));
    Ok(())
}

/// fmi3SetBoolean's write: each byte widened, so that the core refuses what is neither 0 nor 1.
pub fn write_boolean<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &[Fmi3Boolean]) -> CallResult {
    let widened: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
    core.set_values(log, vrs, Incoming::Boolean(&widened))
}

/// A get or set of a type no variable of this FMU has (Float32, Int8 … UInt64, Binary, Clock).
///
/// # Safety
/// Pointers as in the FMI 3.0 standard.
pub unsafe fn other_type<M: Model>(
    c: Handle,
    function: &'static str,
    type_name: &'static str,
    set: bool,
    vr: *const u32,
    nvr: usize,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let vrs = slice(log, vr, nvr, "valueReferences")?;
            core.refuse_type(log, vrs, type_name, if set { Call::Set } else { Call::Get })
        })
    }
}

/// fmi3EnterInitializationMode: FMI 2.0's fmi2SetupExperiment and fmi2EnterInitializationMode in
/// one call.
///
/// # Safety
/// `c` as in the FMI 3.0 standard.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Handle,
    function: &'static str,
    tolerance_defined: Fmi3Boolean,
    tolerance: f64,
    start: f64,
    stop_defined: Fmi3Boolean,
    stop: f64,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let tolerance = (tolerance_defined != FMI3_FALSE).then_some(tolerance);
            core.setup_experiment(log, tolerance, start, (stop_defined != FMI3_FALSE).then_some(stop))?;
            core.enter_initialization_mode(log)
        })
    }
}

/// The Boolean results a call hands back through the host's pointers, each checked against null
/// under its name in the standard.
fn flags<'a, const N: usize>(
    log: &Log,
    pointers: [*mut Fmi3Boolean; N],
    names: [&str; N],
) -> Result<[&'a mut Fmi3Boolean; N], Status> {
    for (pointer, name) in pointers.into_iter().zip(names) {
        out(log, pointer, name)?;
    }
    // SAFETY: none is null (checked above), and the host promises each a writable location.
    Ok(pointers.map(|pointer| unsafe { &mut *pointer }))
}

/// fmi3DoStep: a whole step always (no early return, no events to handle). `results` are
/// eventHandlingNeeded, terminateSimulation and earlyReturn.
///
/// # Safety
/// Pointers as in the FMI 3.0 standard.
pub unsafe fn do_step<M: Model>(
    c: Handle,
    function: &'static str,
    t: f64,
    h: f64,
    results: [*mut Fmi3Boolean; 3],
    last_successful_time: *mut f64,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let names = ["eventHandlingNeeded", "terminateSimulation", "earlyReturn"];
            let [event, terminate, early] = flags(log, results, names)?;
            let last = out(log, last_successful_time, "lastSuccessfulTime")?;
            let result = core.do_step(log, t, h);
            (*event, *terminate, *early, *last) = (FMI3_FALSE, FMI3_FALSE, FMI3_FALSE, core.time);
            result
        })
    }
}

/// fmi3UpdateDiscreteStates. `results` are discreteStatesNeedUpdate, terminateSimulation,
/// nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged and nextEventTimeDefined.
///
/// # Safety
/// Pointers as in the FMI 3.0 standard.
pub unsafe fn update_discrete_states<M: Model>(
    c: Handle,
    function: &'static str,
    results: [*mut Fmi3Boolean; 5],
    next_event_time: *mut f64,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let names = [
                "discreteStatesNeedUpdate",
                "terminateSimulation",
                "nominalsOfContinuousStatesChanged",
                "valuesOfContinuousStatesChanged",
                "nextEventTimeDefined",
            ];
            let [needs_update, terminate, nominals, values, next_defined] = flags(log, results, names)?;
            let next = out(log, next_event_time, "nextEventTime")?;
            let update = core.new_discrete_states(log)?;
            (*needs_update, *terminate, *nominals) = (FMI3_FALSE, FMI3_FALSE, FMI3_FALSE);
            *values = u8::from(update.states_changed);
            *next_defined = u8::from(update.next_event_time.is_some());
            *next = update.next_event_time.unwrap_or(0.0);
            Ok(())
        })
    }
}

/// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
///
/// # Safety
/// Pointers as in the FMI 3.0 standard.
pub unsafe fn count<M: Model>(c: Handle, function: &'static str, indicators: bool, n: *mut usize) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let slot = out(log, n, "the count")?;
            *slot = core.count(log, indicators)?;
            Ok(())
        })
    }
}

/// FMI 3.0's logger: (instanceEnvironment, status, category, message).
struct Fmi3Sink {
    log_message: Option<Fmi3LogMessage>,
    environment: *mut std::ffi::c_void,
}

impl LogSink for Fmi3Sink {
    fn send(&self, status: Status, _instance_name: &CStr, category: &CStr, message: &CStr) {
        let Some(log) = self.log_message else { return };
        // SAFETY: the host gave this function pointer for exactly this call signature; every
        // string argument is a valid NUL-terminated string that outlives the call.
        unsafe { log(self.environment, status as i32, category.as_ptr(), message.as_ptr()) }
    }
}
