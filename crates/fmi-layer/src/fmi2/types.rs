//! The C types of the FMI 2.0 headers (fmi2TypesPlatform.h, fmi2FunctionTypes.h), written out by
//! hand so that no binding crate exports symbols into the FMU binaries.
//!
//! Enumerations that arrive *from* the host (fmi2Type, fmi2StatusKind) are taken as plain `c_int`
//! and decoded with a range check: a Rust enum holding an out-of-range value would be undefined
//! behaviour.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub use crate::status::Status;

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// fmi2Status: the layer's [`Status`], whose codes are FMI 2.0's.
pub type Fmi2Status = Status;

pub const FMI2_MODEL_EXCHANGE: c_int = 0;
pub const FMI2_CO_SIMULATION: c_int = 1;

pub const FMI2_DO_STEP_STATUS: c_int = 0;
pub const FMI2_PENDING_STATUS: c_int = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

/// `void logger(env, instanceName, status, category, message, ...)`: printf-style, so the layer
/// always passes "%s" as the format and the message as its argument.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, c_int, Fmi2String, Fmi2String, ...);
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, c_int);

/// fmi2CallbackFunctions. The function pointers are nullable; the layer never calls the memory
/// functions (it allocates with Rust's allocator, see `canNotUseMemoryManagementFunctions`).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// fmi2EventInfo, written by fmi2NewDiscreteStates.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct Fmi2EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: Fmi2Real,
}

/// `fmi2TypesPlatform` and `fmi2Version` as NUL-terminated strings.
pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
pub const FMI_VERSION: &std::ffi::CStr = c"2.0";
