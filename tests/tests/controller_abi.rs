//! ADHDPController.fmu's failure paths through the raw C ABI with a capturing logger: bad
//! parameters and weights files at initialization, saves that cannot be written.

use std::ffi::{CString, c_int};
use std::ptr::null;

use importer_tests::abi::{Component, DoStep, GetInt, GetReal, Instantiate, SetInt, SetReal, SetString, Simple};
use importer_tests::{Capture, Fmi2CallbackFunctions, Fmi2Status, RawFmu};

importer_tests::value_references!("ADHDPController" { LAMBDA = "lambda", N_HIDDEN = "n_hidden", LC0 = "lc0", TAU_MAX = "tau_max", SAVE_WEIGHTS = "save_weights", WEIGHTS_FILE = "weights_file" });

struct Ctrl {
    raw: RawFmu,
    capture: Capture,
    callbacks: Box<Fmi2CallbackFunctions>,
}

impl Ctrl {
    fn open() -> Self {
        let capture = Capture::default();
        let callbacks = Box::new(capture.callbacks());
        Self { raw: RawFmu::open("ADHDPController"), capture, callbacks }
    }
    fn instantiate(&self) -> Component {
        let guid = CString::new(self.raw.guid.clone()).unwrap();
        let c = unsafe {
            self.raw.sym::<Instantiate>("fmi2Instantiate")(
                c"ctrl".as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &*self.callbacks,
                0,
                1,
            )
        };
        assert!(!c.is_null());
        c
    }
    fn call(&self, name: &str, c: Component) -> Fmi2Status {
        unsafe { self.raw.sym::<Simple>(name)(c) }
    }
    fn set_real(&self, c: Component, vr: u32, v: f64) -> Fmi2Status {
        unsafe { self.raw.sym::<SetReal>("fmi2SetReal")(c, &vr, 1, &v) }
    }
    fn set_int(&self, c: Component, vr: u32, v: c_int) -> Fmi2Status {
        unsafe { self.raw.sym::<SetInt>("fmi2SetInteger")(c, &vr, 1, &v) }
    }
    fn set_string(&self, c: Component, vr: u32, v: &str) -> Fmi2Status {
        let s = CString::new(v).unwrap();
        unsafe { self.raw.sym::<SetString>("fmi2SetString")(c, &vr, 1, &s.as_ptr()) }
    }
    fn step(&self, c: Component, t: f64) -> Fmi2Status {
        unsafe { self.raw.sym::<DoStep>("fmi2DoStep")(c, t, 0.01, 1) }
    }
    fn errors(&self) -> Vec<String> {
        self.capture.errors()
    }
    fn free(&self, c: Component) {
        unsafe { self.raw.sym::<unsafe extern "C" fn(Component)>("fmi2FreeInstance")(c) }
    }
}

