//! A randomized FMI call-sequence fuzzer over the C ABI of all three FMUs, through their FMI 2.0 and
//! their FMI 3.0 functions: random sequences of fmi2* calls (fmi2GetDirectionalDerivative and the
//! Model Exchange functions too, on instances of either interface), then of fmi3* calls (the
//! types FMI 3.0 adds, nValues, the out-arguments, adjoint derivatives) in random states with random arguments (null pointers, wrong sizes, unknown value
//! references, NaN/inf/huge values, non-UTF-8 strings, garbage and mutated state blobs, foreign
//! state pointers, wrong communication points, and step sizes from subnormal to 1e9 s). Every call
//! must return fmi2OK, fmi2Warning, fmi2Discard, fmi2Error or fmi2Pending: fmi2Fatal only comes
//! from a panic caught at the boundary, so it fails the test like a crash does, and so does a
//! sequence that runs longer than `FMI_FUZZ_TIMEOUT` seconds (default 20): a hang must fail, not
//! stall CI. An oracle follows each instance through the standards' state machines
//! (`fmi-conformance`): a call their tables refuse in the state it is in, one naming an unknown
//! value reference, and any call without an instance must return Error and leave the serialized
//! FMU state as it was. A failure prints the calls of its sequence. Afterwards a well-formed
//! sequence must still work.
//!
//! Sequence k is drawn from its own seed, so `FMI_FUZZ_FIRST=k FMI_FUZZ_SEQUENCES=1` replays it.
//! CI runs 10 000 sequences per standard; `FMI_FUZZ_SEQUENCES=1000000 cargo test --release -p importer-tests
//! --test fuzz_calls` runs a long campaign. Non-null garbage *instance* pointers are out of scope:
//! no FMU can check memory it does not own without a process-wide registry.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use fmi_conformance::{Description, Deviation, Interface, Standard, State, machine::Machine};
use fmi_layer::state::Phase;
use importer_tests::{Capture, Fmi2CallbackFunctions, RawFmu, deviations};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

type C = *mut c_void;
type St = c_int; // statuses read as plain ints: an out-of-range value must fail the test, not be UB

struct Api {
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> C,
    free: unsafe extern "C" fn(C),
    simple: Vec<unsafe extern "C" fn(C) -> St>,
    setup: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> St,
    get_real: unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> St,
    set_real: unsafe extern "C" fn(C, *const u32, usize, *const f64) -> St,
    get_int: unsafe extern "C" fn(C, *const u32, usize, *mut c_int) -> St,
    set_int: unsafe extern "C" fn(C, *const u32, usize, *const c_int) -> St,
    get_bool: unsafe extern "C" fn(C, *const u32, usize, *mut c_int) -> St,
    set_bool: unsafe extern "C" fn(C, *const u32, usize, *const c_int) -> St,
    get_string: unsafe extern "C" fn(C, *const u32, usize, *mut *const c_char) -> St,
    set_string: unsafe extern "C" fn(C, *const u32, usize, *const *const c_char) -> St,
    do_step: unsafe extern "C" fn(C, f64, f64, c_int) -> St,
    debug: unsafe extern "C" fn(C, c_int, usize, *const *const c_char) -> St,
    get_state: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    set_state: unsafe extern "C" fn(C, *mut c_void) -> St,
    free_state: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    state_size: unsafe extern "C" fn(C, *mut c_void, *mut usize) -> St,
    serialize: unsafe extern "C" fn(C, *mut c_void, *mut c_char, usize) -> St,
    deserialize: unsafe extern "C" fn(C, *const c_char, usize, *mut *mut c_void) -> St,
    status_int: Vec<unsafe extern "C" fn(C, c_int, *mut c_int) -> St>,
    status_real: unsafe extern "C" fn(C, c_int, *mut f64) -> St,
    status_string: unsafe extern "C" fn(C, c_int, *mut *const c_char) -> St,
    directional: unsafe extern "C" fn(C, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> St,
    new_discrete_states: unsafe extern "C" fn(C, *mut fmi_layer::fmi2::types::Fmi2EventInfo) -> St,
    completed_integrator_step: unsafe extern "C" fn(C, c_int, *mut c_int, *mut c_int) -> St,
    set_time: unsafe extern "C" fn(C, f64) -> St,
    set_states: unsafe extern "C" fn(C, *const f64, usize) -> St,
    /// fmi2GetContinuousStates, fmi2GetDerivatives, fmi2GetEventIndicators, fmi2GetNominalsOfContinuousStates.
    me_arrays: Vec<unsafe extern "C" fn(C, *mut f64, usize) -> St>,
}

impl Api {
    fn load(raw: &RawFmu) -> Self {
        Self {
            instantiate: raw.sym("fmi2Instantiate"),
            free: raw.sym("fmi2FreeInstance"),
            simple: SIMPLE.iter().map(|n| raw.sym(n)).collect(),
            setup: raw.sym("fmi2SetupExperiment"),
            get_real: raw.sym("fmi2GetReal"),
            set_real: raw.sym("fmi2SetReal"),
            get_int: raw.sym("fmi2GetInteger"),
            set_int: raw.sym("fmi2SetInteger"),
            get_bool: raw.sym("fmi2GetBoolean"),
            set_bool: raw.sym("fmi2SetBoolean"),
            get_string: raw.sym("fmi2GetString"),
            set_string: raw.sym("fmi2SetString"),
            do_step: raw.sym("fmi2DoStep"),
            debug: raw.sym("fmi2SetDebugLogging"),
            get_state: raw.sym("fmi2GetFMUstate"),
            set_state: raw.sym("fmi2SetFMUstate"),
            free_state: raw.sym("fmi2FreeFMUstate"),
            state_size: raw.sym("fmi2SerializedFMUstateSize"),
            serialize: raw.sym("fmi2SerializeFMUstate"),
            deserialize: raw.sym("fmi2DeSerializeFMUstate"),
            status_int: STATUS_INT.iter().map(|n| raw.sym(n)).collect(),
            status_real: raw.sym("fmi2GetRealStatus"),
            status_string: raw.sym("fmi2GetStringStatus"),
            directional: raw.sym("fmi2GetDirectionalDerivative"),
            new_discrete_states: raw.sym("fmi2NewDiscreteStates"),
            completed_integrator_step: raw.sym("fmi2CompletedIntegratorStep"),
            set_time: raw.sym("fmi2SetTime"),
            set_states: raw.sym("fmi2SetContinuousStates"),
            me_arrays: ME_ARRAYS.iter().map(|n| raw.sym(n)).collect(),
        }
    }
}

const SIMPLE: [&str; 7] = [
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2CancelStep",
    "fmi2EnterEventMode",
    "fmi2EnterContinuousTimeMode",
];

const STATUS_INT: [&str; 3] = ["fmi2GetStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus"];

const ME_ARRAYS: [&str; 4] =
    ["fmi2GetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetNominalsOfContinuousStates"];

/// Communication step sizes: the usual ones, invalid ones, a whole DefaultExperiment (60 s) and
/// more (100 s), runaway ones that must be refused (1e9 s, infinity), and tiny, subnormal and
/// smallest-normal ones.
const STEP_SIZES: &[f64] = &[
    0.01,
    0.01,
    0.005,
    0.0,
    -0.01,
    f64::NAN,
    f64::INFINITY,
    1e9,
    100.0,
    60.0,
    1e-9,
    1e-300,
    5e-324,
    f64::MIN_POSITIVE,
];

fn pick<T: Copy>(rng: &mut ChaCha8Rng, xs: &[T]) -> T {
    xs[(rng.next_u32() as usize) % xs.len()]
}

fn real(rng: &mut ChaCha8Rng) -> f64 {
    match rng.next_u32() % 8 {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 1e308,
        4 => -1.0,
        5 => 0.0,
        _ => (rng.next_u32() as f64 / u32::MAX as f64 - 0.5) * 0.2,
    }
}

/// The calls of the running sequence, for the failure message and the watchdog.
static TRACE: Mutex<Vec<String>> = Mutex::new(Vec::new());
/// Milliseconds since `EPOCH` at which the running sequence started, and its number.
static STARTED_MS: AtomicU64 = AtomicU64::new(u64::MAX);
static RUNNING: AtomicU64 = AtomicU64::new(0);

fn trace_text() -> String {
    TRACE.lock().map(|t| t.join("\n  ")).unwrap_or_else(|_| "(trace unavailable)".into())
}

/// Records a call and fails on anything but OK, Warning, Discard, Error or Pending.
fn check(status: St, what: impl AsRef<str>) {
    let what = what.as_ref();
    if let Ok(mut t) = TRACE.lock() {
        t.push(format!("{what} -> {status}"));
    }
    if !(0..=4).contains(&status) {
        let kind = if status == 5 { "fmi2Fatal (a panic caught at the boundary: a bug)" } else { "not an fmi2Status" };
        panic!(
            "sequence {}: {what} returned {status}, {kind}; its calls:\n  {}",
            RUNNING.load(Ordering::SeqCst),
            trace_text()
        );
    }
}

fn note(what: impl Into<String>) {
    if let Ok(mut t) = TRACE.lock() {
        t.push(what.into());
    }
}

/// Exits the test process with the running sequence's calls when one sequence takes too long.
fn start_watchdog(epoch: Instant, limit: Duration) {
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_millis(200));
            let started = STARTED_MS.load(Ordering::SeqCst);
            let now = epoch.elapsed().as_millis() as u64;
            if started != u64::MAX && now.saturating_sub(started) > limit.as_millis() as u64 {
                eprintln!(
                    "sequence {} still running after {:?}: a call does unbounded work; its calls so far:\n  {}",
                    RUNNING.load(Ordering::SeqCst),
                    limit,
                    trace_text()
                );
                std::process::exit(101);
            }
        }
    });
}

