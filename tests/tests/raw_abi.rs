//! The C ABI of Pendubot.fmu called directly, the way a careless or hostile host might: every
//! bad call returns a status and a message through the logger, and the instance stays usable.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

use importer_tests::abi::{
    Component, DebugLogging, Deserialize, DoStep, Free, GetInt, GetReal, GetState, Instantiate, Serialize, SetInt,
    SetReal, SetState, Setup, Simple, StateSize, StatusOf,
};
use importer_tests::{Capture, Fmi2CallbackFunctions, Fmi2Status, RawFmu};

importer_tests::value_references!("Pendubot" { TAU = "tau", Q1 = "q1", TRIAL = "trial", TRIAL_STEPS = "trial_steps", RESTART = "restart", THETA1 = "theta1", Q_SPREAD = "q_spread", SEED = "seed", MAX_SUBSTEPS = "max_substeps", OUTPUTS = ["q1", "dq1", "q2", "dq2", "r"] });

/// All 34 functions of an FMI 2.0 Co-Simulation FMU.
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

struct Fmu {
    raw: RawFmu,
    capture: Capture,
    callbacks: Box<Fmi2CallbackFunctions>,
}

// SAFETY: the callbacks are never written after creation and the capture sink is a Mutex; the
// instances themselves are created and used on one thread each.
unsafe impl Send for Fmu {}
unsafe impl Sync for Fmu {}

impl Fmu {
    fn open() -> Self {
        let capture = Capture::default();
        let callbacks = Box::new(capture.callbacks());
        Self { raw: RawFmu::open("Pendubot"), capture, callbacks }
    }

    fn instantiate_with(
        &self,
        name: &str,
        fmu_type: c_int,
        guid: &str,
        resources: Option<&CString>,
        logging_on: c_int,
    ) -> Component {
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let f: Instantiate = self.raw.sym("fmi2Instantiate");
        unsafe {
            f(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                resources.map_or(null(), |r| r.as_ptr()),
                &*self.callbacks,
                0,
                logging_on,
            )
        }
    }

    fn instantiate(&self) -> Component {
        let c = self.instantiate_with("plant", 1, &self.raw.guid, Some(&self.raw.resource_uri()), 0);
        assert!(!c.is_null(), "{:?}", self.capture.take());
        c
    }