#[test]
fn meaningless_learner_parameters_are_refused_by_name() {
    let f = Ctrl::open();
    let c = f.instantiate();
    assert_eq!(f.set_real(c, *LAMBDA, 1.5), Fmi2Status::Error);
    assert!(f.errors()[0].contains("'lambda' is above its maximum 1"));
    assert_eq!(f.set_int(c, *N_HIDDEN, 0), Fmi2Status::Error);
    assert!(f.errors()[0].contains("'n_hidden' is below its minimum 1"));
    assert_eq!(f.set_real(c, *LC0, -0.1), Fmi2Status::Error);
    assert!(f.errors()[0].contains("'lc0' is below its minimum 0"));
    // An exclusive bound is not declared (FMI bounds are inclusive): the learner refuses it.
    assert_eq!(f.set_real(c, *TAU_MAX, 0.0), Fmi2Status::Ok, "no declared min; the learner rejects it");
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    let e = f.errors();
    assert!(e[0].contains("tau_max = 0 must be finite and > 0"), "{e:?}");
    assert_eq!(f.set_real(c, *TAU_MAX, 0.5), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    f.free(c);
}

#[test]
fn a_corrupt_weights_file_is_an_error_not_a_fresh_start() {
    let f = Ctrl::open();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.json");
    std::fs::write(&path, "{\"format\": \"pendubot-adhdp weights\", \"version\": 1").unwrap();
    let c = f.instantiate();
    assert_eq!(f.set_string(c, *WEIGHTS_FILE, path.to_str().unwrap()), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    let e = f.errors();
    assert!(e[0].contains("w.json") && e[0].contains("not valid JSON"), "{e:?}");
    // Pointing at no file at all starts fresh, and says so.
    assert_eq!(f.set_string(c, *WEIGHTS_FILE, dir.path().join("new.json").to_str().unwrap()), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    assert!(f.capture.take().iter().any(|m| m.text.contains("starting from fresh weights")));
    f.free(c);
}

#[test]
fn a_save_that_cannot_be_written_reports_an_error_and_training_goes_on() {
    let f = Ctrl::open();
    let c = f.instantiate();
    assert_eq!(f.set_string(c, *WEIGHTS_FILE, "/nonexistent-directory/w.json"), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.step(c, 0.0), Fmi2Status::Ok);
    let save = 1;
    assert_eq!(unsafe { f.raw.sym::<SetInt>("fmi2SetBoolean")(c, &*SAVE_WEIGHTS, 1, &save) }, Fmi2Status::Ok);
    assert_eq!(f.step(c, 0.01), Fmi2Status::Error, "the requested save failed");
    let e = f.errors();
    assert!(e[0].contains("/nonexistent-directory/w.json") && e[0].contains("kept in memory"), "{e:?}");
    assert_eq!(f.step(c, 0.02), Fmi2Status::Ok, "the step stood and the next one runs");
    assert_eq!(f.call("fmi2Terminate", c), Fmi2Status::Error, "the save at termination fails too");
    let e = f.errors();
    assert!(e[0].contains("cannot write weights file") && e[0].contains("stays in state Step Complete"), "{e:?}");
    f.free(c);
}

#[test]
fn a_refused_terminate_leaves_the_instance_where_it_was() {
    let f = Ctrl::open();
    let dir = tempfile::tempdir().unwrap();
    let c = f.instantiate();
    assert_eq!(f.set_string(c, *WEIGHTS_FILE, "/nonexistent-directory/w.json"), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.step(c, 0.0), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2Terminate", c), Fmi2Status::Error);
    // Still in Step Complete: it steps on, a tunable parameter can be set, and once the save
    // can be written it terminates.
    assert_eq!(f.step(c, 0.01), Fmi2Status::Ok, "{:?}", f.errors());
    let path = dir.path().join("w.json");
    assert_eq!(f.set_string(c, *WEIGHTS_FILE, path.to_str().unwrap()), Fmi2Status::Ok, "{:?}", f.errors());
    assert_eq!(f.call("fmi2Terminate", c), Fmi2Status::Ok, "{:?}", f.errors());
    assert!(path.exists());
    assert_eq!(f.step(c, 0.02), Fmi2Status::Error, "terminated now");
    f.free(c);
}

#[test]
fn a_diverging_learner_reports_it_and_never_emits_nan_torque() {
    let vr = |name| importer_tests::vr("ADHDPController", name);
    let f = Ctrl::open();
    let c = f.instantiate();
    for (r, v) in [(*LC0, 1e300), (vr("la0"), 1e300), (vr("critic_renorm"), 0.0)] {
        assert_eq!(f.set_real(c, r, v), Fmi2Status::Ok);
    }
    assert_eq!(f.set_int(c, vr("lr_every"), 0), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    let set: SetReal = f.raw.sym("fmi2SetReal");
    let get: unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> Fmi2Status = f.raw.sym("fmi2GetReal");
    let get_int: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> Fmi2Status =
        f.raw.sym("fmi2GetInteger");
    let mut warnings = 0;
    for k in 0..200 {
        let x = [0.02 * ((k % 9) as f64 - 4.0), 0.1, -0.01, 0.3, if k % 50 == 49 { -1.0 } else { 0.0 }];
        assert_eq!(unsafe { set(c, [0u32, 1, 2, 3, 4].as_ptr(), 5, x.as_ptr()) }, Fmi2Status::Ok);
        let s = f.step(c, k as f64 * 0.01);
        assert!(matches!(s, Fmi2Status::Ok | Fmi2Status::Warning), "{s:?}");
        warnings += (s == Fmi2Status::Warning) as u32;
        let mut out = [0.0; 3];
        assert_eq!(unsafe { get(c, [vr("u"), vr("tau"), vr("J")].as_ptr(), 3, out.as_mut_ptr()) }, Fmi2Status::Ok);
        assert!(out.iter().all(|v| v.is_finite()) && out[1].abs() == 0.5, "{out:?}");
    }
    let mut n = 0;
    assert_eq!(unsafe { get_int(c, &vr("divergences"), 1, &mut n) }, Fmi2Status::Ok);
    assert!(warnings > 0 && n as u32 == warnings, "{warnings} warnings, {n} divergences");
    assert!(f.capture.take().iter().any(|m| m.category == "logStatusWarning" && m.text.contains("rolled back")));
    f.free(c);
}

#[test]
fn model_lqr_keeps_its_gain_on_bad_data_and_says_why() {
    let vr = |name| importer_tests::vr("ADHDPController", name);
    let f = Ctrl::open();
    let c = f.instantiate();
    assert_eq!(f.set_int(c, vr("algorithm"), 2), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
    // A plant that never moves: every transition is the same, the regressor singular.
    for k in 0..30 {
        assert_eq!(f.step(c, k as f64 * 0.01), Fmi2Status::Ok, "a refused gain update is no error");
    }
    let get_int: GetInt = f.raw.sym("fmi2GetInteger");
    let (mut designs, mut kept) = (0, 0);
    assert_eq!(unsafe { get_int(c, &vr("designs"), 1, &mut designs) }, Fmi2Status::Ok);
    assert_eq!(unsafe { get_int(c, &vr("kept_gains"), 1, &mut kept) }, Fmi2Status::Ok);
    assert_eq!(designs, 0);
    assert!(kept > 0);
    let events: Vec<String> =
        f.capture.take().into_iter().filter(|m| m.category == "logEvents").map(|m| m.text).collect();
    let refused: Vec<&String> = events.iter().filter(|t| t.contains("gain update refused")).collect();
    assert_eq!(refused.len(), kept as usize, "{events:?}");
    assert!(refused[0].contains("regressor is singular"), "{}", refused[0]);
    let get: GetReal = f.raw.sym("fmi2GetReal");
    let mut tau = 0.0;
    assert_eq!(unsafe { get(c, &vr("tau"), 1, &mut tau) }, Fmi2Status::Ok);
    assert_eq!(tau.abs(), 0.5, "it keeps exploring");
    f.free(c);
}

#[test]
fn pretrained_weights_of_an_algorithm_that_has_none_are_refused_by_name() {
    let vr = |name| importer_tests::vr("ADHDPController", name);
    let f = Ctrl::open();
    let guid = CString::new(f.raw.guid.clone()).unwrap();
    let uri = f.raw.resource_uri();
    let instantiate: Instantiate = f.raw.sym("fmi2Instantiate");
    let c = unsafe { instantiate(c"ctrl".as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &*f.callbacks, 0, 1) };
    assert!(!c.is_null());
    let set_bool: SetInt = f.raw.sym("fmi2SetBoolean");
    assert_eq!(unsafe { set_bool(c, &vr("pretrained"), 1, &1) }, Fmi2Status::Ok);
    assert_eq!(f.set_int(c, vr("algorithm"), 1), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    let e = f.errors();
    assert!(e[0].contains("packs no pretrained weights for algorithm = hdp"), "{e:?}");
    // Corrected, it starts: model_lqr has packed weights.
    assert_eq!(f.set_int(c, vr("algorithm"), 2), Fmi2Status::Ok);
    assert_eq!(f.call("fmi2ExitInitializationMode", c), Fmi2Status::Ok, "{:?}", f.errors());
    assert!(f.capture.take().iter().any(|m| m.text.contains("pretrained weights loaded")));
    f.free(c);
}
