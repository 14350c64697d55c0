//! The bodies of the exported functions that both standards share, generic over the model and
//! named by the caller: `export_fmi2!` and `export_fmi3!` wrap each in an `extern "C"` function of
//! the right name, and the front ends add only what their standard does differently.
//!
//! Every body checks its pointers before it touches them and runs under `catch_unwind`: a panic
//! becomes a Fatal status with a log line, and the instance refuses further calls except
//! freeing it.

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

pub use crate::instance::Product;
use crate::instance::{CallResult, Core, Dialect, Incoming, Instance, LIVE, Outgoing};
use crate::log::{Log, LogSink, Logger};
use crate::model::{InstantiateContext, Interface, Model, Token};
use crate::status::Status;

/// Exported functions that forward to a body, inside `export_fmi2!` and `export_fmi3!` (where `M`
/// is the model): each is written as its C signature, instance first, and the body's arguments
/// after the instance and the function's name. The name is the symbol's, so that what a message
/// names is what the host called.
#[doc(hidden)]
#[macro_export]
macro_rules! forward {
    ($status:ty; $($name:ident($c:ident: $instance:ty $(, $arg:ident: $ty:ty)* $(,)?)
        => $($body:ident)::+($($call:expr),* $(,)?);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($c: $instance $(, $arg: $ty)*) -> $status {
            unsafe { $($body)::+::<M>($c, stringify!($name) $(, $call)*) }
        }
    )*};
}

/// The calls FMI 2.0 and FMI 3.0 give the same C signature and body, each under its own name: a
/// row per call, its FMI 2.0 name, its FMI 3.0 name, its parameters and the body of this module it
/// forwards to. `export_fmi2!` exports the `fmi2` column and `export_fmi3!` the `fmi3` one, each
/// with its standard's status, instance, Boolean, FMU-state and byte types.
#[doc(hidden)]
#[macro_export]
macro_rules! shared_exports {
    ($column:ident: $status:ty, $c:ty, $boolean:ty, $state:ty, $byte:ty) => {
        $crate::shared_exports! { @$column $status;
            fmi2SetDebugLogging fmi3SetDebugLogging(c: $c, on: $boolean, n: usize, cats: *const *const std::ffi::c_char)
                => set_debug_logging(on != 0, n, cats);
            fmi2EnterContinuousTimeMode fmi3EnterContinuousTimeMode(c: $c) => enter_continuous_time_mode();
            fmi2CompletedIntegratorStep fmi3CompletedIntegratorStep(
                c: $c, _prior: $boolean, enter: *mut $boolean, end: *mut $boolean
            ) => completed_integrator_step(enter, end);
            fmi2SetTime fmi3SetTime(c: $c, time: f64) => set_time(time);
            fmi2SetContinuousStates fmi3SetContinuousStates(c: $c, x: *const f64, nx: usize)
                => set_continuous_states(x, nx);
            fmi2GetDerivatives fmi3GetContinuousStateDerivatives(c: $c, dx: *mut f64, nx: usize)
                => get_derivatives(dx, nx);
            fmi2GetEventIndicators fmi3GetEventIndicators(c: $c, z: *mut f64, ni: usize) => get_event_indicators(z, ni);
            fmi2GetContinuousStates fmi3GetContinuousStates(c: $c, x: *mut f64, nx: usize)
                => get_continuous_states(x, nx);
            fmi2GetNominalsOfContinuousStates fmi3GetNominalsOfContinuousStates(c: $c, x: *mut f64, nx: usize)
                => get_nominals_of_continuous_states(x, nx);
            fmi2GetFMUstate fmi3GetFMUState(c: $c, s: *mut $state) => get_fmu_state(s);
            fmi2SetFMUstate fmi3SetFMUState(c: $c, s: $state) => set_fmu_state(s);
            fmi2FreeFMUstate fmi3FreeFMUState(c: $c, s: *mut $state) => free_fmu_state(s);
            fmi2SerializedFMUstateSize fmi3SerializedFMUStateSize(c: $c, s: $state, size: *mut usize)
                => serialized_fmu_state_size(s, size);
            fmi2SerializeFMUstate fmi3SerializeFMUState(c: $c, s: $state, bytes: *mut $byte, size: usize)
                => serialize_fmu_state(s, bytes.cast(), size);
            fmi2DeSerializeFMUstate fmi3DeserializeFMUState(c: $c, bytes: *const $byte, size: usize, s: *mut $state)
                => deserialize_fmu_state(bytes.cast(), size, s);
        }
    };
    (@fmi2 $status:ty; $($fmi2:ident $fmi3:ident($($parameters:tt)*) => $body:ident($($call:expr),*);)*) => {
        $crate::forward! { $status; $($fmi2($($parameters)*) => $crate::boundary::$body($($call),*);)* }
    };
    (@fmi3 $status:ty; $($fmi2:ident $fmi3:ident($($parameters:tt)*) => $body:ident($($call:expr),*);)*) => {
        $crate::forward! { $status; $($fmi3($($parameters)*) => $crate::boundary::$body($($call),*);)* }
    };
}

