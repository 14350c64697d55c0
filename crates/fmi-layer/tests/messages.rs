//! What the layer tells the host, through the exported FMI 3.0 functions of a small model (its
//! logger callback is an ordinary C function) and FMI 2.0's instantiation: the category of each
//! status, a panic's own message, the debug-logging switch per category, the states a refused call
//! is allowed in, why a variable cannot be set, and the resource location as the model receives it.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi_layer::{Causality, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability};
use fmi_layer::{Variable, fmi2::types::Fmi2CallbackFunctions};
use serde::{Deserialize, Serialize};

/// x' = k; the next step warns or panics on request; `resources` is the directory it was given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Chatty {
    x: f64,
    k: f64,
    mode: i32,
    resources: String,
}

const X: u32 = 0;
const K: u32 = 1;
const MODE: u32 = 2;
const TWICE_K: u32 = 3;
const RESOURCES: u32 = 4;
const WARN: i32 = 1;
const PANIC: i32 = 2;

impl Model for Chatty {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Chatty".into(),
            description: "a model that talks".into(),
            version: "1",
            author: "tests",
            license: "MIT",
            units: vec![],
            log_categories: vec![],
            default_experiment: fmi_layer::DefaultExperiment { step_size: 0.1, stop_time: None },
        }
    }
    fn variables() -> Vec<Variable<Self>> {
        let mut twice_k = Variable::real_output("twice_k", TWICE_K, Variability::Fixed, "2 k");
        twice_k.causality = Causality::CalculatedParameter;
        vec![
            Variable::real_output("x", X, Variability::Continuous, "integral of k")
                .initially_from(&[])
                .depends_on_inputs(&[])
                .read(|s: &Chatty| s.x),
            Variable::real_parameter("k", K, 1.0, "gain").bind(|s: &Chatty| s.k, |s, v| s.k = v),
            Variable::integer_parameter("mode", MODE, 0, "what the next step does")
                .tunable()
                .bind(|s: &Chatty| s.mode, |s, v| s.mode = v),
            twice_k.initially_from(&["k"]).read(|s: &Chatty| 2.0 * s.k),
            Variable::output("resources", RESOURCES, Variability::Fixed, VarType::String { start: None }, "dir")
                .initially_from(&[])
                .depends_on_inputs(&[])
                .read(|s: &Chatty| s.resources.clone()),
        ]
    }
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let resources = ctx.resource_dir.as_ref().map_or("none".into(), |d| d.display().to_string());
        Ok(Self { x: 0.0, k: 1.0, mode: 0, resources })
    }
    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        match self.mode {
            PANIC => panic!("the model's own words"),
            WARN => log.warning("a word of warning"),
            _ => {}
        }
        self.x += self.k * h;
        Ok(())
    }
}

fmi_layer::export_fmi2!(Chatty);
fmi_layer::export_fmi3!(Chatty);

use fmi2_exports as f2;
use fmi3_exports as f3;

/// (status, category, message) as the host's logger received them.
type Messages = Mutex<Vec<(c_int, String, String)>>;

unsafe extern "C" fn record(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    let messages = unsafe { &*(env as *const Messages) };
    messages.lock().unwrap().push((status, text(category), text(message)));
}

/// An FMI 3.0 Co-Simulation instance whose messages land in `messages`.
fn instance(messages: &Messages, logging_on: bool) -> *mut c_void {
    let token = CString::new(fmi_layer::description::guid::<Chatty>()).unwrap();
    let env = messages as *const Messages as *mut c_void;
    let c = unsafe {
        f3::fmi3InstantiateCoSimulation(
            c"chatty".as_ptr(),
            token.as_ptr(),
            null(),
            0,
            u8::from(logging_on),
            0,
            0,
            null(),
            0,
            env,
            Some(record),
            None,
        )
    };
    assert!(!c.is_null());
    c
}

fn initialize(c: *mut c_void) {
    unsafe {
        assert_eq!(f3::fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0) as i32, 0);
        assert_eq!(f3::fmi3ExitInitializationMode(c) as i32, 0);
    }
}

fn step(c: *mut c_void, t: f64) -> i32 {
    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
    unsafe { f3::fmi3DoStep(c, t, 0.1, 1, &mut event, &mut terminate, &mut early, &mut last) as i32 }
}

fn set_mode(c: *mut c_void, mode: i32) {
    assert_eq!(unsafe { f3::fmi3SetInt32(c, &MODE, 1, &mode, 1) } as i32, 0);
}

fn take(messages: &Messages) -> Vec<(c_int, String, String)> {
    std::mem::take(&mut *messages.lock().unwrap())
}

const WARNING: c_int = 1;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

