//! The Model Exchange interface of both plants over the raw C ABI: a host's integrator loop
//! drives the states, the failure box fires state events, the restart is a time event that
//! reinitializes the states from the same seeded stream as Co-Simulation, and every call in the
//! wrong state or with bad arguments is refused with fmi2Error and no effect.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

use fmi_layer::fmi2::types::Fmi2EventInfo;
use importer_tests::abi::{
    Component, DoStep, Free, GetInt, GetReal, GetState, Instantiate, Serialize, SetInt, SetReal, SetState, Setup,
    Simple, StateSize,
};
use importer_tests::{Capture, Fmi2CallbackFunctions, Fmi2Status, RawFmu};

type Array = unsafe extern "C" fn(Component, *mut f64, usize) -> Fmi2Status;
type SetStates = unsafe extern "C" fn(Component, *const f64, usize) -> Fmi2Status;
type SetTime = unsafe extern "C" fn(Component, f64) -> Fmi2Status;
type NewDiscrete = unsafe extern "C" fn(Component, *mut Fmi2EventInfo) -> Fmi2Status;
type Completed = unsafe extern "C" fn(Component, c_int, *mut c_int, *mut c_int) -> Fmi2Status;
type SetBool = unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> Fmi2Status;
type Deserialize = unsafe extern "C" fn(Component, *const c_char, usize, *mut *mut c_void) -> Fmi2Status;

const ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

struct Plant {
    raw: RawFmu,
    name: &'static str,
    capture: Capture,
    callbacks: Box<Fmi2CallbackFunctions>,
    states: Vec<u32>,
    derivatives: Vec<u32>,
}

impl Plant {
    fn open(name: &'static str) -> Self {
        let capture = Capture::default();
        let callbacks = Box::new(capture.callbacks());
        let names: &[&str] =
            if name == "Pendubot" { &["q1", "dq1", "q2", "dq2"] } else { &["theta", "dtheta", "x", "dx"] };
        let states = names.iter().map(|n| importer_tests::vr(name, n)).collect();
        let derivatives = names.iter().map(|n| importer_tests::vr(name, &format!("der({n})"))).collect();
        Self { raw: RawFmu::open(name), name, capture, callbacks, states, derivatives }
    }

    fn vr(&self, name: &str) -> u32 {
        importer_tests::vr(self.name, name)
    }

    fn instantiate(&self, fmu_type: c_int) -> Component {
        let guid = CString::new(self.raw.guid.clone()).unwrap();
        let f: Instantiate = self.raw.sym("fmi2Instantiate");
        unsafe { f(c"plant".as_ptr(), fmu_type, guid.as_ptr(), null(), &*self.callbacks, 0, 1) }
    }