    /// An instance in Step Complete at t = 0.
    fn initialized(&self) -> Component {
        let c = self.instantiate();
        unsafe {
            assert_eq!(self.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            assert_eq!(self.simple("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
            assert_eq!(self.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
        }
        c
    }

    fn simple(&self, name: &str, c: Component) -> Fmi2Status {
        unsafe { self.raw.sym::<Simple>(name)(c) }
    }
    fn free(&self, c: Component) {
        unsafe { self.raw.sym::<Free>("fmi2FreeInstance")(c) }
    }
    fn get_real(&self, c: Component, vrs: &[u32]) -> Result<Vec<f64>, Fmi2Status> {
        let mut v = vec![f64::NAN; vrs.len()];
        match unsafe { self.raw.sym::<GetReal>("fmi2GetReal")(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) } {
            Fmi2Status::Ok => Ok(v),
            s => Err(s),
        }
    }
    fn set_real(&self, c: Component, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        unsafe { self.raw.sym::<SetReal>("fmi2SetReal")(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    fn get_int(&self, c: Component, vr: u32) -> c_int {
        let mut v = -1;
        assert_eq!(unsafe { self.raw.sym::<GetInt>("fmi2GetInteger")(c, &vr, 1, &mut v) }, Fmi2Status::Ok);
        v
    }
    fn set_int(&self, c: Component, vr: u32, value: c_int) -> Fmi2Status {
        unsafe { self.raw.sym::<SetInt>("fmi2SetInteger")(c, &vr, 1, &value) }
    }
    fn step(&self, c: Component, t: f64, h: f64) -> Fmi2Status {
        unsafe { self.raw.sym::<DoStep>("fmi2DoStep")(c, t, h, 1) }
    }
    /// Asserts one error was logged, mentioning every fragment, and returns it.
    fn expect_error(&self, fragments: &[&str]) -> String {
        let errors = self.capture.errors();
        assert_eq!(errors.len(), 1, "expected one error message, got {errors:?}");
        for f in fragments {
            assert!(errors[0].contains(f), "'{}' does not mention '{f}'", errors[0]);
        }
        errors[0].clone()
    }
    /// Runs `n` steps of a bang-bang torque from the sign of q1 and returns the states.
    fn run(&self, c: Component, t0: f64, n: usize) -> Vec<Vec<f64>> {
        let mut t = t0;
        let mut out = Vec::new();
        for _ in 0..n {
            let x = self.get_real(c, &OUTPUTS[..]).unwrap();
            let tau = if x[0] > 0.0 { -0.5 } else { 0.5 };
            assert_eq!(self.set_real(c, &[*TAU], &[tau]), Fmi2Status::Ok);
            assert_eq!(self.step(c, t, 0.01), Fmi2Status::Ok);
            t += 0.01;
            out.push(x);
        }
        out
    }
}

#[test]
fn exports_all_34_cs_functions() {
    let fmu = Fmu::open();
    for name in FMI2_CS_FUNCTIONS {
        unsafe { fmu.raw.lib.get::<*const c_void>(name.as_bytes()) }
            .unwrap_or_else(|e| panic!("{name} is not exported: {e}"));
    }
    let platform = unsafe {
        std::ffi::CStr::from_ptr(fmu.raw.sym::<unsafe extern "C" fn() -> *const c_char>("fmi2GetTypesPlatform")())
    };
    let version =
        unsafe { std::ffi::CStr::from_ptr(fmu.raw.sym::<unsafe extern "C" fn() -> *const c_char>("fmi2GetVersion")()) };
    assert_eq!((platform.to_str().unwrap(), version.to_str().unwrap()), ("default", "2.0"));
}

#[test]
fn logger_gets_percent_s_and_the_message_as_argument() {
    let fmu = Fmu::open();
    let c = fmu.instantiate();
    fmu.capture.take();
    let cat = CString::new("bad%s%n%d").unwrap();
    let status = unsafe { fmu.raw.sym::<DebugLogging>("fmi2SetDebugLogging")(c, 1, 1, &cat.as_ptr()) };
    assert_eq!(status, Fmi2Status::Error);
    let messages = fmu.capture.take();
    assert_eq!(messages.len(), 1);
    let m = &messages[0];
    assert_eq!(m.format, "%s");
    assert!(m.text.contains("unknown log category 'bad%s%n%d'"), "{}", m.text);
    assert_eq!((m.instance.as_str(), m.category.as_str(), m.status), ("plant", "logStatusError", 3));
    fmu.free(c);
}

#[test]
fn debug_logging_switches_declared_categories_only() {
    let fmu = Fmu::open();
    let c = fmu.instantiate(); // loggingOn = false: events are off
    fmu.run(c, 0.0, 0); // nothing
    let f: DebugLogging = fmu.raw.sym("fmi2SetDebugLogging");
    unsafe {
        assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        fmu.simple("fmi2EnterInitializationMode", c);
        fmu.simple("fmi2ExitInitializationMode", c);
    }
    assert!(fmu.capture.take().iter().all(|m| m.category != "logEvents"), "events are off by default");
    let events = CString::new("logEvents").unwrap();
    assert_eq!(unsafe { f(c, 1, 1, &events.as_ptr()) }, Fmi2Status::Ok);
    assert_eq!(fmu.set_real(c, &[*TAU], &[0.5]), Fmi2Status::Ok);
    let mut t = 0.0;
    while fmu.get_int(c, *TRIAL) == 1 {
        assert_eq!(fmu.step(c, t, 0.01), Fmi2Status::Ok);
        t += 0.01;
    }
    let texts: Vec<String> =
        fmu.capture.take().into_iter().filter(|m| m.category == "logEvents").map(|m| m.text).collect();
    assert!(texts.iter().any(|t| t.contains("trial 1 failed after")), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("trial 2 starts")), "{texts:?}");
    // Null array with a nonzero count, and a non-UTF-8 name.
    assert_eq!(unsafe { f(c, 1, 2, null()) }, Fmi2Status::Error);
    fmu.expect_error(&["categories", "null"]);
    let bad = [0xffu8, 0xfe, 0].as_ptr() as *const c_char;
    assert_eq!(unsafe { f(c, 1, 1, &bad) }, Fmi2Status::Error);
    fmu.expect_error(&["UTF-8"]);
    assert_eq!(unsafe { f(c, 0, 0, null()) }, Fmi2Status::Ok, "all categories off");
    fmu.free(c);
}

#[test]
fn instantiate_checks_its_arguments() {
    let fmu = Fmu::open();
    let uri = fmu.raw.resource_uri();
    assert!(fmu.instantiate_with("p", 1, "{00000000-0000-0000-0000-000000000000}", Some(&uri), 0).is_null());
    fmu.expect_error(&["fmuGUID", &fmu.raw.guid, "different builds"]);
    assert!(fmu.instantiate_with("p", 7, &fmu.raw.guid, Some(&uri), 0).is_null());
    fmu.expect_error(&["fmuType 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"]);
    assert!(fmu.instantiate_with("", 1, &fmu.raw.guid, Some(&uri), 0).is_null());
    fmu.expect_error(&["instanceName"]);
    let not_uri = CString::new("resources here").unwrap();
    assert!(fmu.instantiate_with("p", 1, &fmu.raw.guid, Some(&not_uri), 0).is_null());
    fmu.expect_error(&["not a URI"]);
    let f: Instantiate = fmu.raw.sym("fmi2Instantiate");
    let guid = CString::new(fmu.raw.guid.clone()).unwrap();
    assert!(unsafe { f(c"p".as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0) }.is_null(), "no callbacks");
    assert!(unsafe { f(null(), 1, guid.as_ptr(), null(), &*fmu.callbacks, 0, 0) }.is_null());
    fmu.expect_error(&["instanceName"]);
    // No resource location at all is fine: the plant needs no resources.
    let c = fmu.instantiate_with("p", 1, &fmu.raw.guid, None, 0);
    assert!(!c.is_null());
    fmu.free(c);
}

#[test]
fn resource_location_is_percent_decoded() {
    let fmu = Fmu::open();
    let uri = CString::new("file:///tmp/with%20space/r%C3%A9sources").unwrap();
    let c = fmu.instantiate_with("p", 1, &fmu.raw.guid, Some(&uri), 1);
    assert!(!c.is_null());
    let texts: Vec<String> = fmu.capture.take().into_iter().map(|m| m.text).collect();
    assert!(texts.iter().any(|t| t.contains("resources: /tmp/with space/résources")), "{texts:?}");
    fmu.free(c);
    let path = CString::new("/plain/path").unwrap();
    let c = fmu.instantiate_with("p", 1, &fmu.raw.guid, Some(&path), 1);
    assert!(!c.is_null());
    assert!(
        fmu.capture.take().iter().any(|m| m.status == Fmi2Status::Warning as i32 && m.text.contains("not a file URI"))
    );
    fmu.free(c);
}

#[test]
fn null_instance_is_an_error_for_every_function() {
    let fmu = Fmu::open();
    let mut v = 0.0;
    let mut i = 0;
    let mut s: *mut c_void = null_mut();
    unsafe {
        for name in [
            "fmi2EnterInitializationMode",
            "fmi2ExitInitializationMode",
            "fmi2Terminate",
            "fmi2Reset",
            "fmi2CancelStep",
        ] {
            assert_eq!(fmu.simple(name, null_mut()), Fmi2Status::Error, "{name}");
        }
        assert_eq!(fmu.raw.sym::<GetReal>("fmi2GetReal")(null_mut(), &*Q1, 1, &mut v), Fmi2Status::Error);
        assert_eq!(fmu.raw.sym::<DoStep>("fmi2DoStep")(null_mut(), 0.0, 0.01, 1), Fmi2Status::Error);
        assert_eq!(fmu.raw.sym::<GetState>("fmi2GetFMUstate")(null_mut(), &mut s), Fmi2Status::Error);
        assert_eq!(fmu.raw.sym::<StatusOf<c_int>>("fmi2GetStatus")(null_mut(), 0, &mut i), Fmi2Status::Error);
        assert_eq!(fmu.raw.sym::<DebugLogging>("fmi2SetDebugLogging")(null_mut(), 1, 0, null()), Fmi2Status::Error);
        fmu.free(null_mut());
    }
}

#[test]
fn calls_in_the_wrong_state_are_refused_without_effect() {
    let fmu = Fmu::open();
    let c = fmu.instantiate();
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Error);
    fmu.expect_error(&["fmi2DoStep", "not allowed in state Instantiated", "Step Complete"]);
    assert_eq!(fmu.get_real(c, &[*Q1]), Err(Fmi2Status::Error));
    fmu.expect_error(&["fmi2GetReal", "Instantiated"]);
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    fmu.expect_error(&["Initialization Mode"]);
    assert_eq!(fmu.simple("fmi2Terminate", c), Fmi2Status::Error);
    fmu.capture.take();
    // Still usable: the proper sequence works.
    unsafe { assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok) };
    assert_eq!(fmu.simple("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(fmu.simple("fmi2EnterInitializationMode", c), Fmi2Status::Error);
    fmu.capture.take();
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Ok);
    unsafe { assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Error) };
    fmu.capture.take();
    assert_eq!(fmu.simple("fmi2Terminate", c), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.01, 0.01), Fmi2Status::Error);
    fmu.expect_error(&["Terminated"]);
    assert!(fmu.get_real(c, &[*Q1]).is_ok(), "outputs stay readable after termination");
    assert_eq!(fmu.simple("fmi2Reset", c), Fmi2Status::Ok);
    assert_eq!(fmu.get_real(c, &[*Q1]), Err(Fmi2Status::Error), "reset goes back to Instantiated");
    fmu.capture.take();
    fmu.free(c);
}

#[test]
fn bad_values_and_references_are_refused_and_change_nothing() {
    let fmu = Fmu::open();
    let c = fmu.initialized();
    assert_eq!(fmu.set_real(c, &[*TAU], &[0.25]), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(c, &[*TAU, 999], &[0.5, 1.0]), Fmi2Status::Error);
    fmu.expect_error(&["unknown value reference 999"]);
    assert_eq!(fmu.get_real(c, &[*TAU]).unwrap(), vec![0.25], "a rejected call sets nothing, not even its valid part");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(fmu.set_real(c, &[*TAU], &[bad]), Fmi2Status::Error);
        fmu.expect_error(&["'tau'", "not finite"]);
    }
    assert_eq!(fmu.get_real(c, &[*TAU]).unwrap(), vec![0.25]);
    assert_eq!(fmu.set_real(c, &[*Q1], &[0.1]), Fmi2Status::Error);
    fmu.expect_error(&["'q1' is an output"]);
    assert_eq!(fmu.set_real(c, &[*THETA1], &[0.1]), Fmi2Status::Error);
    fmu.expect_error(&["'theta1' is a fixed parameter"]);
    assert_eq!(fmu.set_real(c, &[*TRIAL], &[1.0]), Fmi2Status::Error);
    fmu.expect_error(&["'trial' of type Integer, not Real"]);
    assert_eq!(fmu.get_real(c, &[*SEED]), Err(Fmi2Status::Error));
    fmu.expect_error(&["'seed' of type Integer"]);
    let f: SetReal = fmu.raw.sym("fmi2SetReal");
    assert_eq!(unsafe { f(c, null(), 1, [1.0].as_ptr()) }, Fmi2Status::Error);
    fmu.expect_error(&["vr is a null pointer"]);
    assert_eq!(unsafe { f(c, &*TAU, 1, null()) }, Fmi2Status::Error);
    fmu.expect_error(&["value is a null pointer"]);
    assert_eq!(unsafe { f(c, null(), 0, null()) }, Fmi2Status::Ok, "empty arrays may be null");
    fmu.free(c);
    let c = fmu.instantiate();
    let b: SetInt = fmu.raw.sym("fmi2SetBoolean");
    assert_eq!(unsafe { b(c, &25, 1, &2) }, Fmi2Status::Error);
    fmu.expect_error(&["neither fmi2True"]);
    assert_eq!(unsafe { b(c, &25, 1, &0) }, Fmi2Status::Ok);
    fmu.free(c);
}

#[test]
fn step_arguments_are_checked_and_the_instance_stays_usable() {
    let fmu = Fmu::open();
    let c = fmu.initialized();
    for h in [0.0, -0.01, f64::NAN] {
        assert_eq!(fmu.step(c, 0.0, h), Fmi2Status::Error);
        fmu.expect_error(&["communicationStepSize", "> 0"]);
    }
    assert_eq!(fmu.step(c, 0.02, 0.01), Fmi2Status::Error);
    fmu.expect_error(&["currentCommunicationPoint 0.02 does not match the FMU's time 0"]);
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Error, "time moved on");
    fmu.capture.take();
    assert_eq!(fmu.step(c, 0.01, 0.01), Fmi2Status::Ok);
    let mut t = 0.0;
    assert_eq!(unsafe { fmu.raw.sym::<StatusOf<f64>>("fmi2GetRealStatus")(c, 2, &mut t) }, Fmi2Status::Ok);
    assert!((t - 0.02).abs() < 1e-15);
    fmu.free(c);
}

#[test]
fn runaway_steps_are_refused_without_effect_and_long_ones_work() {
    let fmu = Fmu::open();
    let c = fmu.initialized();
    let state = |c| {
        let mut x = [0.0; 5];
        unsafe {
            assert_eq!(fmu.raw.sym::<GetReal>("fmi2GetReal")(c, OUTPUTS.as_ptr(), 5, x.as_mut_ptr()), Fmi2Status::Ok)
        };
        x
    };
    let before = state(c);
    // 1e9 s at the 2.5 ms substep would be 4e11 RK4 steps: refused at once, nothing changes.
    assert_eq!(fmu.step(c, 0.0, 1e9), Fmi2Status::Error);
    fmu.expect_error(&[
        "a step of 1000000000 s needs",
        "max_step = 0.0025 s",
        "max_substeps = 10000000",
        "raise max_substeps",
    ]);
    assert_eq!(state(c), before);
    // A whole DefaultExperiment (60 s) and more in one call is legitimate and works.
    assert_eq!(fmu.step(c, 0.0, 100.0), Fmi2Status::Ok, "{:?}", fmu.capture.errors());
    // The bound is a tunable parameter: lowered, a 100 s step is refused; raised, it is not.
    let set_int: SetInt = fmu.raw.sym("fmi2SetInteger");
    assert_eq!(unsafe { set_int(c, &*MAX_SUBSTEPS, 1, &30_000) }, Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 100.0, 100.0), Fmi2Status::Error);
    fmu.expect_error(&["40000 substeps", "max_substeps = 30000"]);
    assert_eq!(unsafe { set_int(c, &*MAX_SUBSTEPS, 1, &200_000) }, Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 100.0, 100.0), Fmi2Status::Ok);
    assert_eq!(unsafe { set_int(c, &*MAX_SUBSTEPS, 1, &0) }, Fmi2Status::Error, "at least one substep");
    assert_eq!(unsafe { set_int(c, &*MAX_SUBSTEPS, 1, &i32::MAX) }, Fmi2Status::Error, "at most a minute of work");
    fmu.free(c);
}