/// The get and set of each type, inside `export_fmi2!` and `export_fmi3!`: a row per type, with the
/// host's C type and the [`Get`]'s read and the [`Set`]'s write. The head names the count
/// parameters (FMI 3.0 adds `nValues`), the standard's names of the arrays and its guard.
#[doc(hidden)]
#[macro_export]
macro_rules! typed_values {
    ($status:ty, $c:ty; $counts:tt => $names:expr, $guard:expr;
        $($get:ident, $set:ident: $t:ty => $read:path, $write:path;)*) => {$(
        $crate::typed_values!(@pair $status, $c, $counts, $names, $guard, $get, $set, $t, $read, $write);
    )*};
    (@pair $status:ty, $c:ty, $counts:tt, $names:expr, $guard:expr,
        $get:ident, $set:ident, $t:ty, $read:path, $write:path) => {
        $crate::typed_values!(@one $status, $c, $counts, $names, $guard, $get(*mut $t) => Get($read));
        $crate::typed_values!(@one $status, $c, $counts, $names, $guard, $set(*const $t) => Set($write));
    };
    (@one $status:ty, $c:ty, ($vr:ident, $n:ident $(, $extra:ident: $extra_ty:ty)*), $names:expr, $guard:expr,
        $name:ident($array:ty) => $transfer:ident($move:path)) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: $c, $vr: *const u32, $n: usize, v: $array $(, $extra: $extra_ty)*
        ) -> $status {
            let transfer = $crate::boundary::$transfer(v, $move);
            unsafe { $crate::boundary::values::<M>(c, stringify!($name), $names, $vr, $n, transfer, $guard) }
        }
    };
}

/// An instance pointer as both standards pass it (fmi2Component, fmi3Instance).
pub type Handle = *mut c_void;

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
unsafe fn instance<'a, M: Model>(c: Handle) -> Option<&'a mut Instance<M>> {
    let inst = unsafe { (c as *mut Instance<M>).as_mut()? };
    (inst.live == LIVE).then_some(inst)
}

/// Runs `body` on the instance with a log for `function`, folding the logged statuses into the
/// return value.
///
/// # Safety
/// As for [`instance`].
pub unsafe fn call<M: Model>(
    c: Handle,
    function: &'static str,
    body: impl FnOnce(&mut Core<M>, &Log) -> CallResult,
) -> Status {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return Status::Error };
    let log = Log::new(&inst.logger, function);
    if inst.fatal {
        return log.error("the instance is unusable after a fatal error; free it");
    }
    let core = &mut inst.core;
    match catch_unwind(AssertUnwindSafe(|| body(core, &log))) {
        Ok(Ok(())) => log.status(),
        Ok(Err(status)) => status.fold(log.status()),
        Err(payload) => {
            log.report(Status::Fatal, &format!("internal error (panic): {}", panic_message(&*payload)));
            inst.fatal = true;
            Status::Fatal
        }
    }
}