#[test]
fn each_status_comes_in_its_category_and_a_panic_in_its_own_words() {
    let messages = Messages::default();
    let c = instance(&messages, true);
    initialize(c);
    set_mode(c, WARN);
    assert_eq!(step(c, 0.0), WARNING);
    let warned = take(&messages);
    assert!(
        warned.iter().any(|(s, cat, m)| *s == WARNING && cat == "logStatusWarning" && m.contains("a word of warning")),
        "{warned:?}"
    );
    let refused = unsafe { f3::fmi3SetFloat64(c, &99, 1, &1.0, 1) } as i32;
    assert_eq!(refused, ERROR);
    let errors = take(&messages);
    assert!(errors.iter().any(|(s, cat, m)| *s == ERROR && cat == "logStatusError" && m.contains("99")), "{errors:?}");
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !info.to_string().contains("the model's own words") {
            default(info)
        }
    }));
    set_mode(c, PANIC);
    assert_eq!(step(c, 0.1), FATAL);
    let fatal = take(&messages);
    assert!(
        fatal.iter().any(|(s, cat, m)| *s == FATAL && cat == "logStatusFatal" && m.contains("the model's own words")),
        "{fatal:?}"
    );
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn debug_logging_switches_the_named_categories_only() {
    let messages = Messages::default();
    let c = instance(&messages, false);
    let categories = [c"logEvents".as_ptr()];
    assert_eq!(unsafe { f3::fmi3SetDebugLogging(c, 1, 1, categories.as_ptr()) } as i32, 0);
    initialize(c);
    set_mode(c, WARN);
    assert_eq!(step(c, 0.0), WARNING, "the status says it, whether or not the category is on");
    let seen = take(&messages);
    assert!(seen.iter().any(|(_, cat, m)| cat == "logEvents" && m.contains("initialized at t = 0")), "{seen:?}");
    assert!(!seen.iter().any(|(_, cat, _)| cat == "logStatusWarning"), "warnings stay off: {seen:?}");
    let categories = [c"logStatusWarning".as_ptr()];
    assert_eq!(unsafe { f3::fmi3SetDebugLogging(c, 1, 1, categories.as_ptr()) } as i32, 0);
    let categories = [c"logEvents".as_ptr()];
    assert_eq!(unsafe { f3::fmi3SetDebugLogging(c, 0, 1, categories.as_ptr()) } as i32, 0);
    assert_eq!(step(c, 0.1), WARNING);
    assert_eq!(unsafe { f3::fmi3Terminate(c) } as i32, 0);
    let seen = take(&messages);
    assert!(seen.iter().any(|(_, cat, _)| cat == "logStatusWarning"), "{seen:?}");
    assert!(!seen.iter().any(|(_, cat, _)| cat == "logEvents"), "events are off again: {seen:?}");
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn a_refused_call_names_the_states_of_its_interface_and_standard_where_it_is_allowed() {
    let messages = Messages::default();
    let c = instance(&messages, false);
    assert_eq!(unsafe { f3::fmi3Terminate(c) } as i32, ERROR);
    let seen = take(&messages);
    // FMI 3.0 Co-Simulation: not Event or Continuous-Time Mode (Model Exchange), not Step Failed
    // (FMI 2.0 only).
    assert!(
        seen.iter().any(|(_, _, m)| m.ends_with("not allowed in state Instantiated; allowed in: Step Mode")),
        "{seen:?}"
    );
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn a_refused_set_says_why_the_variable_cannot_be_set() {
    let messages = Messages::default();
    let c = instance(&messages, false);
    assert_eq!(unsafe { f3::fmi3SetFloat64(c, &TWICE_K, 1, &3.0, 1) } as i32, ERROR);
    assert_eq!(unsafe { f3::fmi3SetFloat64(c, &X, 1, &3.0, 1) } as i32, ERROR);
    let seen: Vec<String> = take(&messages).into_iter().map(|(_, _, m)| m).collect();
    assert!(seen[0].ends_with("'twice_k' is a calculated parameter and cannot be set"), "{seen:?}");
    assert!(seen[1].ends_with("'x' is an output computed by the FMU; it cannot be set now"), "{seen:?}");
    unsafe { f3::fmi3FreeInstance(c) };
}

/// FMI 2.0 gives the resources as a URI; a bare absolute path is taken as one (with a warning),
/// anything else that is no URI is refused.
#[test]
fn the_fmi2_resource_location_reaches_the_model_as_a_directory() {
    let guid = CString::new(fmi_layer::description::guid::<Chatty>()).unwrap();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let resources = |location: &CStr| {
        let c =
            unsafe { f2::fmi2Instantiate(c"chatty".as_ptr(), 1, guid.as_ptr(), location.as_ptr(), &callbacks, 0, 0) };
        if c.is_null() {
            return None;
        }
        assert_eq!(unsafe { f2::fmi2EnterInitializationMode(c) } as i32, 0);
        let mut text: *const c_char = null();
        assert_eq!(unsafe { f2::fmi2GetString(c, &RESOURCES, 1, &mut text) } as i32, 0);
        let dir = unsafe { CStr::from_ptr(text) }.to_string_lossy().into_owned();
        unsafe { f2::fmi2FreeInstance(c) };
        Some(dir)
    };
    assert_eq!(resources(c"file:///opt/model/resources").as_deref(), Some("/opt/model/resources"));
    assert_eq!(resources(c"file:/opt/model/resources").as_deref(), Some("/opt/model/resources"));
    assert_eq!(resources(c"/opt/model/resources").as_deref(), Some("/opt/model/resources"));
    assert_eq!(resources(c"http://example.org/resources").as_deref(), Some("none"));
    assert_eq!(resources(c"model/resources"), None, "a relative path is no URI");
}