#[test]
fn restart_starts_the_next_seeded_trial_at_each_step_it_is_set() {
    let fmu = Fmu::open();
    let set_bool = |c: Component, v: c_int| unsafe { fmu.raw.sym::<SetInt>("fmi2SetBoolean")(c, &*RESTART, 1, &v) };
    // The start of trial 2 as a failure draws it: a constant torque topples the arm.
    let fallen = fmu.initialized();
    let (mut t, mut failed_at) = (0.0, None);
    assert_eq!(fmu.set_real(fallen, &[*TAU], &[0.5]), Fmi2Status::Ok);
    while failed_at.is_none() {
        assert_eq!(fmu.step(fallen, t, 0.01), Fmi2Status::Ok);
        t += 0.01;
        if fmu.get_real(fallen, &[OUTPUTS[4]]).unwrap()[0] < 0.0 {
            failed_at = Some(t);
        }
        assert!(t < 10.0, "constant torque did not topple the arm");
    }
    assert_eq!(fmu.step(fallen, t, 0.01), Fmi2Status::Ok);
    let second_start = fmu.get_real(fallen, &OUTPUTS[..4]).unwrap();
    assert_eq!(fmu.get_int(fallen, *TRIAL), 2);

    // The same seed, restarted by the master after five steps inside the box.
    let c = fmu.initialized();
    let first = fmu.run(c, 0.0, 5);
    assert_eq!((fmu.get_int(c, *TRIAL), fmu.get_int(c, *TRIAL_STEPS)), (1, 5));
    assert_eq!(set_bool(c, 1), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.05, 0.01), Fmi2Status::Ok);
    assert_eq!((fmu.get_int(c, *TRIAL), fmu.get_int(c, *TRIAL_STEPS)), (2, 0));
    assert_eq!(fmu.get_real(c, &OUTPUTS[..4]).unwrap(), second_start, "the restart draws the stream's next start");
    assert_ne!(first[0][..4], second_start[..]);
    // Held true, every step restarts; set back to false, the steps integrate again.
    assert_eq!(fmu.step(c, 0.06, 0.01), Fmi2Status::Ok);
    assert_eq!((fmu.get_int(c, *TRIAL), fmu.get_int(c, *TRIAL_STEPS)), (3, 0));
    assert_eq!(set_bool(c, 0), Fmi2Status::Ok);
    fmu.run(c, 0.07, 3);
    assert_eq!((fmu.get_int(c, *TRIAL), fmu.get_int(c, *TRIAL_STEPS)), (3, 3));
    assert!(fmu.capture.errors().is_empty(), "{:?}", fmu.capture.errors());
    fmu.free(c);
    fmu.free(fallen);
}