/// A `&[T]` from a C array: null is allowed only for an empty array.
pub(crate) fn slice<'a, T>(log: &Log, ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(log.error(&format!("{what} is a null pointer but {n} elements were given")));
    }
    // SAFETY: the host promises `ptr` points to `n` elements; the null case is excluded above.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

pub(crate) fn slice_mut<'a, T>(log: &Log, ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Status> {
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
pub(crate) fn text(log: &Log, ptr: *const c_char, what: &str) -> Result<String, Status> {
    if ptr.is_null() {
        return Err(log.error(&format!("{what} is a null pointer")));
    }
    // SAFETY: the host promises a NUL-terminated string.
    let raw = unsafe { CStr::from_ptr(ptr) };
    raw.to_str().map(str::to_owned).map_err(|_| log.error(&format!("{what} is not valid UTF-8")))
}

pub(crate) fn out<'a, T>(log: &Log, ptr: *mut T, what: &str) -> Result<&'a mut T, Status> {
    // SAFETY: the host promises a writable location; null is excluded.
    unsafe { ptr.as_mut() }.ok_or_else(|| log.error(&format!("{what} is a null pointer")))
}

/// What a host asked for at instantiation, decoded from either standard's arguments.
pub struct Request<M, R: FnOnce(&Log) -> Result<Option<PathBuf>, ()>> {
    pub function: &'static str,
    /// The standard's rules and names, from its front end.
    pub dialect: &'static Dialect,
    pub sink: Box<dyn LogSink>,
    pub instance_name: *const c_char,
    /// The GUID (FMI 2.0 fmuGUID, FMI 3.0 instantiationToken) and its argument's name.
    pub token: *const c_char,
    /// The GUID `token` must equal, of the instance's declaration (`description::token`).
    pub expected_token: Token<M>,
    pub token_name: &'static str,
    /// The interface asked for, or why this FMU does not provide it.
    pub interface: Result<Interface, String>,
    /// Decodes the resource location (a URI in FMI 2.0, a path in FMI 3.0); logs why it cannot.
    pub resources: R,
    pub logging_on: bool,
}