/// The oracle of a sequence: the instance's state as the standards' state machines follow it
/// (`fmi-conformance`), and the check that every call the tables refuse (or that names an
/// unknown value reference, or no instance) returns Error and leaves the instance's serialized
/// FMU state as it was.
struct Oracle<'a> {
    description: &'a Description,
    deviations: &'a [Deviation],
    machine: Option<Machine>,
    /// The instance's serialized FMU state, where it can be read.
    snapshot: &'a dyn Fn(C) -> Option<Vec<u8>>,
}

fn fail(message: String) -> ! {
    panic!("sequence {}: {message}; its calls:\n  {}", RUNNING.load(Ordering::SeqCst), trace_text())
}

impl Oracle<'_> {
    /// Follows a new instance of `interface` (or none, when instantiation returned null).
    fn instantiated(&mut self, c: C, interface: Interface) {
        self.machine = (!c.is_null()).then(|| Machine::new(self.description.standard, interface));
    }

    /// Why the tables refuse `function` on `target` naming `vrs`, if they do, with the instance's
    /// state before the call.
    fn refusal(&self, c: C, target: C, function: &str, vrs: &[u32]) -> Option<(String, Option<Vec<u8>>)> {
        if target.is_null() {
            return Some(("no instance was given".into(), None));
        }
        let machine = self.machine.as_ref()?;
        if machine.state == State::Fatal {
            return None;
        }
        let mut named = Vec::new();
        for &vr in vrs {
            match self.description.variables.iter().find(|v| v.vr == vr) {
                Some(v) => named.push(v),
                None => return Some((format!("value reference {vr} is unknown"), (self.snapshot)(c))),
            }
        }
        let why = machine.refuses(self.description, function, &named, self.deviations)?;
        Some((why, (self.snapshot)(c)))
    }

    /// Makes one call and checks it: `f` calls `function` on `target` (the instance `c`, or null)
    /// naming `vrs`.
    fn call(
        &mut self,
        c: C,
        target: C,
        function: &str,
        vrs: &[u32],
        what: impl AsRef<str>,
        f: impl FnOnce() -> St,
    ) -> St {
        let refused = self.refusal(c, target, function, vrs);
        let status = f();
        let what = what.as_ref();
        check(status, what);
        if let Some((why, before)) = refused {
            if status != 3 {
                fail(format!("{what} returned {status}, but the standard's tables refuse it: {why}"));
            }
            if let Some(before) = before
                && (self.snapshot)(c).as_ref() != Some(&before)
            {
                fail(format!("{what} was refused but changed the instance's state ({why})"));
            }
        }
        if target == c
            && let Some(m) = &mut self.machine
        {
            m.after(function, status);
            if m.unknown {
                let blob =
                    (self.snapshot)(c).unwrap_or_else(|| fail(format!("after {what}: the state cannot be read")));
                let phase = fmi_layer::state::phase_of(&blob).unwrap_or_else(|e| fail(format!("after {what}: {e}")));
                m.resync(state_of(phase, m.standard));
            }
        }
        status
    }
}

/// The standards' state of a phase the layer saved.
fn state_of(phase: Phase, standard: Standard) -> State {
    match phase {
        Phase::Instantiated => State::Instantiated,
        Phase::InitializationMode => State::InitializationMode,
        Phase::StepComplete => State::StepComplete,
        Phase::StepFailed => State::StepFailed,
        Phase::Terminated => State::Terminated,
        // FMI 3.0, section 2.3.1: an Error leaves the instance in Terminated.
        Phase::Error if standard == Standard::Fmi3 => State::Terminated,
        Phase::Error => State::Error,
        Phase::EventMode => State::EventMode,
        Phase::ContinuousTimeMode => State::ContinuousTimeMode,
    }
}

struct Target {
    // Keeps the library loaded for as long as its function pointers are used.
    _raw: RawFmu,
    api: Api,
    guid: CString,
    /// fmuResourceLocation: a packaged controller reads its interface there.
    resources: CString,
    capture: Capture,
    callbacks: Box<Fmi2CallbackFunctions>,
    max_vr: u32,
    name: &'static str,
    description: Description,
    deviations: Vec<Deviation>,
}