#[test]
fn stop_time_is_respected() {
    let fmu = Fmu::open();
    let c = fmu.instantiate();
    unsafe { assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 1, 0.015), Fmi2Status::Ok) };
    fmu.simple("fmi2EnterInitializationMode", c);
    fmu.simple("fmi2ExitInitializationMode", c);
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.01, 0.01), Fmi2Status::Error);
    fmu.expect_error(&["stopTime"]);
    assert_eq!(fmu.step(c, 0.01, 0.005), Fmi2Status::Ok);
    fmu.free(c);
    let c = fmu.instantiate();
    unsafe { assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 1, -1.0, 0.0, 0, 0.0), Fmi2Status::Error) };
    fmu.expect_error(&["tolerance"]);
    unsafe { assert_eq!(fmu.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 1.0, 1, 0.5), Fmi2Status::Error) };
    fmu.expect_error(&["stopTime"]);
    fmu.free(c);
}

#[test]
fn meaningless_parameters_are_rejected_at_initialization_and_can_be_fixed() {
    let fmu = Fmu::open();
    let c = fmu.instantiate();
    assert_eq!(fmu.set_real(c, &[*Q_SPREAD], &[-0.1]), Fmi2Status::Error);
    fmu.expect_error(&["'q_spread' is below its minimum 0"]);
    assert_eq!(fmu.set_int(c, *SEED, -3), Fmi2Status::Error);
    fmu.expect_error(&["'seed' is below its minimum 0"]);
    assert_eq!(fmu.set_real(c, &[*THETA1], &[0.0]), Fmi2Status::Ok, "0 is within min; the model rejects it");
    assert_eq!(fmu.simple("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    fmu.expect_error(&["theta1 = 0 must be > 0", "stays in Initialization Mode"]);
    assert_eq!(fmu.set_real(c, &[importer_tests::vr("Pendubot", "theta3")], &[0.05]), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(c, &[*THETA1], &[0.0308]), Fmi2Status::Ok);
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    fmu.expect_error(&["positive definite"]);
    assert_eq!(fmu.set_real(c, &[importer_tests::vr("Pendubot", "theta3")], &[0.0095]), Fmi2Status::Ok);
    assert_eq!(fmu.set_real(c, &[*Q_SPREAD], &[0.3]), Fmi2Status::Ok);
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    fmu.expect_error(&["q2_max"]);
    assert_eq!(fmu.set_real(c, &[*Q_SPREAD], &[0.01]), Fmi2Status::Ok);
    assert_eq!(fmu.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(fmu.step(c, 0.0, 0.01), Fmi2Status::Ok);
    fmu.free(c);
}

#[test]
fn status_functions_answer() {
    let fmu = Fmu::open();
    let c = fmu.initialized();
    fmu.run(c, 0.0, 3);
    unsafe {
        let mut s = -1;
        assert_eq!(fmu.raw.sym::<StatusOf<c_int>>("fmi2GetStatus")(c, 0, &mut s), Fmi2Status::Ok);
        assert_eq!(s, 0);
        let mut t = 0.0;
        assert_eq!(fmu.raw.sym::<StatusOf<f64>>("fmi2GetRealStatus")(c, 2, &mut t), Fmi2Status::Ok);
        assert!((t - 0.03).abs() < 1e-12);
        let mut terminated = -1;
        assert_eq!(fmu.raw.sym::<StatusOf<c_int>>("fmi2GetBooleanStatus")(c, 3, &mut terminated), Fmi2Status::Ok);
        assert_eq!(terminated, 0);
        assert_eq!(fmu.raw.sym::<StatusOf<c_int>>("fmi2GetBooleanStatus")(c, 3, null_mut()), Fmi2Status::Error);
        fmu.expect_error(&["value is a null pointer"]);
        let mut p: *const c_char = null();
        assert_eq!(fmu.raw.sym::<StatusOf<*const c_char>>("fmi2GetStringStatus")(c, 1, &mut p), Fmi2Status::Discard);
        assert_eq!(fmu.raw.sym::<StatusOf<f64>>("fmi2GetRealStatus")(c, 99, &mut t), Fmi2Status::Discard);
        fmu.capture.take();
        {
            let name = "fmi2CancelStep";
            assert_eq!(fmu.simple(name, c), Fmi2Status::Error);
            fmu.expect_error(&["not supported"]);
        }
    }
    fmu.free(c);
}

type DirectionalDerivative =
    unsafe extern "C" fn(Component, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> Fmi2Status;

#[test]
fn directional_derivatives_have_the_declared_structure_and_bad_requests_are_refused() {
    let fmu = Fmu::open();
    let dd: DirectionalDerivative = fmu.raw.sym("fmi2GetDirectionalDerivative");
    let c = fmu.instantiate();
    let der = [vr_of("der(q1)"), vr_of("der(dq1)"), vr_of("der(q2)"), vr_of("der(dq2)")];
    let knowns = [OUTPUTS[0], OUTPUTS[1], OUTPUTS[2], OUTPUTS[3], *TAU];
    let mut out = [f64::NAN; 4];
    unsafe {
        assert_eq!(dd(c, der.as_ptr(), 4, knowns.as_ptr(), 1, [1.0].as_ptr(), out.as_mut_ptr()), Fmi2Status::Error);
        fmu.expect_error(&["not allowed in state Instantiated"]);
        fmu.free(c);
        let c = fmu.initialized();
        fmu.run(c, 0.0, 20);
        // Column by column: der(q1) = dq1 and der(q2) = dq2 exactly; the accelerations move with all five.
        let mut jacobian = [[0.0; 5]; 4];
        for (j, known) in knowns.iter().enumerate() {
            assert_eq!(dd(c, der.as_ptr(), 4, known, 1, [1.0].as_ptr(), out.as_mut_ptr()), Fmi2Status::Ok);
            for i in 0..4 {
                jacobian[i][j] = out[i];
            }
        }
        assert_eq!(jacobian[0], [0.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(jacobian[2], [0.0, 0.0, 0.0, 1.0, 0.0]);
        assert!(jacobian[1].iter().chain(&jacobian[3]).all(|v| *v != 0.0), "{jacobian:?}");
        // A direction is the sum of its columns; a state output's row is the identity's.
        let seed = [0.3, -2.0, 0.7, 1.5, -0.25];
        assert_eq!(dd(c, der.as_ptr(), 4, knowns.as_ptr(), 5, seed.as_ptr(), out.as_mut_ptr()), Fmi2Status::Ok);
        for i in 0..4 {
            let by_columns: f64 = (0..5).map(|j| jacobian[i][j] * seed[j]).sum();
            assert!((out[i] - by_columns).abs() <= 1e-12 * by_columns.abs().max(1.0), "row {i}");
        }
        let mut one = [f64::NAN];
        assert_eq!(dd(c, &OUTPUTS[2], 1, knowns.as_ptr(), 5, seed.as_ptr(), one.as_mut_ptr()), Fmi2Status::Ok);
        assert_eq!(one[0], 0.7);
        assert!(fmu.capture.errors().is_empty());
        // Refused, with the reason, and nothing written.
        let before = out;
        let r = OUTPUTS[4];
        for (unknowns, known, dv, fragment) in [
            (&knowns[4], &knowns[0], 1.0, "'tau' (value reference 0) is not an unknown"),
            (&der[1], &vr_of("theta2"), 1.0, "'theta2' (value reference 11) is not a known"),
            (&der[1], &r, 1.0, "'r' (value reference 5) is not a known"),
            (&der[1], &knowns[0], f64::NAN, "dvKnown[0] = NaN is not finite"),
            (&der[1], &999, 1.0, "unknown value reference 999"),
            (&der[1], &*TRIAL, 1.0, "not Real"),
        ] {
            assert_eq!(dd(c, unknowns, 1, known, 1, &dv, out.as_mut_ptr()), Fmi2Status::Error, "{fragment}");
            fmu.expect_error(&[fragment]);
        }
        assert_eq!(dd(c, null(), 1, knowns.as_ptr(), 1, [1.0].as_ptr(), out.as_mut_ptr()), Fmi2Status::Error);
        fmu.expect_error(&["the array of unknowns is a null pointer"]);
        assert_eq!(dd(c, der.as_ptr(), 1, knowns.as_ptr(), 1, [1.0].as_ptr(), null_mut()), Fmi2Status::Error);
        fmu.expect_error(&["the result array is a null pointer"]);
        assert_eq!(out, before);
        assert_eq!(dd(c, null(), 0, null(), 0, null(), null_mut()), Fmi2Status::Ok, "an empty request is fine");
        fmu.free(c);
    }
}

fn vr_of(name: &str) -> u32 {
    importer_tests::vr("Pendubot", name)
}

#[test]
fn fmu_state_round_trips_and_bad_states_are_refused() {
    let fmu = Fmu::open();
    let c = fmu.initialized();
    fmu.run(c, 0.0, 50);
    let get: GetState = fmu.raw.sym("fmi2GetFMUstate");
    let set: SetState = fmu.raw.sym("fmi2SetFMUstate");
    let free: GetState = fmu.raw.sym("fmi2FreeFMUstate");
    let size_of: StateSize = fmu.raw.sym("fmi2SerializedFMUstateSize");
    let ser: Serialize = fmu.raw.sym("fmi2SerializeFMUstate");
    let de: Deserialize = fmu.raw.sym("fmi2DeSerializeFMUstate");
    unsafe {
        let mut state: *mut c_void = null_mut();
        assert_eq!(get(c, &mut state), Fmi2Status::Ok);
        let reference = fmu.run(c, 0.5, 300);
        assert_eq!(set(c, state), Fmi2Status::Ok);
        assert_eq!(fmu.run(c, 0.5, 300), reference, "restored state continues bit-identically");

        let mut size = 0;
        assert_eq!(size_of(c, state, &mut size), Fmi2Status::Ok);
        let mut blob = vec![0u8; size];
        assert_eq!(ser(c, state, blob.as_mut_ptr() as *mut c_char, size - 1), Fmi2Status::Error);
        fmu.expect_error(&["too small"]);
        assert_eq!(ser(c, state, blob.as_mut_ptr() as *mut c_char, size), Fmi2Status::Ok);

        // Into a second instance, which then continues exactly as the first did.
        let other = fmu.initialized();
        let mut restored: *mut c_void = null_mut();
        assert_eq!(de(other, blob.as_ptr() as *const c_char, size, &mut restored), Fmi2Status::Ok);
        assert_eq!(set(other, restored), Fmi2Status::Ok);
        assert_eq!(fmu.run(other, 0.5, 300), reference);
        let mut not_ours = restored;
        assert_eq!(set(c, not_ours), Fmi2Status::Error, "a state of another instance");
        fmu.expect_error(&["not created by this instance"]);
        assert_eq!(free(other, &mut not_ours), Fmi2Status::Ok);
        assert!(not_ours.is_null());
        assert_eq!(set(other, restored), Fmi2Status::Error, "freed");
        fmu.expect_error(&["already freed"]);

        // Corruptions of every kind.
        let mut fresh: *mut c_void = null_mut();
        let mut flipped = blob.clone();
        flipped[size / 2] ^= 0x40;
        assert_eq!(de(c, flipped.as_ptr() as *const c_char, size, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["checksum"]);
        assert_eq!(de(c, blob.as_ptr() as *const c_char, size - 3, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["bytes"]);
        let mut longer = blob.clone();
        longer.push(0);
        assert_eq!(de(c, longer.as_ptr() as *const c_char, size + 1, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["header describes"]);
        let garbage = [7u8; 64];
        assert_eq!(de(c, garbage.as_ptr() as *const c_char, 64, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["not a serialized FMU state"]);
        let mut foreign = blob.clone();
        // A blob another FMU wrote: a different GUID under a checksum that matches it.
        foreign[17] ^= 1; // inside the GUID
        let crc = crc32fast::hash(&foreign[..size - 4]);
        foreign[size - 4..].copy_from_slice(&crc.to_le_bytes());
        assert_eq!(de(c, foreign.as_ptr() as *const c_char, size, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["GUID"]);
        let mut version = blob.clone();
        version[8] = 9;
        assert_eq!(de(c, version.as_ptr() as *const c_char, size, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["format version 9"]);
        assert!(fresh.is_null());
        assert_eq!(de(c, null(), 10, &mut fresh), Fmi2Status::Error);
        fmu.expect_error(&["null"]);
        assert_eq!(set(c, null_mut()), Fmi2Status::Error);
        fmu.expect_error(&["null"]);
        let mut bogus = 0x1234usize as *mut c_void;
        assert_eq!(set(c, bogus), Fmi2Status::Error);
        fmu.expect_error(&["not created by this instance"]);
        assert_eq!(free(c, &mut bogus), Fmi2Status::Error);
        fmu.capture.take();

        // None of that disturbed the instance.
        assert_eq!(set(c, state), Fmi2Status::Ok);
        assert_eq!(fmu.run(c, 0.5, 300), reference);
        // Updating a state in place, then freeing twice.
        let same = state;
        assert_eq!(get(c, &mut state), Fmi2Status::Ok);
        assert_eq!(state, same);
        assert_eq!(free(c, &mut state), Fmi2Status::Ok);
        let mut stale = same;
        assert_eq!(free(c, &mut stale), Fmi2Status::Error);
        fmu.capture.take();
        fmu.free(other);
    }
    fmu.free(c); // frees nothing twice; leak checking is in the memory tests
}

#[test]
fn many_instances_live_side_by_side_and_on_threads() {
    let fmu = Fmu::open();
    let seeds = [1, 2, 3, 4];
    let sequential: Vec<Vec<Vec<f64>>> = seeds
        .iter()
        .map(|&s| {
            let c = fmu.instantiate();
            assert_eq!(fmu.set_int(c, *SEED, s), Fmi2Status::Ok);
            fmu.simple("fmi2EnterInitializationMode", c);
            fmu.simple("fmi2ExitInitializationMode", c);
            let r = fmu.run(c, 0.0, 400);
            fmu.free(c);
            r
        })
        .collect();
    let fmu = std::sync::Arc::new(fmu);
    let parallel: Vec<Vec<Vec<f64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .iter()
            .map(|&s| {
                let fmu = fmu.clone();
                scope.spawn(move || {
                    let c = fmu.instantiate();
                    assert_eq!(fmu.set_int(c, *SEED, s), Fmi2Status::Ok);
                    fmu.simple("fmi2EnterInitializationMode", c);
                    fmu.simple("fmi2ExitInitializationMode", c);
                    let r = fmu.run(c, 0.0, 400);
                    fmu.free(c);
                    r as Vec<Vec<f64>>
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, parallel);
    assert_ne!(sequential[0], sequential[1], "seeds matter");
}

#[test]
fn thousand_instantiate_free_cycles() {
    let fmu = Fmu::open();
    for i in 0..1000 {
        let c = fmu.initialized();
        if i % 100 == 0 {
            fmu.run(c, 0.0, 2);
        }
        fmu.free(c);
    }
    assert!(fmu.capture.errors().is_empty());
}
