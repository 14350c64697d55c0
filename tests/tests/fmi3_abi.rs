//! The FMI 3.0 C ABI of the three FMUs called directly: the 75 exports, instantiation checks,
//! refused calls with their messages and no effect, the types FMI 3.0 adds, the out-arguments of
//! fmi3DoStep and fmi3UpdateDiscreteStates, and an FMU state that crosses from the FMI 2.0
//! interface of the same library.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use importer_tests::{Fmi2Status as Status, RawFmu};

type I = *mut c_void;
type LogMessage = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);
type InstantiateCs = unsafe extern "C" fn(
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
    Option<LogMessage>,
    *const c_void,
) -> I;
type InstantiateMe =
    unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<LogMessage>) -> I;
type EnterInit = unsafe extern "C" fn(I, u8, f64, f64, u8, f64) -> Status;
type Simple = unsafe extern "C" fn(I) -> Status;
type GetF64 = unsafe extern "C" fn(I, *const u32, usize, *mut f64, usize) -> Status;
type SetF64 = unsafe extern "C" fn(I, *const u32, usize, *const f64, usize) -> Status;
type GetI64 = unsafe extern "C" fn(I, *const u32, usize, *mut i64, usize) -> Status;
type SetI64 = unsafe extern "C" fn(I, *const u32, usize, *const i64, usize) -> Status;
type SetI32 = unsafe extern "C" fn(I, *const u32, usize, *const i32, usize) -> Status;
type GetI32 = unsafe extern "C" fn(I, *const u32, usize, *mut i32, usize) -> Status;
type SetBool = unsafe extern "C" fn(I, *const u32, usize, *const u8, usize) -> Status;
type Other = unsafe extern "C" fn(I, *const u32, usize, *mut c_void, usize) -> Status;
type DoStep = unsafe extern "C" fn(I, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Status;
type Update = unsafe extern "C" fn(I, *mut u8, *mut u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Status;
type Adjoint =
    unsafe extern "C" fn(I, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Status;
type GetState = unsafe extern "C" fn(I, *mut *mut c_void) -> Status;
type SetState = unsafe extern "C" fn(I, *mut c_void) -> Status;
type StateSize = unsafe extern "C" fn(I, *mut c_void, *mut usize) -> Status;
type Serialize = unsafe extern "C" fn(I, *mut c_void, *mut u8, usize) -> Status;
type Deserialize = unsafe extern "C" fn(I, *const u8, usize, *mut *mut c_void) -> Status;

/// Every function of fmi3FunctionTypes.h.
const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// (status, category, message) of every logged message.
type Sink = Mutex<Vec<(c_int, String, String)>>;

unsafe extern "C" fn record(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let sink = unsafe { &*(env as *const Sink) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    sink.lock().unwrap().push((status, text(category), text(message)));
}

struct Fmu3 {
    raw: RawFmu,
    sink: Box<Sink>,
    fmi2_name: &'static str,
}

impl Fmu3 {
    fn open(name: &'static str) -> Self {
        Self { raw: RawFmu::open3(name), sink: Box::default(), fmi2_name: name }
    }

    fn env(&self) -> *mut c_void {
        &*self.sink as *const Sink as *mut c_void
    }

    fn vr(&self, name: &str) -> u32 {
        importer_tests::vr(self.fmi2_name, name)
    }

    fn cs_with(&self, token: &str, event_mode_used: u8) -> I {
        let token = CString::new(token).unwrap();
        let f: InstantiateCs = self.raw.sym("fmi3InstantiateCoSimulation");
        unsafe {
            f(
                c"cs".as_ptr(),
                token.as_ptr(),
                null(),
                0,
                1,
                event_mode_used,
                0,
                null(),
                0,
                self.env(),
                Some(record),
                null(),
            )
        }
    }

    fn me(&self) -> I {
        let token = CString::new(self.raw.guid.clone()).unwrap();
        let f: InstantiateMe = self.raw.sym("fmi3InstantiateModelExchange");
        unsafe { f(c"me".as_ptr(), token.as_ptr(), null(), 0, 1, self.env(), Some(record)) }
    }

    /// A Co-Simulation instance in Step Mode at t = 0, with `seed` if the FMU has one.
    fn stepping(&self, seed: i32) -> I {
        let c = self.cs_with(&self.raw.guid, 0);
        assert!(!c.is_null(), "{:?}", self.errors());
        unsafe {
            assert_eq!(self.raw.sym::<EnterInit>("fmi3EnterInitializationMode")(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
            let seed_vr = self.vr("seed");
            assert_eq!(self.raw.sym::<SetI32>("fmi3SetInt32")(c, &seed_vr, 1, &seed, 1), Status::Ok);
            assert_eq!(self.raw.sym::<Simple>("fmi3ExitInitializationMode")(c), Status::Ok);
        }
        c
    }

    fn simple(&self, name: &str, c: I) -> Status {
        unsafe { self.raw.sym::<Simple>(name)(c) }
    }

    fn errors(&self) -> Vec<String> {
        let mut sink = self.sink.lock().unwrap();
        let errors = sink.iter().filter(|(s, _, _)| *s >= Status::Error as c_int).map(|(_, _, m)| m.clone()).collect();
        sink.clear();
        errors
    }

    fn expect_error(&self, fragments: &[&str]) {
        let errors = self.errors();
        assert_eq!(errors.len(), 1, "expected one error message, got {errors:?}");
        for f in fragments {
            assert!(errors[0].contains(f), "'{}' does not mention '{f}'", errors[0]);
        }
    }

    fn step(&self, c: I, t: f64, h: f64) -> (Status, [u8; 3], f64) {
        let (mut flags, mut last) = ([9u8; 3], -1.0);
        let [a, b, d] = &mut flags;
        let s = unsafe { self.raw.sym::<DoStep>("fmi3DoStep")(c, t, h, 1, a, b, d, &mut last) };
        (s, flags, last)
    }

    fn get_f64(&self, c: I, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        let s =
            unsafe { self.raw.sym::<GetF64>("fmi3GetFloat64")(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        assert_eq!(s, Status::Ok, "{:?}", self.errors());
        v
    }

    fn free(&self, c: I) {
        unsafe { self.raw.sym::<unsafe extern "C" fn(I)>("fmi3FreeInstance")(c) }
    }
}

#[test]
fn all_three_libraries_export_every_fmi3_function() {
    for name in ["Pendubot", "CartPole", "ADHDPController"] {
        let raw = RawFmu::open3(name);
        for f in FMI3_FUNCTIONS {
            unsafe { raw.lib.get::<*const c_void>(f.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {f}: {e}"));
        }
        let version = unsafe { CStr::from_ptr(raw.sym::<unsafe extern "C" fn() -> *const c_char>("fmi3GetVersion")()) };
        assert_eq!(version.to_str().unwrap(), "3.0");
    }
}

#[test]
fn instantiation_checks_its_arguments_and_logs_through_log_message() {
    let p = Fmu3::open("Pendubot");
    assert!(p.cs_with("{00000000-0000-0000-0000-000000000000}", 0).is_null());
    p.expect_error(&["instantiationToken", "different builds"]);
    assert!(p.cs_with(&p.raw.guid, 1).is_null());
    p.expect_error(&["eventModeUsed is true", "hasEventMode"]);
    let c = p.cs_with(&p.raw.guid, 0);
    assert!(!c.is_null());
    let events: Vec<_> = p.sink.lock().unwrap().drain(..).collect();
    assert!(
        events.iter().any(|(s, cat, m)| *s == 0 && cat == "logEvents" && m.contains("for Co-Simulation")),
        "{events:?}"
    );
    p.free(c);
    let ctrl = Fmu3::open("ADHDPController");
    assert!(ctrl.me().is_null());
    ctrl.expect_error(&["Co-Simulation FMU only"]);
    let f: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        u8,
        u8,
        *mut c_void,
        Option<LogMessage>,
    ) -> I = p.raw.sym("fmi3InstantiateScheduledExecution");
    assert!(unsafe { f(c"se".as_ptr(), c"x".as_ptr(), null(), 0, 1, p.env(), Some(record)) }.is_null());
    p.expect_error(&["no Scheduled Execution interface"]);
}

#[test]
fn steps_give_the_fmi2_interface_s_states_and_their_out_arguments() {
    let p = Fmu3::open("Pendubot");
    let c = p.stepping(5);
    let states: Vec<u32> = ["q1", "dq1", "q2", "dq2"].iter().map(|n| p.vr(n)).collect();
    let x0 = p.get_f64(c, &states);
    let (status, flags, last) = p.step(c, 0.0, 0.01);
    assert_eq!((status, flags), (Status::Ok, [0, 0, 0]));
    assert!((last - 0.01).abs() < 1e-15);
    assert_ne!(p.get_f64(c, &states), x0);
    assert_eq!(p.get_f64(c, &[65_535]), vec![0.01], "time, the independent variable");
    // Refused without effect: a wrong communication point, a null out-argument, no steps after Terminate.
    let before = p.get_f64(c, &states);
    assert_eq!(p.step(c, 0.5, 0.01).0, Status::Error);
    p.expect_error(&["currentCommunicationPoint 0.5 does not match the FMU's time 0.01"]);
    let (mut a, mut d, mut last) = (0u8, 0u8, 0.0);
    let s = unsafe { p.raw.sym::<DoStep>("fmi3DoStep")(c, 0.01, 0.01, 1, &mut a, null_mut(), &mut d, &mut last) };
    assert_eq!(s, Status::Error);
    p.expect_error(&["terminateSimulation is a null pointer"]);
    assert_eq!(p.get_f64(c, &states), before);
    assert_eq!(p.simple("fmi3Terminate", c), Status::Ok);
    assert_eq!(p.step(c, 0.01, 0.01).0, Status::Error);
    p.expect_error(&["not allowed in state Terminated", "Step Mode"]);
    p.free(c);
}

#[test]
fn the_types_fmi3_adds_are_checked_and_named() {
    let p = Fmu3::open("Pendubot");
    let c = p.stepping(1);
    let (q1, seed, restart) = (p.vr("q1"), p.vr("seed"), p.vr("restart"));
    unsafe {
        let mut v = [0.0f64; 2];
        let s = p.raw.sym::<GetF64>("fmi3GetFloat64")(c, &q1, 1, v.as_mut_ptr(), 2);
        assert_eq!(s, Status::Error);
        p.expect_error(&["nValues = 2 for 1 value references", "scalar"]);
        let mut f32s = [0.0f32];
        let s = p.raw.sym::<Other>("fmi3GetFloat32")(c, &q1, 1, f32s.as_mut_ptr().cast(), 1);
        assert_eq!(s, Status::Error);
        p.expect_error(&["value reference 1 is 'q1' of type Float64, not Float32"]);
        let s = p.raw.sym::<Other>("fmi3GetUInt64")(c, null(), 0, null_mut(), 0);
        assert_eq!(s, Status::Ok, "an empty call of any type is fine");
        let mut i = [0i32];
        assert_eq!(p.raw.sym::<GetI32>("fmi3GetInt32")(c, &seed, 1, i.as_mut_ptr(), 1), Status::Ok);
        assert_eq!(i, [1]);
        let s = p.raw.sym::<SetBool>("fmi3SetBoolean")(c, &restart, 1, &2u8, 1);
        assert_eq!(s, Status::Error);
        p.expect_error(&["neither fmi3True (1) nor fmi3False (0)"]);
        let time = 65_535u32;
        assert_eq!(p.raw.sym::<SetF64>("fmi3SetFloat64")(c, &time, 1, &1.0, 1), Status::Error);
        p.expect_error(&["'time' is the independent variable"]);
        assert_eq!(p.simple("fmi3EnterContinuousTimeMode", c), Status::Error);
        p.expect_error(&["a Model Exchange function", "instantiated for Co-Simulation"]);
        assert_eq!(p.simple("fmi3EnterConfigurationMode", c), Status::Error);
        p.expect_error(&["not supported: this FMU has no structural parameters"]);
        // Adjoint derivatives: one seed per unknown, one result per known.
        let (der, tau) = (p.vr("der(dq1)"), p.vr("tau"));
        let mut out = [f64::NAN; 2];
        let f: Adjoint = p.raw.sym("fmi3GetAdjointDerivative");
        assert_eq!(f(c, &der, 1, [q1, tau].as_ptr(), 2, &1.0, 1, out.as_mut_ptr(), 1), Status::Error);
        p.expect_error(&["1 seed values and 1 results given; this request needs 1 and 2"]);
        assert_eq!(f(c, &der, 1, [q1, tau].as_ptr(), 2, &1.0, 1, out.as_mut_ptr(), 2), Status::Ok);
        assert!(out.iter().all(|v| v.is_finite() && *v != 0.0), "{out:?}");
    }
    p.free(c);
    let ctrl = Fmu3::open("ADHDPController");
    let c = ctrl.stepping(0);
    let algorithm = ctrl.vr("algorithm");
    unsafe {
        let mut v = [-1i64];
        assert_eq!(ctrl.raw.sym::<GetI64>("fmi3GetInt64")(c, &algorithm, 1, v.as_mut_ptr(), 1), Status::Ok);
        assert_eq!(v, [0]);
        let mut i = [0i32];
        assert_eq!(ctrl.raw.sym::<GetI32>("fmi3GetInt32")(c, &algorithm, 1, i.as_mut_ptr(), 1), Status::Error);
        ctrl.expect_error(&["'algorithm' of type Enumeration (Int64), not Int32"]);
        assert_eq!(ctrl.raw.sym::<SetI64>("fmi3SetInt64")(c, &algorithm, 1, &1, 1), Status::Error);
        ctrl.expect_error(&["'algorithm' is a fixed parameter", "before fmi3ExitInitializationMode", "Step Mode"]);
        ctrl.free(c);
        let c = ctrl.cs_with(&ctrl.raw.guid, 0);
        assert_eq!(ctrl.raw.sym::<EnterInit>("fmi3EnterInitializationMode")(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        let s = ctrl.raw.sym::<SetI64>("fmi3SetInt64")(c, &algorithm, 1, &(1i64 << 40), 1);
        assert_eq!(s, Status::Error);
        ctrl.expect_error(&["is not an item of its enumeration"]);
        assert_eq!(ctrl.raw.sym::<SetI64>("fmi3SetInt64")(c, &algorithm, 1, &2, 1), Status::Ok);
        ctrl.free(c);
    }
}

#[test]
fn model_exchange_reports_the_failure_event_through_update_discrete_states() {
    let p = Fmu3::open("Pendubot");
    let c = p.me();
    assert!(!c.is_null());
    unsafe {
        assert_eq!(p.raw.sym::<EnterInit>("fmi3EnterInitializationMode")(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(p.simple("fmi3ExitInitializationMode", c), Status::Ok);
        let mut n = 0usize;
        let count: unsafe extern "C" fn(I, *mut usize) -> Status = p.raw.sym("fmi3GetNumberOfEventIndicators");
        assert_eq!(count(c, &mut n), Status::Ok);
        assert_eq!(n, 2);
        assert_eq!(p.step(c, 0.0, 0.01).0, Status::Error);
        p.expect_error(&["a Co-Simulation function", "instantiated for Model Exchange"]);
        assert_eq!(p.simple("fmi3EnterContinuousTimeMode", c), Status::Ok);
        // Move the state out of the box, then handle the event.
        let x = [0.0, 0.0, 0.3, 0.0];
        let set: unsafe extern "C" fn(I, *const f64, usize) -> Status = p.raw.sym("fmi3SetContinuousStates");
        assert_eq!(set(c, x.as_ptr(), 4), Status::Ok);
        let set_time: unsafe extern "C" fn(I, f64) -> Status = p.raw.sym("fmi3SetTime");
        assert_eq!(set_time(c, 0.25), Status::Ok);
        assert_eq!(p.simple("fmi3EnterEventMode", c), Status::Ok);
        let mut flags = [9u8; 5];
        let mut next = f64::NAN;
        let [a, b, d, e, f] = &mut flags;
        let update = p.raw.sym::<Update>("fmi3UpdateDiscreteStates");
        // A null out-argument is refused by its name before the event is handled.
        assert_eq!(update(c, a, b, d, null_mut(), f, &mut next), Status::Error);
        p.expect_error(&["valuesOfContinuousStatesChanged is a null pointer"]);
        assert_eq!(update(c, a, b, d, e, f, null_mut()), Status::Error);
        p.expect_error(&["nextEventTime is a null pointer"]);
        assert_eq!(update(c, a, b, d, e, f, &mut next), Status::Ok);
        assert_eq!(flags, [0, 0, 0, 0, 1], "the next trial is a time event");
        assert!((next - 0.26).abs() < 1e-12);
    }
    p.free(c);
}

#[test]
fn an_fmi2_state_blob_restores_into_the_fmi3_interface_of_the_same_library() {
    use importer_tests::abi;
    let p = Fmu3::open("Pendubot");
    let fmi2 = RawFmu::open("Pendubot");
    let capture = importer_tests::Capture::default();
    let callbacks = capture.callbacks();
    let states: Vec<u32> = ["q1", "dq1", "q2", "dq2"].iter().map(|n| p.vr(n)).collect();
    unsafe {
        let guid = CString::new(fmi2.guid.clone()).unwrap();
        assert_eq!(fmi2.guid, p.raw.guid, "one GUID for both standards");
        let c2 = fmi2.sym::<abi::Instantiate>("fmi2Instantiate")(
            c"fmi2".as_ptr(),
            1,
            guid.as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        let seed = p.vr("seed");
        assert_eq!(fmi2.sym::<abi::SetInt>("fmi2SetInteger")(c2, &seed, 1, &3), Status::Ok);
        assert_eq!(fmi2.sym::<abi::Simple>("fmi2EnterInitializationMode")(c2), Status::Ok);
        assert_eq!(fmi2.sym::<abi::Simple>("fmi2ExitInitializationMode")(c2), Status::Ok);
        let step2 = fmi2.sym::<abi::DoStep>("fmi2DoStep");
        for k in 0..50 {
            assert_eq!(step2(c2, k as f64 * 0.01, 0.01, 1), Status::Ok);
        }
        let mut s = null_mut();
        assert_eq!(fmi2.sym::<abi::GetState>("fmi2GetFMUstate")(c2, &mut s), Status::Ok);
        let mut size = 0;
        assert_eq!(fmi2.sym::<abi::StateSize>("fmi2SerializedFMUstateSize")(c2, s, &mut size), Status::Ok);
        let mut blob = vec![0u8; size];
        assert_eq!(
            fmi2.sym::<abi::Serialize>("fmi2SerializeFMUstate")(c2, s, blob.as_mut_ptr().cast(), size),
            Status::Ok
        );
        // Into an FMI 3.0 instance of another seed, which then continues exactly as the FMI 2.0 one.
        let c3 = p.stepping(99);
        let mut restored = null_mut();
        let de: Deserialize = p.raw.sym("fmi3DeserializeFMUState");
        assert_eq!(de(c3, blob.as_ptr(), size, &mut restored), Status::Ok, "{:?}", p.errors());
        assert_eq!(p.raw.sym::<SetState>("fmi3SetFMUState")(c3, restored), Status::Ok);
        let get2 = fmi2.sym::<abi::GetReal>("fmi2GetReal");
        for k in 50..150 {
            assert_eq!(step2(c2, k as f64 * 0.01, 0.01, 1), Status::Ok);
            assert_eq!(p.step(c3, k as f64 * 0.01, 0.01).0, Status::Ok);
            let mut x2 = [0.0; 4];
            assert_eq!(get2(c2, states.as_ptr(), 4, x2.as_mut_ptr()), Status::Ok);
            assert_eq!(p.get_f64(c3, &states), x2.to_vec(), "step {k}");
        }
        let mut corrupt = blob.clone();
        corrupt[size / 2] ^= 1;
        let mut none = null_mut();
        assert_eq!(de(c3, corrupt.as_ptr(), size, &mut none), Status::Error);
        p.expect_error(&["checksum"]);
        let _: (GetState, StateSize, Serialize) =
            (p.raw.sym("fmi3GetFMUState"), p.raw.sym("fmi3SerializedFMUStateSize"), p.raw.sym("fmi3SerializeFMUState"));
        p.free(c3);
        fmi2.sym::<abi::Free>("fmi2FreeInstance")(c2);
    }
}