impl Target {
    fn open(name: &'static str, max_vr: u32) -> Self {
        let raw = RawFmu::open(name);
        let api = Api::load(&raw);
        let guid = CString::new(raw.guid.clone()).unwrap();
        let resources = raw.resource_uri();
        let capture = Capture::default();
        let callbacks = Box::new(capture.callbacks());
        let description = Description::parse(&raw.model_description).unwrap();
        let deviations = deviations(name);
        Self { _raw: raw, api, guid, resources, capture, callbacks, max_vr, name, description, deviations }
    }

    /// A new instance (null when refused) and the interface asked for.
    fn instantiate(&self, rng: &mut ChaCha8Rng) -> (C, Interface) {
        let bad_guid = CString::new("{not-the-guid}").unwrap();
        let guid = if rng.next_u32().is_multiple_of(10) { &bad_guid } else { &self.guid };
        // Model Exchange (0) a third of the time, an invalid type now and then.
        let kind = pick(rng, &[0, 0, 1, 1, 1, 1, 7]);
        let name: *const c_char = if rng.next_u32().is_multiple_of(20) { null() } else { c"fuzz".as_ptr() };
        let logging = (rng.next_u32() % 2) as c_int;
        let resources = self.resources.as_ptr();
        let c = unsafe { (self.api.instantiate)(name, kind, guid.as_ptr(), resources, &*self.callbacks, 0, logging) };
        (c, if kind == 0 { Interface::ModelExchange } else { Interface::CoSimulation })
    }

    /// The serialized FMU state of `c`.
    fn snapshot(&self, c: C) -> Option<Vec<u8>> {
        let a = &self.api;
        let mut s = null_mut();
        let mut size = 0usize;
        unsafe {
            if (a.get_state)(c, &mut s) != 0 || (a.state_size)(c, s, &mut size) != 0 {
                return None;
            }
            let mut bytes = vec![0u8; size];
            let status = (a.serialize)(c, s, bytes.as_mut_ptr() as *mut c_char, size);
            (a.free_state)(c, &mut s);
            (status == 0).then_some(bytes)
        }
    }

    /// One random sequence; returns the number of calls made.
    /// `n` value references, most of them the FMU's or just past them, one in five anything.
    fn value_references(&self, rng: &mut ChaCha8Rng, n: usize) -> Vec<u32> {
        (0..n)
            .map(|_| if rng.next_u32().is_multiple_of(5) { rng.next_u32() } else { rng.next_u32() % (self.max_vr + 1) })
            .collect()
    }