/// The body of every instantiate function: checks the name, the interface, the GUID and the
/// resource location, and creates the instance; null (with a logged reason) on any error.
///
/// # Safety
/// The pointers of `request` are null or NUL-terminated strings.
pub unsafe fn instantiate<M: Model>(request: Request<M, impl FnOnce(&Log) -> Result<Option<PathBuf>, ()>>) -> Handle {
    let Request {
        function,
        dialect,
        sink,
        instance_name,
        token,
        expected_token: expected,
        token_name,
        interface,
        resources,
        logging_on,
    } = request;
    let result = catch_unwind(AssertUnwindSafe(|| {
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: the host promises a NUL-terminated string.
            Some(unsafe { CStr::from_ptr(instance_name) }.to_string_lossy().into_owned())
        };
        let info = M::info();
        let logger = Logger::new(sink, name.as_deref().unwrap_or("?"), &info.log_categories, logging_on);
        let log = Log::new(&logger, function);
        let fail = |m: &str| {
            log.error(m);
            None
        };
        let name = match name {
            Some(n) if !n.is_empty() => n,
            _ => return fail("instanceName must be a non-empty string"),
        };
        let interface = match interface {
            Ok(i) => i,
            Err(m) => return fail(&m),
        };
        let Ok(given) = text(&log, token, token_name) else { return None };
        let Ok(resource_dir) = resources(&log) else { return None };
        let ctx = InstantiateContext { instance_name: name, interface, resource_dir };
        match Instance::<M>::new(logger, (token_name, given, expected), &ctx, dialect) {
            Ok(inst) => {
                let resources = ctx.resource_dir.as_ref().map_or("none".into(), |d| d.display().to_string());
                Log::new(&inst.logger, function).event(&format!(
                    "instantiated '{}' for {}; resources: {resources}",
                    ctx.instance_name,
                    interface.name()
                ));
                Some(Box::new(inst))
            }
            Err((logger, message)) => {
                Log::new(&logger, function).error(&message);
                None
            }
        }
    }));
    match result {
        Ok(Some(inst)) => Box::into_raw(inst) as Handle,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `c` is null or a component of this model that is not used after this call.
pub unsafe fn free_instance<M: Model>(c: Handle) {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return };
    inst.live = 0;
    // SAFETY: `c` came from Box::into_raw in `instantiate` and is released exactly once: the marker
    // was cleared above, so a second call is refused.
    let boxed = unsafe { Box::from_raw(inst as *mut Instance<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn set_debug_logging<M: Model>(
    c: Handle,
    function: &'static str,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    let Some(inst) = (unsafe { instance::<M>(c) }) else { return Status::Error };
    if inst.fatal {
        return Log::new(&inst.logger, function).error("the instance is unusable after a fatal error; free it");
    }
    let names: Result<Vec<String>, Status> = {
        let log = Log::new(&inst.logger, function);
        slice(&log, categories, n, "categories")
            .and_then(|ptrs| ptrs.iter().map(|&p| text(&log, p, "a category")).collect())
    };
    let Ok(names) = names else { return Status::Error };
    match inst.logger.set_debug_logging(on, &names) {
        Ok(()) => Status::Ok,
        Err(m) => Log::new(&inst.logger, function).error(&m),
    }
}

/// The names of a get's or set's array arguments in a standard: (value references, values).
pub type ArrayNames = (&'static str, &'static str);

/// The values argument of a get or a set and what the core does with it, for [`values`].
pub trait Transfer<M: Model> {
    /// Checks the host's array of `n` values (named `what` in messages) and moves the values.
    fn run(self, core: &mut Core<M>, log: &Log, vrs: &[u32], n: usize, what: &str) -> CallResult;
}

/// A get: the host's array, which `read` fills from the core.
pub struct Get<T, F>(pub *mut T, pub F);

/// A set: the host's array, which `write` hands to the core.
pub struct Set<T, F>(pub *const T, pub F);

impl<M: Model, T, F: FnOnce(&mut Core<M>, &Log, &[u32], &mut [T]) -> CallResult> Transfer<M> for Get<T, F> {
    fn run(self, core: &mut Core<M>, log: &Log, vrs: &[u32], n: usize, what: &str) -> CallResult {
        let values = slice_mut(log, self.0, n, what)?;
        (self.1)(core, log, vrs, values)
    }
}

impl<M: Model, T, F: FnOnce(&mut Core<M>, &Log, &[u32], &[T]) -> CallResult> Transfer<M> for Set<T, F> {
    fn run(self, core: &mut Core<M>, log: &Log, vrs: &[u32], n: usize, what: &str) -> CallResult {
        let values = slice(log, self.0, n, what)?;
        (self.1)(core, log, vrs, values)
    }
}

/// The body of every get and set of every type: `guard` first (what the standard checks beyond
/// the pointers, such as FMI 3.0's `nValues`), then the value references, then the `transfer` of
/// the `n` values: a [`Get`] reads them into the host's array (through the core's [`Outgoing`]), a
/// [`Set`] hands the host's values to the core (through [`Incoming`]).
///
/// # Safety
/// Pointers as in the FMI standards: `vr` and the transfer's array null or valid for `n` items.
pub unsafe fn values<M: Model>(
    c: Handle,
    function: &'static str,
    names: ArrayNames,
    vr: *const u32,
    n: usize,
    transfer: impl Transfer<M>,
    guard: impl FnOnce(&Log) -> CallResult,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            guard(log)?;
            let vrs = slice(log, vr, n, names.0)?;
            transfer.run(core, log, vrs, n, names.1)
        })
    }
}

/// The reads and writes of the types whose values the core takes as the host's array holds them.
macro_rules! as_held {
    ($($read:ident, $write:ident: $variant:ident, $t:ty;)*) => {$(
        #[doc = concat!("A get's read of `", stringify!($t), "` values (", stringify!($variant), ").")]
        pub fn $read<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &mut [$t]) -> CallResult {
            core.get_values(log, vrs, Outgoing::$variant(values))
        }
        #[doc = concat!("A set's write of `", stringify!($t), "` values (", stringify!($variant), ").")]
        pub fn $write<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &[$t]) -> CallResult {
            core.set_values(log, vrs, Incoming::$variant(values))
        }
    )*};
}