    /// An ME instance in Event Mode after initialization, with `seed`.
    fn initialized(&self, seed: c_int) -> Component {
        let c = self.instantiate(0);
        assert!(!c.is_null(), "{:?}", self.capture.errors());
        unsafe {
            assert_eq!(self.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            let seed_vr = self.vr("seed");
            assert_eq!(self.raw.sym::<SetInt>("fmi2SetInteger")(c, &seed_vr, 1, &seed), Fmi2Status::Ok);
        }
        assert_eq!(self.simple("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
        assert_eq!(self.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
        c
    }

    fn simple(&self, name: &str, c: Component) -> Fmi2Status {
        unsafe { self.raw.sym::<Simple>(name)(c) }
    }

    fn array(&self, name: &str, c: Component, n: usize) -> Result<Vec<f64>, Fmi2Status> {
        let mut v = vec![f64::NAN; n];
        match unsafe { self.raw.sym::<Array>(name)(c, v.as_mut_ptr(), n) } {
            Fmi2Status::Ok => Ok(v),
            s => Err(s),
        }
    }

    fn states(&self, c: Component) -> Vec<f64> {
        self.array("fmi2GetContinuousStates", c, 4).unwrap()
    }

    fn set_states(&self, c: Component, x: &[f64]) -> Fmi2Status {
        unsafe { self.raw.sym::<SetStates>("fmi2SetContinuousStates")(c, x.as_ptr(), x.len()) }
    }

    fn set_time(&self, c: Component, t: f64) -> Fmi2Status {
        unsafe { self.raw.sym::<SetTime>("fmi2SetTime")(c, t) }
    }

    fn get_real(&self, c: Component, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { self.raw.sym::<GetReal>("fmi2GetReal")(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(s, Fmi2Status::Ok, "{:?}", self.capture.errors());
        v
    }

    fn get_int(&self, c: Component, name: &str) -> c_int {
        let (vr, mut v) = (self.vr(name), -1);
        assert_eq!(unsafe { self.raw.sym::<GetInt>("fmi2GetInteger")(c, &vr, 1, &mut v) }, Fmi2Status::Ok);
        v
    }

    fn failed(&self, c: Component) -> bool {
        let (vr, mut v) = (self.vr("failed"), -1);
        assert_eq!(unsafe { self.raw.sym::<GetInt>("fmi2GetBoolean")(c, &vr, 1, &mut v) }, Fmi2Status::Ok);
        v == 1
    }

    fn new_discrete_states(&self, c: Component) -> Fmi2EventInfo {
        let mut info = Fmi2EventInfo::default();
        let s = unsafe { self.raw.sym::<NewDiscrete>("fmi2NewDiscreteStates")(c, &mut info) };
        assert_eq!(s, Fmi2Status::Ok, "{:?}", self.capture.errors());
        assert_eq!(info.new_discrete_states_needed, 0, "one update reaches the fixed point");
        info
    }

    /// Asserts one error was logged, mentioning every fragment.
    fn expect_error(&self, fragments: &[&str]) {
        let errors = self.capture.errors();
        assert_eq!(errors.len(), 1, "expected one error message, got {errors:?}");
        for f in fragments {
            assert!(errors[0].contains(f), "'{}' does not mention '{f}'", errors[0]);
        }
    }

    /// What a simple host does: RK4 steps of `h` with the input `u` (by name) held, a state event
    /// where an event indicator changes sign (at the step's end, as a solver without root finding
    /// places it), time events exactly at their time. Returns (time, trial, failed, states) at
    /// every step and event until `t_end`.
    fn integrate(&self, c: Component, input: &str, u: f64, h: f64, t_end: f64) -> Vec<(f64, c_int, bool, Vec<f64>)> {
        let u_vr = self.vr(input);
        unsafe { assert_eq!(self.raw.sym::<SetReal>("fmi2SetReal")(c, &u_vr, 1, &u), Fmi2Status::Ok) };
        let mut info = self.new_discrete_states(c);
        assert_eq!(self.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
        let mut t = 0.0;
        let mut z = self.array("fmi2GetEventIndicators", c, 2).unwrap();
        let mut log = vec![];
        let derivative = |x: &[f64], t: f64| {
            assert_eq!(self.set_time(c, t), Fmi2Status::Ok);
            assert_eq!(self.set_states(c, x), Fmi2Status::Ok);
            self.array("fmi2GetDerivatives", c, 4).unwrap()
        };
        while t < t_end - 1e-12 {
            let next_event = (info.next_event_time_defined == 1).then_some(info.next_event_time);
            let dt = next_event.map_or(h, |te| h.min(te - t));
            let x = self.states(c);
            let k1 = derivative(&x, t);
            let at = |k: &[f64], a: f64| x.iter().zip(k).map(|(x, k)| x + a * k).collect::<Vec<_>>();
            let k2 = derivative(&at(&k1, dt / 2.0), t + dt / 2.0);
            let k3 = derivative(&at(&k2, dt / 2.0), t + dt / 2.0);
            let k4 = derivative(&at(&k3, dt), t + dt);
            let next: Vec<f64> =
                (0..4).map(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])).collect();
            t += dt;
            assert_eq!(self.set_time(c, t), Fmi2Status::Ok);
            assert_eq!(self.set_states(c, &next), Fmi2Status::Ok);
            let (mut enter, mut terminate) = (-1, -1);
            let completed: Completed = self.raw.sym("fmi2CompletedIntegratorStep");
            assert_eq!(unsafe { completed(c, 1, &mut enter, &mut terminate) }, Fmi2Status::Ok);
            assert_eq!((enter, terminate), (0, 0));
            let z_new = self.array("fmi2GetEventIndicators", c, 2).unwrap();
            let crossed = z.iter().zip(&z_new).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
            let timed = next_event.is_some_and(|te| t >= te);
            if crossed || timed {
                assert_eq!(self.simple("fmi2EnterEventMode", c), Fmi2Status::Ok);
                info = self.new_discrete_states(c);
                assert_eq!(self.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
            }
            z = self.array("fmi2GetEventIndicators", c, 2).unwrap();
            log.push((t, self.get_int(c, "trial"), self.failed(c), self.states(c)));
        }
        log
    }
}

#[test]
fn both_plants_export_the_model_exchange_functions_and_the_controller_refuses_it() {
    for name in ["Pendubot", "CartPole", "ADHDPController"] {
        let raw = RawFmu::open(name);
        for f in ME_FUNCTIONS {
            unsafe { raw.lib.get::<*const c_void>(f.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {f}: {e}"));
        }
    }
    let capture = Capture::default();
    let callbacks = capture.callbacks();
    let raw = RawFmu::open("ADHDPController");
    let guid = CString::new(raw.guid.clone()).unwrap();
    let f: Instantiate = raw.sym("fmi2Instantiate");
    assert!(unsafe { f(c"c".as_ptr(), 0, guid.as_ptr(), null(), &callbacks, 0, 0) }.is_null());
    let errors = capture.errors();
    assert!(errors.len() == 1 && errors[0].contains("Co-Simulation FMU (fmi2CoSimulation = 1) only"), "{errors:?}");
}

#[test]
fn states_derivatives_and_indicators_agree_with_the_variables() {
    for name in ["Pendubot", "CartPole"] {
        let p = Plant::open(name);
        let c = p.initialized(4);
        let x = p.states(c);
        assert_eq!(x, p.get_real(c, &p.states), "{name}: the state vector is the state variables in order");
        assert_eq!(p.array("fmi2GetNominalsOfContinuousStates", c, 4).unwrap(), vec![1.0; 4]);
        assert_eq!(p.array("fmi2GetDerivatives", c, 4).unwrap(), p.get_real(c, &p.derivatives));
        assert_eq!(p.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
        let moved = [0.1, -0.2, 0.05, 0.3];
        assert_eq!(p.set_states(c, &moved), Fmi2Status::Ok);
        assert_eq!(p.states(c), moved);
        assert_eq!(p.get_real(c, &p.states), moved, "{name}: the outputs follow the states");
        let dx = p.array("fmi2GetDerivatives", c, 4).unwrap();
        assert_eq!((dx[0], dx[2]), (moved[1], moved[3]), "{name}: kinematic rows");
        let z = p.array("fmi2GetEventIndicators", c, 2).unwrap();
        let bounds = if name == "Pendubot" { ["q1_max", "q2_max"] } else { ["theta_max", "x_max"] };
        let b = p.get_real(c, &[p.vr(bounds[0]), p.vr(bounds[1])]);
        assert_eq!(z, vec![b[0] - moved[0].abs(), b[1] - moved[2].abs()], "{name}: positive inside the box");
        assert!(p.capture.errors().is_empty());
        unsafe { p.raw.sym::<Free>("fmi2FreeInstance")(c) };
    }
}

#[test]
fn a_failure_is_a_state_event_and_the_next_trial_a_time_event_from_the_seeded_stream() {
    for (name, input, u) in [("Pendubot", "tau", 0.5), ("CartPole", "F", 10.0)] {
        let p = Plant::open(name);
        let c = p.initialized(3);
        let first = p.states(c);
        let log = p.integrate(c, input, u, 1e-3, 3.0);
        let fail = log.iter().position(|(_, _, failed, _)| *failed).expect("a constant input fails the trial");
        let (t_fail, trial, _, _) = log[fail].clone();
        assert_eq!(trial, 1);
        let restart = log.iter().position(|(_, trial, _, _)| *trial == 2).unwrap();
        let (t_restart, _, failed, start) = log[restart].clone();
        assert!((t_restart - (t_fail + 0.01)).abs() < 1e-12, "{name}: restart_delay after the failure");
        assert!(!failed);
        // The start of trial 2 is Co-Simulation's: the second draw of the same stream.
        let cs = p.instantiate(1);
        unsafe {
            let seed_vr = p.vr("seed");
            assert_eq!(p.raw.sym::<SetInt>("fmi2SetInteger")(cs, &seed_vr, 1, &3), Fmi2Status::Ok);
        }
        p.simple("fmi2EnterInitializationMode", cs);
        p.simple("fmi2ExitInitializationMode", cs);
        assert_eq!(p.get_real(cs, &p.states), first, "{name}: trial 1 starts alike");
        let restart_vr = p.vr("restart");
        unsafe {
            let set_bool: SetBool = p.raw.sym("fmi2SetBoolean");
            assert_eq!(set_bool(cs, &restart_vr, 1, &1), Fmi2Status::Ok);
            assert_eq!(p.raw.sym::<DoStep>("fmi2DoStep")(cs, 0.0, 0.01, 1), Fmi2Status::Ok);
        }
        assert_eq!(p.get_real(cs, &p.states), start, "{name}: trial 2 starts alike");
        unsafe {
            p.raw.sym::<Free>("fmi2FreeInstance")(cs);
            p.raw.sym::<Free>("fmi2FreeInstance")(c);
        }
    }
}

#[test]
fn a_rising_edge_of_restart_in_event_mode_starts_the_next_trial_once() {
    let p = Plant::open("Pendubot");
    let c = p.initialized(5);
    let set_bool: SetBool = p.raw.sym("fmi2SetBoolean");
    let restart = p.vr("restart");
    p.new_discrete_states(c);
    assert_eq!(p.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
    // A discrete input cannot change in Continuous-Time Mode.
    assert_eq!(unsafe { set_bool(c, &restart, 1, &1) }, Fmi2Status::Error);
    p.expect_error(&["'restart' is a discrete input", "Event Mode"]);
    assert_eq!(p.simple("fmi2EnterEventMode", c), Fmi2Status::Ok);
    assert_eq!(unsafe { set_bool(c, &restart, 1, &1) }, Fmi2Status::Ok);
    let info = p.new_discrete_states(c);
    assert_eq!((info.values_of_continuous_states_changed, p.get_int(c, "trial")), (1, 2));
    let info = p.new_discrete_states(c);
    assert_eq!((info.values_of_continuous_states_changed, p.get_int(c, "trial")), (0, 2), "an edge, not a level");
    unsafe { p.raw.sym::<Free>("fmi2FreeInstance")(c) };
}

#[test]
fn wrong_state_and_bad_argument_calls_are_refused_without_effect() {
    let p = Plant::open("Pendubot");
    let c = p.instantiate(0);
    assert_eq!(p.array("fmi2GetDerivatives", c, 4), Err(Fmi2Status::Error));
    p.expect_error(&["fmi2GetDerivatives", "not allowed in state Instantiated"]);
    unsafe { p.raw.sym::<Free>("fmi2FreeInstance")(c) };
    let c = p.initialized(1);
    let x0 = p.states(c);
    // Event Mode: no states may be set, no step taken.
    assert_eq!(p.set_states(c, &[0.0; 4]), Fmi2Status::Error);
    p.expect_error(&["fmi2SetContinuousStates", "not allowed in state Event Mode", "Continuous-Time Mode"]);
    assert_eq!(unsafe { p.raw.sym::<DoStep>("fmi2DoStep")(c, 0.0, 0.01, 1) }, Fmi2Status::Error);
    p.expect_error(&["a Co-Simulation function", "instantiated for Model Exchange"]);
    assert_eq!(p.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
    let mut info = Fmi2EventInfo::default();
    assert_eq!(unsafe { p.raw.sym::<NewDiscrete>("fmi2NewDiscreteStates")(c, &mut info) }, Fmi2Status::Error);
    p.expect_error(&["not allowed in state Continuous-Time Mode"]);
    assert_eq!(unsafe { p.raw.sym::<NewDiscrete>("fmi2NewDiscreteStates")(c, null_mut()) }, Fmi2Status::Error);
    p.capture.take();
    // Bad values: wrong counts, NaN, null arrays, a non-finite time.
    assert_eq!(p.set_states(c, &[0.0; 3]), Fmi2Status::Error);
    p.expect_error(&["3 values given, but this FMU has 4 continuous states"]);
    assert_eq!(p.set_states(c, &[0.0, f64::NAN, 0.0, 0.0]), Fmi2Status::Error);
    p.expect_error(&["x[1] = NaN (state 'dq1') is not finite"]);
    assert_eq!(p.array("fmi2GetEventIndicators", c, 3), Err(Fmi2Status::Error));
    p.expect_error(&["this FMU has 2 event indicators"]);
    assert_eq!(unsafe { p.raw.sym::<SetStates>("fmi2SetContinuousStates")(c, null(), 4) }, Fmi2Status::Error);
    p.expect_error(&["x is a null pointer"]);
    assert_eq!(p.set_time(c, f64::INFINITY), Fmi2Status::Error);
    p.expect_error(&["time inf is not finite"]);
    let max_substeps = p.vr("max_substeps");
    assert_eq!(unsafe { p.raw.sym::<SetInt>("fmi2SetInteger")(c, &max_substeps, 1, &5) }, Fmi2Status::Error);
    p.expect_error(&["tunable parameter", "Event Mode"]);
    assert_eq!(p.states(c), x0, "nothing changed");
    // A Co-Simulation instance has no Model Exchange functions.
    let cs = p.instantiate(1);
    p.simple("fmi2EnterInitializationMode", cs);
    p.simple("fmi2ExitInitializationMode", cs);
    p.capture.take();
    assert_eq!(p.array("fmi2GetContinuousStates", cs, 4), Err(Fmi2Status::Error));
    p.expect_error(&["a Model Exchange function", "instantiated for Co-Simulation"]);
    unsafe {
        p.raw.sym::<Free>("fmi2FreeInstance")(cs);
        p.raw.sym::<Free>("fmi2FreeInstance")(c);
    }
}

#[test]
fn fmu_states_restore_under_model_exchange_and_do_not_cross_interfaces() {
    let p = Plant::open("Pendubot");
    let c = p.initialized(2);
    let get: GetState = p.raw.sym("fmi2GetFMUstate");
    let set: SetState = p.raw.sym("fmi2SetFMUstate");
    let size_of: StateSize = p.raw.sym("fmi2SerializedFMUstateSize");
    let ser: Serialize = p.raw.sym("fmi2SerializeFMUstate");
    let de: Deserialize = p.raw.sym("fmi2DeSerializeFMUstate");
    unsafe {
        let mut state = null_mut();
        assert_eq!(get(c, &mut state), Fmi2Status::Ok);
        let reference = p.integrate(c, "tau", -0.5, 1e-3, 1.0);
        assert_eq!(set(c, state), Fmi2Status::Ok);
        assert_eq!(p.integrate(c, "tau", -0.5, 1e-3, 1.0), reference, "a restored state replays exactly");
        let mut size = 0;
        assert_eq!(size_of(c, state, &mut size), Fmi2Status::Ok);
        let mut blob = vec![0u8; size];
        assert_eq!(ser(c, state, blob.as_mut_ptr() as *mut c_char, size), Fmi2Status::Ok);
        let cs = p.instantiate(1);
        let mut restored = null_mut();
        assert_eq!(de(cs, blob.as_ptr() as *const c_char, size, &mut restored), Fmi2Status::Error);
        p.expect_error(&["saved in state Event Mode", "Co-Simulation instance"]);
        assert!(restored.is_null());
        p.raw.sym::<Free>("fmi2FreeInstance")(cs);
        p.raw.sym::<Free>("fmi2FreeInstance")(c);
    }
}

#[test]
fn the_cart_pole_refuses_noise_under_model_exchange() {
    let p = Plant::open("CartPole");
    let c = p.instantiate(0);
    let noise = p.vr("sensor_noise");
    unsafe { assert_eq!(p.raw.sym::<SetReal>("fmi2SetReal")(c, &noise, 1, &0.1), Fmi2Status::Ok) };
    p.simple("fmi2EnterInitializationMode", c);
    assert_eq!(p.simple("fmi2ExitInitializationMode", c), Fmi2Status::Error);
    p.expect_error(&["sensor_noise = 0.1 must be 0 under Model Exchange"]);
    unsafe { assert_eq!(p.raw.sym::<SetReal>("fmi2SetReal")(c, &noise, 1, &0.0), Fmi2Status::Ok) };
    assert_eq!(p.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok, "corrected, it initializes");
    unsafe { p.raw.sym::<Free>("fmi2FreeInstance")(c) };
}

#[test]
fn without_restarts_a_failure_schedules_nothing_and_the_trial_follows_the_box() {
    // Pendubot.fmu with reset_on_failure = false, and (for comparison) with its default true.
    for restarts in [false, true] {
        let p = Plant::open("Pendubot");
        let c = p.instantiate(0);
        assert!(!c.is_null(), "{:?}", p.capture.errors());
        let set_bool: SetBool = p.raw.sym("fmi2SetBoolean");
        let reset_vr = p.vr("reset_on_failure");
        unsafe {
            assert_eq!(p.raw.sym::<Setup>("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            assert_eq!(set_bool(c, &reset_vr, 1, &c_int::from(restarts)), Fmi2Status::Ok);
        }
        assert_eq!(p.simple("fmi2EnterInitializationMode", c), Fmi2Status::Ok);
        assert_eq!(p.simple("fmi2ExitInitializationMode", c), Fmi2Status::Ok);
        p.new_discrete_states(c);
        let event_at = |x: &[f64], t: f64| {
            assert_eq!(p.simple("fmi2EnterContinuousTimeMode", c), Fmi2Status::Ok);
            assert_eq!(p.set_time(c, t), Fmi2Status::Ok);
            assert_eq!(p.set_states(c, x), Fmi2Status::Ok);
            assert_eq!(p.simple("fmi2EnterEventMode", c), Fmi2Status::Ok);
            p.new_discrete_states(c)
        };
        let outside = [1.0, 0.0, 0.0, 0.0]; // q1 = 1 rad, beyond q1_max = 40 deg
        let info = event_at(&outside, 0.5);
        assert!(p.failed(c), "restarts = {restarts}: the trial has failed");
        assert_eq!(p.get_int(c, "trial"), 1);
        assert_eq!(p.states(c), outside, "the failure event moves no state");
        if restarts {
            assert_eq!((info.next_event_time_defined, info.next_event_time), (1, 0.51), "restart_delay later");
            continue;
        }
        assert_eq!(info.next_event_time_defined, 0, "without restarts nothing is scheduled");
        let inside = [0.1, 0.0, 0.0, 0.0];
        let info = event_at(&inside, 0.6);
        assert!(!p.failed(c), "back inside the box, the trial is no longer failed");
        assert_eq!((p.get_int(c, "trial"), info.values_of_continuous_states_changed), (1, 0));
        assert_eq!(p.states(c), inside);
        unsafe { p.raw.sym::<Free>("fmi2FreeInstance")(c) };
    }
}