    fn sequence(&self, rng: &mut ChaCha8Rng) -> usize {
        let a = &self.api;
        let snapshot = |c: C| self.snapshot(c);
        let mut o =
            Oracle { description: &self.description, deviations: &self.deviations, machine: None, snapshot: &snapshot };
        let (mut c, interface) = self.instantiate(rng);
        o.instantiated(c, interface);
        note(format!("{}: fmi2Instantiate -> {}", self.name, if c.is_null() { "null" } else { "an instance" }));
        let mut states: Vec<*mut c_void> = Vec::new();
        let mut blob: Vec<u8> = Vec::new();
        let mut t = 0.0;
        let len = 1 + rng.next_u32() as usize % 40;
        for _ in 0..len {
            // Now and then the null instance: every function must refuse it.
            let target = if rng.next_u32().is_multiple_of(25) { null_mut() } else { c };
            let n = (rng.next_u32() % 4) as usize;
            let vrs = self.value_references(rng, n);
            let null_arrays = rng.next_u32().is_multiple_of(15);
            let vr_ptr = if null_arrays { null() } else { vrs.as_ptr() };
            unsafe {
                match rng.next_u32() % 29 {
                    0..=4 => {
                        let i = rng.next_u32() as usize % a.simple.len();
                        o.call(c, target, SIMPLE[i], &[], SIMPLE[i], || (a.simple[i])(target));
                    }
                    5 => {
                        let (tol_on, tol, start, stop_on, stop) = (
                            (rng.next_u32() % 2) as c_int,
                            real(rng),
                            real(rng),
                            (rng.next_u32() % 2) as c_int,
                            real(rng),
                        );
                        o.call(
                            c,
                            target,
                            "fmi2SetupExperiment",
                            &[],
                            format!("fmi2SetupExperiment({tol_on}, {tol}, {start}, {stop_on}, {stop})"),
                            || (a.setup)(target, tol_on, tol, start, stop_on, stop),
                        );
                    }
                    6 => {
                        let v: Vec<f64> = (0..n).map(|_| real(rng)).collect();
                        let what = format!("fmi2SetReal({vrs:?}, {v:?}, null arrays {null_arrays})");
                        o.call(c, target, "fmi2SetReal", &vrs, what, || {
                            (a.set_real)(target, vr_ptr, n, if null_arrays { null() } else { v.as_ptr() })
                        });
                    }
                    7 => {
                        let mut v = vec![0.0; n];
                        let what = format!("fmi2GetReal({vrs:?}, null arrays {null_arrays})");
                        o.call(c, target, "fmi2GetReal", &vrs, what, || {
                            (a.get_real)(target, vr_ptr, n, if null_arrays { null_mut() } else { v.as_mut_ptr() })
                        });
                    }
                    8 => {
                        let v: Vec<c_int> = (0..n).map(|_| pick(rng, &[0, 1, 2, -5, 6, i32::MAX, i32::MIN])).collect();
                        let what = format!("fmi2SetInteger({vrs:?}, {v:?})");
                        o.call(c, target, "fmi2SetInteger", &vrs, what, || (a.set_int)(target, vr_ptr, n, v.as_ptr()));
                    }
                    9 => {
                        let mut v = vec![0; n];
                        let what = format!("fmi2GetInteger({vrs:?})");
                        o.call(c, target, "fmi2GetInteger", &vrs, what, || {
                            (a.get_int)(target, vr_ptr, n, v.as_mut_ptr())
                        });
                    }
                    10 => {
                        let v: Vec<c_int> = (0..n).map(|_| pick(rng, &[0, 1, 2, -1])).collect();
                        let what = format!("fmi2SetBoolean({vrs:?}, {v:?})");
                        o.call(c, target, "fmi2SetBoolean", &vrs, what, || (a.set_bool)(target, vr_ptr, n, v.as_ptr()));
                    }
                    11 => {
                        let mut v = vec![0; n];
                        let what = format!("fmi2GetBoolean({vrs:?})");
                        o.call(c, target, "fmi2GetBoolean", &vrs, what, || {
                            (a.get_bool)(target, vr_ptr, n, v.as_mut_ptr())
                        });
                    }
                    12 => {
                        let bad = [0xffu8, 0xfe, 0];
                        let strings: Vec<*const c_char> = (0..n)
                            .map(|_| {
                                pick(
                                    rng,
                                    &[
                                        c"/tmp/fuzz-weights.json".as_ptr(),
                                        bad.as_ptr() as *const c_char,
                                        null(),
                                        c"".as_ptr(),
                                    ],
                                )
                            })
                            .collect();
                        let what = format!("fmi2SetString({vrs:?})");
                        o.call(c, target, "fmi2SetString", &vrs, what, || {
                            (a.set_string)(target, vr_ptr, n, strings.as_ptr())
                        });
                    }
                    13 => {
                        let mut v = vec![null(); n];
                        let what = format!("fmi2GetString({vrs:?})");
                        o.call(c, target, "fmi2GetString", &vrs, what, || {
                            (a.get_string)(target, vr_ptr, n, v.as_mut_ptr())
                        });
                    }
                    14 | 15 => {
                        let tc = pick(rng, &[t, t, t, 0.0, t + 0.01, f64::NAN, -1.0]);
                        let h = pick(rng, STEP_SIZES);
                        let s = o.call(c, target, "fmi2DoStep", &[], format!("fmi2DoStep({tc:e}, {h:e})"), || {
                            (a.do_step)(target, tc, h, 1)
                        });
                        if s <= 1 {
                            t = tc + h;
                        }
                    }
                    16 => {
                        let bad = [0xc3u8, 0];
                        let cats = [
                            c"logEvents".as_ptr(),
                            c"logAll".as_ptr(),
                            c"nonsense%s".as_ptr(),
                            bad.as_ptr() as *const c_char,
                        ];
                        let chosen: Vec<*const c_char> = (0..n).map(|_| pick(rng, &cats)).collect();
                        let on = (rng.next_u32() % 2) as c_int;
                        o.call(c, target, "fmi2SetDebugLogging", &[], "fmi2SetDebugLogging", || {
                            (a.debug)(target, on, n, if null_arrays { null() } else { chosen.as_ptr() })
                        });
                    }
                    17 => {
                        let mut s = null_mut();
                        o.call(c, target, "fmi2GetFMUstate", &[], "fmi2GetFMUstate", || {
                            (a.get_state)(target, if null_arrays { null_mut() } else { &mut s })
                        });
                        if !s.is_null() {
                            states.push(s);
                        }
                    }
                    18 => {
                        let s = if !states.is_empty() && !rng.next_u32().is_multiple_of(4) {
                            states[rng.next_u32() as usize % states.len()]
                        } else {
                            pick(rng, &[null_mut(), 0x1000usize as *mut c_void, 0xdead_beefusize as *mut c_void])
                        };
                        o.call(c, target, "fmi2SetFMUstate", &[], "fmi2SetFMUstate", || (a.set_state)(target, s));
                    }
                    19 => {
                        if !states.is_empty() {
                            let i = rng.next_u32() as usize % states.len();
                            let mut s = states[i];
                            let r = o.call(c, target, "fmi2FreeFMUstate", &[], "fmi2FreeFMUstate", || {
                                (a.free_state)(target, &mut s)
                            });
                            if r == 0 {
                                states.swap_remove(i);
                            }
                        } else {
                            let mut garbage = 0x2000usize as *mut c_void;
                            o.call(c, target, "fmi2FreeFMUstate", &[], "fmi2FreeFMUstate", || {
                                (a.free_state)(target, &mut garbage)
                            });
                        }
                    }
                    20 => {
                        let s = states.first().copied().unwrap_or(0x3000usize as *mut c_void);
                        let mut size = 0usize;
                        o.call(c, target, "fmi2SerializedFMUstateSize", &[], "fmi2SerializedFMUstateSize", || {
                            (a.state_size)(target, s, &mut size)
                        });
                        let mut buf = vec![0u8; size.min(1 << 20)];
                        let given = pick(rng, &[buf.len(), buf.len().saturating_sub(1), 0]);
                        let r = o.call(c, target, "fmi2SerializeFMUstate", &[], "fmi2SerializeFMUstate", || {
                            (a.serialize)(target, s, buf.as_mut_ptr() as *mut c_char, given.min(buf.len()))
                        });
                        if r == 0 {
                            blob = buf;
                        }
                    }
                    21 => {
                        // A valid blob, a mutated one, a truncated one, or garbage.
                        let mut bytes = if blob.is_empty() || rng.next_u32().is_multiple_of(4) {
                            (0..rng.next_u32() % 200).map(|_| rng.next_u32() as u8).collect()
                        } else {
                            blob.clone()
                        };
                        if !bytes.is_empty() && rng.next_u32().is_multiple_of(2) {
                            let i = rng.next_u32() as usize % bytes.len();
                            bytes[i] ^= 1 << (rng.next_u32() % 8);
                        }
                        if !bytes.is_empty() && rng.next_u32().is_multiple_of(4) {
                            bytes.truncate(rng.next_u32() as usize % bytes.len());
                        }
                        let mut s = null_mut();
                        o.call(c, target, "fmi2DeSerializeFMUstate", &[], "fmi2DeSerializeFMUstate", || {
                            (a.deserialize)(target, bytes.as_ptr() as *const c_char, bytes.len(), &mut s)
                        });
                        if !s.is_null() {
                            states.push(s);
                        }
                    }
                    22 => {
                        let kind = pick(rng, &[0, 1, 2, 3, 7, -1]);
                        let mut vi = 0;
                        let mut vr = 0.0;
                        let mut vs = null();
                        let i = rng.next_u32() as usize % a.status_int.len();
                        let name = STATUS_INT[i];
                        o.call(c, target, name, &[], name, || {
                            (a.status_int[i])(target, kind, if null_arrays { null_mut() } else { &mut vi })
                        });
                        o.call(c, target, "fmi2GetRealStatus", &[], "fmi2GetRealStatus", || {
                            (a.status_real)(target, kind, &mut vr)
                        });
                        o.call(c, target, "fmi2GetStringStatus", &[], "fmi2GetStringStatus", || {
                            (a.status_string)(target, kind, &mut vs)
                        });
                    }
                    23 => {
                        // Unknowns and knowns drawn alike, a direction of any value.
                        let k = (rng.next_u32() % 6) as usize;
                        let knowns = self.value_references(rng, k);
                        let seed: Vec<f64> = (0..k).map(|_| real(rng)).collect();
                        let mut out = vec![0.0; n];
                        let what = format!("fmi2GetDirectionalDerivative({vrs:?}, {knowns:?}, {seed:?})");
                        o.call(c, target, "fmi2GetDirectionalDerivative", &[], what, || {
                            (a.directional)(
                                target,
                                vr_ptr,
                                n,
                                if null_arrays { null() } else { knowns.as_ptr() },
                                k,
                                if null_arrays { null() } else { seed.as_ptr() },
                                if null_arrays { null_mut() } else { out.as_mut_ptr() },
                            )
                        });
                    }
                    24 => {
                        let mut info = fmi_layer::fmi2::types::Fmi2EventInfo::default();
                        o.call(c, target, "fmi2NewDiscreteStates", &[], "fmi2NewDiscreteStates", || {
                            (a.new_discrete_states)(target, if null_arrays { null_mut() } else { &mut info })
                        });
                        let (mut enter, mut stop) = (0, 0);
                        o.call(c, target, "fmi2CompletedIntegratorStep", &[], "fmi2CompletedIntegratorStep", || {
                            (a.completed_integrator_step)(
                                target,
                                1,
                                &mut enter,
                                if null_arrays { null_mut() } else { &mut stop },
                            )
                        });
                    }
                    25 => {
                        let any = real(rng);
                        let time = pick(rng, &[t, t + 0.01, any, f64::NAN, 1e300]);
                        o.call(c, target, "fmi2SetTime", &[], format!("fmi2SetTime({time:e})"), || {
                            (a.set_time)(target, time)
                        });
                    }
                    26 => {
                        let k = pick(rng, &[4usize, 4, 4, 3, 5, 0]);
                        let x: Vec<f64> = (0..k).map(|_| real(rng)).collect();
                        let what = format!("fmi2SetContinuousStates({x:?})");
                        o.call(c, target, "fmi2SetContinuousStates", &[], what, || {
                            (a.set_states)(target, if null_arrays { null() } else { x.as_ptr() }, k)
                        });
                    }
                    27 => {
                        let i = rng.next_u32() as usize % a.me_arrays.len();
                        let k = pick(rng, &[4usize, 2, 2, 3, 5, 0]);
                        let mut v = vec![0.0; k];
                        o.call(c, target, ME_ARRAYS[i], &[], format!("{}({k})", ME_ARRAYS[i]), || {
                            (a.me_arrays[i])(target, if null_arrays { null_mut() } else { v.as_mut_ptr() }, k)
                        });
                    }
                    _ => {
                        // Re-instantiate now and then (the old instance is freed first).
                        (a.free)(c);
                        states.clear();
                        let (fresh, interface) = self.instantiate(rng);
                        c = fresh;
                        o.instantiated(c, interface);
                        note(format!(
                            "fmi2FreeInstance, then fmi2Instantiate -> {}",
                            if c.is_null() { "null" } else { "an instance" }
                        ));
                        t = 0.0;
                    }
                }
            }
        }
        unsafe {
            for mut s in states {
                (a.free_state)(c, &mut s);
            }
            (a.free)(c);
        }
        self.capture.take();
        len
    }