as_held! {
    read_real, write_real: Real, f64;
    read_integer, write_integer: Integer, i32;
    read_int64, write_int64: Int64, i64;
    read_boolean, write_boolean: Boolean, i32;
}

/// A get's read of strings: the core's pointers, valid until the next call.
pub fn read_string<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &mut [*const c_char]) -> CallResult {
    core.get_values(log, vrs, Outgoing::String(values))
}

/// A set's write of strings: each converted from C (refused if null or not UTF-8).
pub fn write_string<M: Model>(core: &mut Core<M>, log: &Log, vrs: &[u32], values: &[*const c_char]) -> CallResult {
    core.set_values(log, vrs, Incoming::String(&strings(log, values)?))
}

/// Strings the host passed, as the core takes them.
pub fn strings(log: &Log, values: &[*const c_char]) -> Result<Vec<String>, Status> {
    values.iter().map(|&p| text(log, p, "a string value")).collect()
}

/// # Safety
/// `c` as in the FMI standards.
pub unsafe fn setup_experiment<M: Model>(
    c: Handle,
    function: &'static str,
    tolerance: Option<f64>,
    start: f64,
    stop: Option<f64>,
) -> Status {
    unsafe { call::<M>(c, function, |core, log| core.setup_experiment(log, tolerance, start, stop)) }
}

macro_rules! simple {
    ($fn_name:ident, $method:ident) => {
        /// # Safety
        /// `c` as in the FMI standards.
        pub unsafe fn $fn_name<M: Model>(c: Handle, function: &'static str) -> Status {
            unsafe { call::<M>(c, function, |core, log| core.$method(log)) }
        }
    };
}

simple!(enter_initialization_mode, enter_initialization_mode);
simple!(exit_initialization_mode, exit_initialization_mode);
simple!(terminate, terminate);
simple!(reset, reset);

/// # Safety
/// `c` as in the FMI standards.
pub unsafe fn do_step<M: Model>(c: Handle, function: &'static str, t: f64, h: f64) -> Status {
    unsafe { call::<M>(c, function, |core, log| core.do_step(log, t, h)) }
}

/// A request for partial derivatives as both standards pass it. The seed runs over the knowns
/// and the result over the unknowns for a directional derivative, the other way round for an
/// adjoint one; FMI 2.0 has no counts of its own for them (they are those of the references).
pub struct Partials {
    pub unknowns: *const u32,
    pub n_unknowns: usize,
    pub knowns: *const u32,
    pub n_knowns: usize,
    pub seed: *const f64,
    pub n_seed: usize,
    pub out: *mut f64,
    pub n_out: usize,
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn get_partial_derivatives<M: Model>(
    c: Handle,
    function: &'static str,
    product: Product,
    p: Partials,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let unknowns = slice(log, p.unknowns, p.n_unknowns, "the array of unknowns")?;
            let knowns = slice(log, p.knowns, p.n_knowns, "the array of knowns")?;
            let (seed_len, out_len) = match product {
                Product::Directional => (p.n_knowns, p.n_unknowns),
                Product::Adjoint => (p.n_unknowns, p.n_knowns),
            };
            if (p.n_seed, p.n_out) != (seed_len, out_len) {
                return Err(log.error(&format!(
                    "{} seed values and {} results given; this request needs {seed_len} and {out_len}",
                    p.n_seed, p.n_out
                )));
            }
            let seed = slice(log, p.seed, seed_len, "the seed array")?;
            let out = slice_mut(log, p.out, out_len, "the result array")?;
            core.partial_derivatives(log, product, unknowns, knowns, seed, out)
        })
    }
}

