//! Helpers for importer-level tests: where the built FMUs are, a capturing C logger, and raw
//! access to an FMU's C functions for calls no safe importer would make.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub use fmi_layer::fmi2::types::{Fmi2CallbackFunctions, Fmi2Status};

/// `dist/<name>.fmu`, or `$FMU_DIST/<name>.fmu`; panics with the command that builds it.
pub fn fmu_path(name: &str) -> PathBuf {
    let dist = std::env::var_os("FMU_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist"));
    let path = dist.join(format!("{name}.fmu"));
    assert!(path.is_file(), "{} is missing: run scripts/build first", path.display());
    path
}

/// One message as the host's logger received it.
#[derive(Clone, Debug)]
pub struct Message {
    pub instance: String,
    pub status: i32,
    pub category: String,
    pub format: String,
    pub text: String,
}

#[repr(C)]
struct CaptureEnv {
    record: extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char),
    user: *const Mutex<Vec<Message>>,
}

unsafe extern "C" {
    fn capture_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

fn lossy(p: *const c_char) -> String {
    if p.is_null() { "<null>".into() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() }
}

extern "C" fn record(
    user: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    let sink = unsafe { &*(user as *const Mutex<Vec<Message>>) };
    sink.lock().unwrap().push(Message {
        instance: lossy(instance),
        status,
        category: lossy(category),
        format: lossy(format),
        text: lossy(text),
    });
}

/// A logger that records every message; keep it alive as long as the instance.
pub struct Capture {
    env: Box<CaptureEnv>,
    messages: Box<Mutex<Vec<Message>>>,
}

impl Default for Capture {
    fn default() -> Self {
        let messages = Box::new(Mutex::new(Vec::new()));
        let env = Box::new(CaptureEnv { record, user: &*messages });
        Self { env, messages }
    }
}

impl Capture {
    pub fn callbacks(&self) -> Fmi2CallbackFunctions {
        Fmi2CallbackFunctions {
            // SAFETY: capture_logger has exactly the fmi2CallbackLogger signature.
            logger: Some(unsafe {
                std::mem::transmute::<*const (), fmi_layer::fmi2::types::Fmi2CallbackLogger>(
                    capture_logger as *const (),
                )
            }),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*self.env as *const CaptureEnv as *mut c_void,
        }
    }

    /// Takes the messages recorded so far.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }

    /// Takes the messages and returns the texts of those with status fmi2Error or worse.
    pub fn errors(&self) -> Vec<String> {
        self.take().into_iter().filter(|m| m.status >= Fmi2Status::Error as i32).map(|m| m.text).collect()
    }
}

/// An FMU unpacked into a temporary directory with its library loaded.
pub struct RawFmu {
    pub dir: tempfile::TempDir,
    pub lib: libloading::Library,
    pub guid: String,
    pub model_description: String,
}

impl RawFmu {
    pub fn open(name: &str) -> Self {
        Self::open_file(name, &format!("binaries/linux64/{name}.so"))
    }

    /// The FMI 3.0 FMU `dist/<name>-fmi3.fmu` (the same library, another platform folder).
    pub fn open3(name: &str) -> Self {
        Self::open_file(&format!("{name}-fmi3"), &format!("binaries/x86_64-linux/{name}.so"))
    }

    fn open_file(fmu: &str, library: &str) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let file = std::fs::File::open(fmu_path(fmu)).unwrap();
        zip::ZipArchive::new(file).unwrap().extract(dir.path()).unwrap();
        let model_description = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
        let key = if model_description.contains("instantiationToken=") { "instantiationToken=\"" } else { "guid=\"" };
        let guid = model_description.split(key).nth(1).and_then(|s| s.split('"').next()).unwrap().to_owned();
        let lib_path = dir.path().join(library);
        let lib = unsafe { libloading::Library::new(&lib_path) }.unwrap();
        Self { dir, lib, guid, model_description }
    }

    /// A symbol of the library; panics if it is missing.
    pub fn sym<T: Copy>(&self, name: &str) -> T {
        *unsafe { self.lib.get::<T>(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    pub fn resource_uri(&self) -> CString {
        CString::new(format!("file://{}/resources", self.dir.path().display())).unwrap()
    }
}

/// The modelDescription.xml packaged in `dist/<fmu>.fmu`.
pub fn packaged_model_description(fmu: &str) -> String {
    use std::collections::HashMap;
    use std::sync::OnceLock;
    static CACHE: OnceLock<Mutex<HashMap<String, String>>> = OnceLock::new();
    let mut cache = CACHE.get_or_init(Default::default).lock().unwrap();
    cache
        .entry(fmu.to_owned())
        .or_insert_with(|| {
            let file = std::fs::File::open(fmu_path(fmu)).unwrap();
            let mut archive = zip::ZipArchive::new(file).unwrap();
            std::io::read_to_string(archive.by_name("modelDescription.xml").unwrap()).unwrap()
        })
        .clone()
}

/// The value reference of the variable `name` of `dist/<fmu>.fmu`, from its packaged
/// modelDescription.xml: tests name variables, never retype their numbers.
pub fn vr(fmu: &str, name: &str) -> u32 {
    let md = packaged_model_description(fmu);
    let key = format!("<ScalarVariable name=\"{name}\" valueReference=\"");
    let rest = md.split(&key).nth(1).unwrap_or_else(|| panic!("{fmu}.fmu has no variable '{name}'"));
    rest.split('"').next().unwrap().parse().unwrap()
}

/// Statics holding value references looked up by name ([`vr`]):
/// `value_references!("Pendubot" { TAU = "tau", OUTPUTS = ["q1", "dq1"] })`.
#[macro_export]
macro_rules! value_references {
    ($fmu:literal { $($id:ident = $name:tt),* $(,)? }) => {
        $($crate::value_references!(@one $fmu, $id, $name);)*
    };
    (@one $fmu:literal, $id:ident, [$($name:literal),*]) => {
        static $id: std::sync::LazyLock<Vec<u32>> = std::sync::LazyLock::new(|| vec![$($crate::vr($fmu, $name)),*]);
    };
    (@one $fmu:literal, $id:ident, $name:literal) => {
        static $id: std::sync::LazyLock<u32> = std::sync::LazyLock::new(|| $crate::vr($fmu, $name));
    };
}

/// The C function types of FMI 2.0 Co-Simulation, for calling an FMU's exports directly.
pub mod abi {
    use std::ffi::{c_char, c_int, c_void};

    pub use fmi_layer::fmi2::types::{Fmi2CallbackFunctions, Fmi2Status};

    pub type Component = *mut c_void;
    pub type Instantiate = unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> Component;
    pub type Free = unsafe extern "C" fn(Component);
    pub type Simple = unsafe extern "C" fn(Component) -> Fmi2Status;
    pub type Setup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Fmi2Status;
    pub type GetReal = unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> Fmi2Status;
    pub type SetReal = unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> Fmi2Status;
    pub type GetInt = unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> Fmi2Status;
    pub type SetInt = unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> Fmi2Status;
    pub type GetString = unsafe extern "C" fn(Component, *const u32, usize, *mut *const c_char) -> Fmi2Status;
    pub type SetString = unsafe extern "C" fn(Component, *const u32, usize, *const *const c_char) -> Fmi2Status;
    pub type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> Fmi2Status;
    pub type DebugLogging = unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Fmi2Status;
    pub type GetState = unsafe extern "C" fn(Component, *mut *mut c_void) -> Fmi2Status;
    pub type SetState = unsafe extern "C" fn(Component, *mut c_void) -> Fmi2Status;
    pub type StateSize = unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> Fmi2Status;
    pub type Serialize = unsafe extern "C" fn(Component, *mut c_void, *mut c_char, usize) -> Fmi2Status;
    pub type Deserialize = unsafe extern "C" fn(Component, *const c_char, usize, *mut *mut c_void) -> Fmi2Status;
    pub type StatusOf<T> = unsafe extern "C" fn(Component, c_int, *mut T) -> Fmi2Status;
}

/// The departures from the standards' call-state tables of `dist/<fmu>.fmu`: the layer's, and
/// a controller's own (its outputs are its learner's, so it takes no start values for them), for
/// ADHDPController and every controller packaged from it.
pub fn deviations(fmu: &str) -> Vec<fmi_conformance::Deviation> {
    use fmi_conformance::{Deviation, State, Verdict, description::Causality, description::Initial};
    let mut all = fmi_conformance::layer_deviations();
    if fmu.contains("Controller") {
        all.push(Deviation {
            standard: None,
            interface: None,
            states: &[State::Instantiated, State::InitializationMode],
            functions: &[
                "fmi2SetReal",
                "fmi2SetInteger",
                "fmi2SetBoolean",
                "fmi3SetFloat64",
                "fmi3SetInt32",
                "fmi3SetBoolean",
            ],
            applies: |d, v| v.is_some_and(|v| v.causality == Causality::Output && d.initial(v) == Some(Initial::Exact)),
            verdict: Verdict::Refused,
            why: "the controller's outputs are its learner's: it takes no start values for them (they hold their \
                  declared start values until the first evaluation)",
        });
    }
    all
}

/// The call-state conformance check of a packaged FMU through its library; `misbehaviour` makes
/// its steps fail where the model can be made to.
pub fn conformance(raw: &RawFmu, misbehaviour: Option<fmi_conformance::Misbehaviour>) -> fmi_conformance::Fmu<'_> {
    let description = fmi_conformance::Description::parse(&raw.model_description).unwrap();
    let fmi3 = description.standard == fmi_conformance::Standard::Fmi3;
    let resources = if fmi3 {
        CString::new(format!("{}/resources/", raw.dir.path().display())).unwrap()
    } else {
        raw.resource_uri()
    };
    let deviations = deviations(&description.model_identifier);
    fmi_conformance::Fmu {
        description,
        resolve: Box::new(move |name: &str| unsafe { raw.lib.get::<*const c_void>(name.as_bytes()) }.ok().map(|s| *s)),
        resources: Some(resources),
        misbehaviour,
        deviations,
    }
}