    /// The well-formed sequence that must work after any amount of abuse.
    fn well_formed(&self) {
        let a = &self.api;
        unsafe {
            let c =
                (a.instantiate)(c"ok".as_ptr(), 1, self.guid.as_ptr(), self.resources.as_ptr(), &*self.callbacks, 0, 0);
            assert!(!c.is_null(), "{:?}", self.capture.take());
            assert_eq!((a.setup)(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!((a.simple[0])(c), 0);
            assert_eq!((a.simple[1])(c), 0);
            let mut t = 0.0;
            for _ in 0..20 {
                assert_eq!((a.do_step)(c, t, 0.01, 1), 0);
                t += 0.01;
            }
            let mut v = [0.0];
            assert_eq!((a.get_real)(c, &1, 1, v.as_mut_ptr()), 0);
            assert!(v[0].is_finite());
            assert_eq!((a.simple[2])(c), 0);
            (a.free)(c);
            if self.name.ends_with("Controller") {
                return;
            }
            // The plants under Model Exchange: initialize, one event iteration, a few Euler steps.
            let c =
                (a.instantiate)(c"ok".as_ptr(), 0, self.guid.as_ptr(), self.resources.as_ptr(), &*self.callbacks, 0, 0);
            assert!(!c.is_null(), "{:?}", self.capture.take());
            assert_eq!((a.simple[0])(c), 0);
            assert_eq!((a.simple[1])(c), 0);
            let mut info = fmi_layer::fmi2::types::Fmi2EventInfo::default();
            assert_eq!((a.new_discrete_states)(c, &mut info), 0);
            assert_eq!((a.simple[6])(c), 0);
            let (mut x, mut dx) = ([0.0; 4], [0.0; 4]);
            assert_eq!((a.me_arrays[0])(c, x.as_mut_ptr(), 4), 0);
            for k in 1..=20 {
                assert_eq!((a.me_arrays[1])(c, dx.as_mut_ptr(), 4), 0);
                (0..4).for_each(|i| x[i] += 1e-3 * dx[i]);
                assert_eq!((a.set_time)(c, k as f64 * 1e-3), 0);
                assert_eq!((a.set_states)(c, x.as_ptr(), 4), 0);
            }
            assert!(x.iter().all(|v| v.is_finite()));
            assert_eq!((a.simple[2])(c), 0);
            (a.free)(c);
        }
    }
}

#[test]
fn random_call_sequences_never_crash_hang_or_go_fatal_and_leave_the_fmus_usable() {
    let env = |name: &str, default: u64| std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default);
    let total = env("FMI_FUZZ_SEQUENCES", 10_000) as usize;
    let first = env("FMI_FUZZ_FIRST", 0) as usize;
    let epoch = Instant::now();
    start_watchdog(epoch, Duration::from_secs(env("FMI_FUZZ_TIMEOUT", 20)));
    // Value references go a little past each model's largest.
    // CartPoleController: a controller packaged for an interface file (scripts/build packages the shipped ones).
    let targets = [
        Target::open("Pendubot", 36),
        Target::open("ADHDPController", 95),
        Target::open("CartPole", 32),
        Target::open("CartPoleController", 34),
    ];
    let mut calls = 0;
    for k in first..first + total {
        let target = &targets[k % targets.len()];
        let mut rng = ChaCha8Rng::seed_from_u64(2026u64.wrapping_mul(1_000_003).wrapping_add(k as u64));
        TRACE.lock().unwrap().clear();
        RUNNING.store(k as u64, Ordering::SeqCst);
        STARTED_MS.store(epoch.elapsed().as_millis() as u64, Ordering::SeqCst);
        calls += target.sequence(&mut rng);
        if k % 500 == 0 {
            target.well_formed();
        }
        STARTED_MS.store(u64::MAX, Ordering::SeqCst);
    }
    for t in &targets {
        t.well_formed();
    }
    // The same libraries through their FMI 3.0 functions.
    let targets3 = [
        Target3::open("Pendubot", 36),
        Target3::open("ADHDPController", 95),
        Target3::open("CartPole", 32),
        Target3::open("CartPoleController", 34),
    ];
    for k in first..first + total {
        let target = &targets3[k % targets3.len()];
        let mut rng = ChaCha8Rng::seed_from_u64(3026u64.wrapping_mul(1_000_003).wrapping_add(k as u64));
        TRACE.lock().unwrap().clear();
        RUNNING.store(k as u64, Ordering::SeqCst);
        STARTED_MS.store(epoch.elapsed().as_millis() as u64, Ordering::SeqCst);
        calls += target.sequence(&mut rng);
        STARTED_MS.store(u64::MAX, Ordering::SeqCst);
    }
    for t in &targets3 {
        t.well_formed();
    }
    eprintln!("{total} sequences from {first} per standard, {calls} calls, {:.1} s", epoch.elapsed().as_secs_f64());
}

/// FMI 3.0 log messages go nowhere: the fuzzer checks statuses, not texts.
unsafe extern "C" fn ignore(_: *mut c_void, _: c_int, _: *const c_char, _: *const c_char) {}

type Log3 = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

struct Api3 {
    instantiate_cs: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        u8,
        u8,
        *const u32,
        usize,
        *mut c_void,
        Option<Log3>,
        *const c_void,
    ) -> C,
    instantiate_me:
        unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<Log3>) -> C,
    free: unsafe extern "C" fn(C),
    simple: Vec<unsafe extern "C" fn(C) -> St>,
    enter_init: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> St,
    get_f64: unsafe extern "C" fn(C, *const u32, usize, *mut f64, usize) -> St,
    set_f64: unsafe extern "C" fn(C, *const u32, usize, *const f64, usize) -> St,
    get_i32: unsafe extern "C" fn(C, *const u32, usize, *mut i32, usize) -> St,
    set_i32: unsafe extern "C" fn(C, *const u32, usize, *const i32, usize) -> St,
    get_i64: unsafe extern "C" fn(C, *const u32, usize, *mut i64, usize) -> St,
    set_i64: unsafe extern "C" fn(C, *const u32, usize, *const i64, usize) -> St,
    get_bool: unsafe extern "C" fn(C, *const u32, usize, *mut u8, usize) -> St,
    set_bool: unsafe extern "C" fn(C, *const u32, usize, *const u8, usize) -> St,
    set_string: unsafe extern "C" fn(C, *const u32, usize, *const *const c_char, usize) -> St,
    get_string: unsafe extern "C" fn(C, *const u32, usize, *mut *const c_char, usize) -> St,
    other: Vec<unsafe extern "C" fn(C, *const u32, usize, *mut c_void, usize) -> St>,
    do_step: unsafe extern "C" fn(C, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> St,
    update: unsafe extern "C" fn(C, *mut u8, *mut u8, *mut u8, *mut u8, *mut u8, *mut f64) -> St,
    partials:
        Vec<unsafe extern "C" fn(C, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> St>,
    get_state: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    set_state: unsafe extern "C" fn(C, *mut c_void) -> St,
    free_state: unsafe extern "C" fn(C, *mut *mut c_void) -> St,
    serialize: unsafe extern "C" fn(C, *mut c_void, *mut u8, usize) -> St,
    state_size: unsafe extern "C" fn(C, *mut c_void, *mut usize) -> St,
    deserialize: unsafe extern "C" fn(C, *const u8, usize, *mut *mut c_void) -> St,
    set_time: unsafe extern "C" fn(C, f64) -> St,
    set_states: unsafe extern "C" fn(C, *const f64, usize) -> St,
    arrays: Vec<unsafe extern "C" fn(C, *mut f64, usize) -> St>,
    counts: Vec<unsafe extern "C" fn(C, *mut usize) -> St>,
}

const SIMPLE3: [&str; 9] = [
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3EnterContinuousTimeMode",
    "fmi3EnterStepMode",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3EvaluateDiscreteStates",
];

/// Gets and sets of the types no variable of these FMUs has.
const OTHER3: [&str; 5] = ["fmi3GetFloat32", "fmi3SetUInt8", "fmi3GetUInt64", "fmi3SetBinary", "fmi3GetClock"];
const ARRAYS3: [&str; 4] = [
    "fmi3GetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetNominalsOfContinuousStates",
];
const COUNTS3: [&str; 2] = ["fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators"];

impl Api3 {
    fn load(raw: &RawFmu) -> Self {
        Self {
            instantiate_cs: raw.sym("fmi3InstantiateCoSimulation"),
            instantiate_me: raw.sym("fmi3InstantiateModelExchange"),
            free: raw.sym("fmi3FreeInstance"),
            simple: SIMPLE3.iter().map(|n| raw.sym(n)).collect(),
            enter_init: raw.sym("fmi3EnterInitializationMode"),
            get_f64: raw.sym("fmi3GetFloat64"),
            set_f64: raw.sym("fmi3SetFloat64"),
            get_i32: raw.sym("fmi3GetInt32"),
            set_i32: raw.sym("fmi3SetInt32"),
            get_i64: raw.sym("fmi3GetInt64"),
            set_i64: raw.sym("fmi3SetInt64"),
            get_bool: raw.sym("fmi3GetBoolean"),
            set_bool: raw.sym("fmi3SetBoolean"),
            set_string: raw.sym("fmi3SetString"),
            get_string: raw.sym("fmi3GetString"),
            other: OTHER3.iter().map(|n| raw.sym(n)).collect(),
            do_step: raw.sym("fmi3DoStep"),
            update: raw.sym("fmi3UpdateDiscreteStates"),
            partials: ["fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative"].iter().map(|n| raw.sym(n)).collect(),
            get_state: raw.sym("fmi3GetFMUState"),
            set_state: raw.sym("fmi3SetFMUState"),
            free_state: raw.sym("fmi3FreeFMUState"),
            serialize: raw.sym("fmi3SerializeFMUState"),
            state_size: raw.sym("fmi3SerializedFMUStateSize"),
            deserialize: raw.sym("fmi3DeserializeFMUState"),
            set_time: raw.sym("fmi3SetTime"),
            set_states: raw.sym("fmi3SetContinuousStates"),
            arrays: ARRAYS3.iter().map(|n| raw.sym(n)).collect(),
            counts: COUNTS3.iter().map(|n| raw.sym(n)).collect(),
        }
    }
}

struct Target3 {
    _raw: RawFmu,
    api: Api3,
    token: CString,
    /// resourcePath: a packaged controller reads its interface there.
    resources: CString,
    max_vr: u32,
    name: &'static str,
    description: Description,
    deviations: Vec<Deviation>,
}

impl Target3 {
    fn open(name: &'static str, max_vr: u32) -> Self {
        let raw = RawFmu::open3(name);
        let api = Api3::load(&raw);
        let token = CString::new(raw.guid.clone()).unwrap();
        let resources = CString::new(format!("{}/resources/", raw.dir.path().display())).unwrap();
        let description = Description::parse(&raw.model_description).unwrap();
        Self { _raw: raw, api, token, resources, max_vr, name, description, deviations: deviations(name) }
    }

    /// The serialized FMU state of `c`.
    fn snapshot(&self, c: C) -> Option<Vec<u8>> {
        let a = &self.api;
        let mut s = null_mut();
        let mut size = 0usize;
        unsafe {
            if (a.get_state)(c, &mut s) != 0 || (a.state_size)(c, s, &mut size) != 0 {
                return None;
            }
            let mut bytes = vec![0u8; size];
            let status = (a.serialize)(c, s, bytes.as_mut_ptr(), size);
            (a.free_state)(c, &mut s);
            (status == 0).then_some(bytes)
        }
    }

    /// A new instance (null when refused) and the interface asked for.
    fn instantiate(&self, rng: &mut ChaCha8Rng) -> (C, Interface) {
        let bad = c"{not-the-token}";
        let token = if rng.next_u32().is_multiple_of(10) { bad.as_ptr() } else { self.token.as_ptr() };
        let name: *const c_char = if rng.next_u32().is_multiple_of(20) { null() } else { c"fuzz".as_ptr() };
        let log = if rng.next_u32().is_multiple_of(3) { None } else { Some(ignore as Log3) };
        let logging = (rng.next_u32() % 2) as u8;
        unsafe {
            if rng.next_u32().is_multiple_of(3) {
                let resources = self.resources.as_ptr();
                (
                    (self.api.instantiate_me)(name, token, resources, 0, logging, null_mut(), log),
                    Interface::ModelExchange,
                )
            } else {
                let events = u8::from(rng.next_u32().is_multiple_of(10));
                let c = (self.api.instantiate_cs)(
                    name,
                    token,
                    self.resources.as_ptr(),
                    0,
                    logging,
                    events,
                    0,
                    null(),
                    0,
                    null_mut(),
                    log,
                    null(),
                );
                (c, Interface::CoSimulation)
            }
        }
    }

    /// `n` value references: the FMU's, just past them, `time`'s, or anything.
    fn value_references(&self, rng: &mut ChaCha8Rng, n: usize) -> Vec<u32> {
        (0..n)
            .map(|_| match rng.next_u32() % 10 {
                0 => rng.next_u32(),
                1 => 65_535,
                _ => rng.next_u32() % (self.max_vr + 1),
            })
            .collect()
    }

    fn sequence(&self, rng: &mut ChaCha8Rng) -> usize {
        let a = &self.api;
        let snapshot = |c: C| self.snapshot(c);
        let mut o =
            Oracle { description: &self.description, deviations: &self.deviations, machine: None, snapshot: &snapshot };
        let (mut c, interface) = self.instantiate(rng);
        o.instantiated(c, interface);
        note(format!("{} (FMI 3.0): instantiate -> {}", self.name, if c.is_null() { "null" } else { "an instance" }));
        let mut states: Vec<*mut c_void> = Vec::new();
        let mut blob: Vec<u8> = Vec::new();
        let mut t = 0.0;
        let len = 1 + rng.next_u32() as usize % 40;
        for _ in 0..len {
            let target = if rng.next_u32().is_multiple_of(25) { null_mut() } else { c };
            let n = (rng.next_u32() % 4) as usize;
            let vrs = self.value_references(rng, n);
            // nValues: mostly n, sometimes off by one.
            let nv = if rng.next_u32().is_multiple_of(8) { n + 1 } else { n };
            let null_arrays = rng.next_u32().is_multiple_of(15);
            let vr_ptr = if null_arrays { null() } else { vrs.as_ptr() };
            unsafe {
                match rng.next_u32() % 22 {
                    0..=3 => {
                        let i = rng.next_u32() as usize % a.simple.len();
                        o.call(c, target, SIMPLE3[i], &[], SIMPLE3[i], || (a.simple[i])(target));
                    }
                    4 => {
                        let (tol, start, stop) = (real(rng), real(rng), real(rng));
                        let (on1, on2) = ((rng.next_u32() % 2) as u8, (rng.next_u32() % 2) as u8);
                        let what = format!("fmi3EnterInitializationMode({start}, {stop})");
                        o.call(c, target, "fmi3EnterInitializationMode", &[], what, || {
                            (a.enter_init)(target, on1, tol, start, on2, stop)
                        });
                    }
                    5 => {
                        let v: Vec<f64> = (0..nv).map(|_| real(rng)).collect();
                        let what = format!("fmi3SetFloat64({vrs:?}, {v:?})");
                        o.call(c, target, "fmi3SetFloat64", &vrs, what, || {
                            (a.set_f64)(target, vr_ptr, n, v.as_ptr(), nv)
                        });
                    }
                    6 => {
                        let mut v = vec![0.0; nv];
                        let what = format!("fmi3GetFloat64({vrs:?})");
                        o.call(c, target, "fmi3GetFloat64", &vrs, what, || {
                            (a.get_f64)(target, vr_ptr, n, v.as_mut_ptr(), nv)
                        });
                    }
                    7 => {
                        let v: Vec<i32> = (0..nv).map(|_| pick(rng, &[0, 1, 2, -5, i32::MAX, i32::MIN])).collect();
                        let what = format!("fmi3SetInt32({vrs:?}, {v:?})");
                        o.call(c, target, "fmi3SetInt32", &vrs, what, || {
                            (a.set_i32)(target, vr_ptr, n, v.as_ptr(), nv)
                        });
                        let mut w = vec![0; nv];
                        o.call(c, target, "fmi3GetInt32", &vrs, "fmi3GetInt32", || {
                            (a.get_i32)(target, vr_ptr, n, w.as_mut_ptr(), nv)
                        });
                    }
                    8 => {
                        let v: Vec<i64> = (0..nv).map(|_| pick(rng, &[0, 1, 2, -1, i64::MAX, 1 << 40])).collect();
                        let what = format!("fmi3SetInt64({vrs:?}, {v:?})");
                        o.call(c, target, "fmi3SetInt64", &vrs, what, || {
                            (a.set_i64)(target, vr_ptr, n, v.as_ptr(), nv)
                        });
                        let mut w = vec![0; nv];
                        o.call(c, target, "fmi3GetInt64", &vrs, "fmi3GetInt64", || {
                            (a.get_i64)(target, vr_ptr, n, w.as_mut_ptr(), nv)
                        });
                    }
                    9 => {
                        let v: Vec<u8> = (0..nv).map(|_| pick(rng, &[0, 1, 2, 255])).collect();
                        let what = format!("fmi3SetBoolean({vrs:?}, {v:?})");
                        o.call(c, target, "fmi3SetBoolean", &vrs, what, || {
                            (a.set_bool)(target, vr_ptr, n, v.as_ptr(), nv)
                        });
                        let mut w = vec![0; nv];
                        o.call(c, target, "fmi3GetBoolean", &vrs, "fmi3GetBoolean", || {
                            (a.get_bool)(target, vr_ptr, n, w.as_mut_ptr(), nv)
                        });
                    }
                    10 => {
                        let bad = [0xffu8, 0xfe, 0];
                        let strings: Vec<*const c_char> = (0..nv)
                            .map(|_| pick(rng, &[c"/tmp/fuzz3.json".as_ptr(), bad.as_ptr().cast(), null()]))
                            .collect();
                        let what = format!("fmi3SetString({vrs:?})");
                        o.call(c, target, "fmi3SetString", &vrs, what, || {
                            (a.set_string)(target, vr_ptr, n, strings.as_ptr(), nv)
                        });
                        let mut w = vec![null(); nv];
                        o.call(c, target, "fmi3GetString", &vrs, "fmi3GetString", || {
                            (a.get_string)(target, vr_ptr, n, w.as_mut_ptr(), nv)
                        });
                    }
                    11 => {
                        let i = rng.next_u32() as usize % a.other.len();
                        let mut buf = [0u64; 4];
                        // No variable has these types: any value reference named is refused.
                        o.call(c, target, OTHER3[i], &vrs, format!("{}({vrs:?})", OTHER3[i]), || {
                            (a.other[i])(target, vr_ptr, n, buf.as_mut_ptr().cast(), nv)
                        });
                    }
                    12 | 13 => {
                        let tc = pick(rng, &[t, t, t, 0.0, t + 0.01, f64::NAN]);
                        let h = pick(rng, STEP_SIZES);
                        let (mut f, mut last) = ([0u8; 3], 0.0);
                        let [e, s, r] = &mut f;
                        let stop: *mut u8 = if null_arrays { null_mut() } else { s };
                        let st = o.call(c, target, "fmi3DoStep", &[], format!("fmi3DoStep({tc:e}, {h:e})"), || {
                            (a.do_step)(target, tc, h, 1, e, stop, r, &mut last)
                        });
                        if st <= 1 {
                            t = tc + h;
                        }
                    }
                    14 => {
                        let (mut f, mut next) = ([0u8; 5], 0.0);
                        let [p, q, r, s, u] = &mut f;
                        let first: *mut u8 = if null_arrays { null_mut() } else { p };
                        o.call(c, target, "fmi3UpdateDiscreteStates", &[], "fmi3UpdateDiscreteStates", || {
                            (a.update)(target, first, q, r, s, u, &mut next)
                        });
                    }
                    15 => {
                        let k = (rng.next_u32() % 6) as usize;
                        let knowns = self.value_references(rng, k);
                        let (ns, no) = (rng.next_u32() as usize % 6, rng.next_u32() as usize % 6);
                        let seed: Vec<f64> = (0..ns).map(|_| real(rng)).collect();
                        let mut out = vec![0.0; no];
                        let i = rng.next_u32() as usize % 2;
                        let name = ["fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative"][i];
                        let what = format!("{name}({vrs:?}, {knowns:?}, {ns}, {no})");
                        o.call(c, target, name, &[], what, || {
                            (a.partials[i])(
                                target,
                                vr_ptr,
                                n,
                                knowns.as_ptr(),
                                k,
                                seed.as_ptr(),
                                ns,
                                out.as_mut_ptr(),
                                no,
                            )
                        });
                    }
                    16 => {
                        let mut s = null_mut();
                        o.call(c, target, "fmi3GetFMUState", &[], "fmi3GetFMUState", || (a.get_state)(target, &mut s));
                        if !s.is_null() {
                            states.push(s);
                            let mut size = 0usize;
                            o.call(c, target, "fmi3SerializedFMUStateSize", &[], "fmi3SerializedFMUStateSize", || {
                                (a.state_size)(target, s, &mut size)
                            });
                            let mut buf = vec![0u8; size.min(1 << 20)];
                            let r = o.call(c, target, "fmi3SerializeFMUState", &[], "fmi3SerializeFMUState", || {
                                (a.serialize)(target, s, buf.as_mut_ptr(), buf.len())
                            });
                            if r == 0 {
                                blob = buf;
                            }
                        }
                    }
                    17 => {
                        let s = if !states.is_empty() && !rng.next_u32().is_multiple_of(4) {
                            states[rng.next_u32() as usize % states.len()]
                        } else {
                            pick(rng, &[null_mut(), 0x1000usize as *mut c_void])
                        };
                        o.call(c, target, "fmi3SetFMUState", &[], "fmi3SetFMUState", || (a.set_state)(target, s));
                    }
                    18 => {
                        let mut bytes = blob.clone();
                        if !bytes.is_empty() && rng.next_u32().is_multiple_of(2) {
                            let i = rng.next_u32() as usize % bytes.len();
                            bytes[i] ^= 1 << (rng.next_u32() % 8);
                        }
                        let mut s = null_mut();
                        o.call(c, target, "fmi3DeserializeFMUState", &[], "fmi3DeserializeFMUState", || {
                            (a.deserialize)(target, bytes.as_ptr(), bytes.len(), &mut s)
                        });
                        if !s.is_null() {
                            states.push(s);
                        }
                    }
                    19 => {
                        let any = real(rng);
                        let time = pick(rng, &[t, any, f64::NAN]);
                        o.call(c, target, "fmi3SetTime", &[], "fmi3SetTime", || (a.set_time)(target, time));
                        let k = pick(rng, &[4usize, 4, 3, 0]);
                        let x: Vec<f64> = (0..k).map(|_| real(rng)).collect();
                        let what = format!("fmi3SetContinuousStates({x:?})");
                        o.call(c, target, "fmi3SetContinuousStates", &[], what, || {
                            (a.set_states)(target, if null_arrays { null() } else { x.as_ptr() }, k)
                        });
                    }
                    20 => {
                        let i = rng.next_u32() as usize % a.arrays.len();
                        let k = pick(rng, &[4usize, 2, 3, 0]);
                        let mut v = vec![0.0; k];
                        o.call(c, target, ARRAYS3[i], &[], format!("{}({k})", ARRAYS3[i]), || {
                            (a.arrays[i])(target, v.as_mut_ptr(), k)
                        });
                        let mut count = 0usize;
                        let j = rng.next_u32() as usize % a.counts.len();
                        o.call(c, target, COUNTS3[j], &[], COUNTS3[j], || {
                            (a.counts[j])(target, if null_arrays { null_mut() } else { &mut count })
                        });
                    }
                    _ => {
                        (a.free)(c);
                        states.clear();
                        let (fresh, interface) = self.instantiate(rng);
                        c = fresh;
                        o.instantiated(c, interface);
                        note(format!(
                            "freed, then instantiate -> {}",
                            if c.is_null() { "null" } else { "an instance" }
                        ));
                        t = 0.0;
                    }
                }
            }
        }
        unsafe { (a.free)(c) };
        len
    }

    /// A Co-Simulation run that must work after any amount of abuse.
    fn well_formed(&self) {
        let a = &self.api;
        unsafe {
            let c = (a.instantiate_cs)(
                c"ok".as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ptr(),
                0,
                0,
                0,
                0,
                null(),
                0,
                null_mut(),
                None,
                null(),
            );
            assert!(!c.is_null(), "{}: FMI 3.0 instantiation after the campaign", self.name);
            assert_eq!((a.enter_init)(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!((a.simple[0])(c), 0);
            let (mut f, mut last) = ([0u8; 3], 0.0);
            let [e, s, r] = &mut f;
            for k in 0..20 {
                assert_eq!((a.do_step)(c, k as f64 * 0.01, 0.01, 1, e, s, r, &mut last), 0);
            }
            assert!((last - 0.2).abs() < 1e-9);
            assert_eq!((a.simple[2])(c), 0);
            (a.free)(c);
        }
    }
}