/// A function this FMU does not provide (its capability flags say so).
///
/// # Safety
/// `c` as in the FMI standards.
pub unsafe fn unsupported<M: Model>(c: Handle, function: &'static str, why: &str) -> Status {
    unsafe { call::<M>(c, function, |_, log| Err(log.error(&format!("not supported: {why}")))) }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn get_fmu_state<M: Model>(c: Handle, function: &'static str, state: *mut *mut std::ffi::c_void) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let slot = out(log, state, "FMUstate")?;
            *slot = core.get_state(log, *slot as usize)? as *mut std::ffi::c_void;
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn set_fmu_state<M: Model>(c: Handle, function: &'static str, state: *mut std::ffi::c_void) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            if state.is_null() {
                return Err(log.error("FMUstate is a null pointer"));
            }
            core.set_state(log, state as usize)
        })
    }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn free_fmu_state<M: Model>(c: Handle, function: &'static str, state: *mut *mut std::ffi::c_void) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let slot = out(log, state, "FMUstate")?;
            core.free_state(log, *slot as usize)?;
            *slot = std::ptr::null_mut();
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Handle,
    function: &'static str,
    state: *mut std::ffi::c_void,
    size: *mut usize,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let size = out(log, size, "size")?;
            *size = core.serialize_state(log, state as usize)?.len();
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Handle,
    function: &'static str,
    state: *mut std::ffi::c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let blob = core.serialize_state(log, state as usize)?;
            if size < blob.len() {
                return Err(log.error(&format!(
                    "buffer of {size} bytes is too small for the {}-byte state; ask for its serialized size first",
                    blob.len()
                )));
            }
            let buffer = slice_mut(log, bytes, size, "serializedState")?;
            buffer[..blob.len()].copy_from_slice(&blob);
            Ok(())
        })
    }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Handle,
    function: &'static str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut std::ffi::c_void,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let blob = slice(log, bytes, size, "serializedState")?;
            let slot = out(log, state, "FMUstate")?;
            *slot = core.deserialize_state(log, blob, *slot as usize)? as *mut std::ffi::c_void;
            Ok(())
        })
    }
}

// Model Exchange.

simple!(enter_event_mode, enter_event_mode);
simple!(enter_continuous_time_mode, enter_continuous_time_mode);

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn completed_integrator_step<M: Model>(
    c: Handle,
    function: &'static str,
    enter_event_mode: *mut impl From<bool>,
    terminate_simulation: *mut impl From<bool>,
) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let enter = out(log, enter_event_mode, "enterEventMode")?;
            let terminate = out(log, terminate_simulation, "terminateSimulation")?;
            core.completed_integrator_step(log)?;
            (*enter, *terminate) = (false.into(), false.into());
            Ok(())
        })
    }
}

/// # Safety
/// `c` as in the FMI standards.
pub unsafe fn set_time<M: Model>(c: Handle, function: &'static str, time: f64) -> Status {
    unsafe { call::<M>(c, function, |core, log| core.set_time(log, time)) }
}

/// # Safety
/// Pointers as in the FMI standards.
pub unsafe fn set_continuous_states<M: Model>(c: Handle, function: &'static str, x: *const f64, nx: usize) -> Status {
    unsafe {
        call::<M>(c, function, |core, log| {
            let x = slice(log, x, nx, "x")?;
            core.set_continuous_states(log, x)
        })
    }
}

macro_rules! me_array {
    ($fn_name:ident, $method:ident, $what:literal) => {
        /// # Safety
        /// Pointers as in the FMI standards.
        pub unsafe fn $fn_name<M: Model>(c: Handle, function: &'static str, values: *mut f64, n: usize) -> Status {
            unsafe {
                call::<M>(c, function, |core, log| {
                    let values = slice_mut(log, values, n, $what)?;
                    core.$method(log, values)
                })
            }
        }
    };
}

me_array!(get_continuous_states, get_continuous_states, "x");
me_array!(get_derivatives, get_derivatives, "derivatives");
me_array!(get_event_indicators, get_event_indicators, "eventIndicators");
me_array!(get_nominals_of_continuous_states, get_nominals, "x_nominal");
