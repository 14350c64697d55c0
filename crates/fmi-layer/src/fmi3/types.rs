//! The C types of the FMI 3.0 headers (fmi3PlatformTypes.h, fmi3FunctionTypes.h), written out by
//! hand as FMI 2.0's are.
//!
//! `fmi3Boolean` is C's `bool`: it arrives as a byte and is checked to be 0 or 1 before it is
//! read, since a Rust `bool` holding any other value would be undefined behaviour.

use std::ffi::{c_char, c_int, c_void};

pub use crate::status::Status;

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int32 = i32;
pub type Fmi3Int64 = i64;
/// C's `bool` as it crosses the boundary: a byte.
pub type Fmi3Boolean = u8;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
/// fmi3Status: the layer's [`Status`], whose codes are FMI 3.0's.
pub type Fmi3Status = Status;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// `void logMessage(instanceEnvironment, status, category, message)`.
pub type Fmi3LogMessage = unsafe extern "C" fn(Fmi3InstanceEnvironment, c_int, Fmi3String, Fmi3String);

/// `void intermediateUpdate(...)`: accepted at instantiation and never called
/// (`providesIntermediateUpdate="false"`).
pub type Fmi3IntermediateUpdate = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
);

/// `fmi3GetVersion` as a NUL-terminated string.
pub const FMI_VERSION: &std::ffi::CStr = c"3.0";
