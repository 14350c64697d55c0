//! A model that declares its own variable table from a file in its resources/ (as a packaged
//! controller does), through the exported FMI 3.0 functions: the GUID of that declaration is the
//! one accepted, the build's is refused, the variables are the file's, an edit of the file that
//! the table does not show changes the GUID, a missing file is named, and a state blob of another
//! declaration is refused even under the instance's GUID.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::Path;
use std::ptr::null;
use std::sync::Mutex;

use fmi_layer::description::{guid, guid_of, model_description_fmi3_of, model_description_of, token};
use fmi_layer::state::{self, Phase, Snapshot};
use fmi_layer::{Declaration, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, Variable};
use serde::{Deserialize, Serialize};

/// One Real parameter per line of `resources/gains.txt` (lines after a `#` are notes the table
/// does not show, but the declaration's source holds); without the file, one named `k`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Gains {
    names: Vec<String>,
    values: Vec<f64>,
    source: Option<String>,
    resources: Option<std::path::PathBuf>,
}

const FILE: &str = "gains.txt";

fn table(names: &[String]) -> Vec<Variable<Gains>> {
    let parameter = |(i, name): (usize, &String)| {
        Variable::real_parameter(name.clone(), i as u32, 1.0 + i as f64, format!("gain {i}"))
            .bind(move |s: &Gains| s.values[i], move |s, v| s.values[i] = v)
    };
    names.iter().enumerate().map(parameter).collect()
}

fn info(model_identifier: &str) -> ModelInfo {
    ModelInfo {
        model_identifier: model_identifier.to_owned().into(),
        description: "gains named by a file".into(),
        version: "1",
        author: "tests",
        license: "MIT",
        units: vec![],
        log_categories: vec![],
        default_experiment: fmi_layer::DefaultExperiment { step_size: 0.1, stop_time: None },
    }
}

impl Model for Gains {
    fn info() -> ModelInfo {
        info("Gains")
    }
    fn variables() -> Vec<Variable<Self>> {
        table(&["k".into()])
    }
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let source = match ctx.resource_dir.as_ref().map(|d| d.join(FILE)).filter(|p| p.exists()) {
            Some(path) => Some(std::fs::read_to_string(&path).map_err(|e| e.to_string())?),
            None => None,
        };
        let names = source.as_deref().map_or(vec!["k".into()], names_of);
        let values = (0..names.len()).map(|i| 1.0 + i as f64).collect();
        Ok(Self { names, values, source, resources: ctx.resource_dir.clone() })
    }
    fn declaration(&self) -> Result<Option<Declaration<Self>>, String> {
        Ok(self.source.as_deref().map(declared_by))
    }
    fn declaration_source(&self) -> Option<std::path::PathBuf> {
        self.resources.as_ref().map(|d| d.join(FILE))
    }
    fn same_declaration(&self, restored: &Self) -> bool {
        self.names == restored.names
    }
    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &Log) -> Result<(), StepError> {
        Ok(())
    }
}

fmi_layer::export_fmi3!(Gains);
use fmi3_exports as f3;

type Messages = Mutex<Vec<String>>;

unsafe extern "C" fn record(env: *mut c_void, _status: c_int, _category: *const c_char, message: *const c_char) {
    let messages = unsafe { &*(env as *const Messages) };
    messages.lock().unwrap().push(unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned());
}

fn instantiate(messages: &Messages, token: &str, resources: &Path) -> *mut c_void {
    let token = CString::new(token).unwrap();
    let resources = CString::new(resources.to_str().unwrap()).unwrap();
    let env = messages as *const Messages as *mut c_void;
    unsafe {
        f3::fmi3InstantiateCoSimulation(
            c"gains".as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            1,
            0,
            0,
            null(),
            0,
            env,
            Some(record),
            None,
        )
    }
}

fn resources(names: &[&str]) -> tempdir::Dir {
    let dir = tempdir::Dir::new();
    std::fs::write(dir.path().join(FILE), names.join("\n")).unwrap();
    dir
}

/// A temporary directory removed when dropped (no dependency for two lines).
mod tempdir {
    pub struct Dir(std::path::PathBuf);
    impl Dir {
        pub fn new() -> Self {
            static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
            let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let path = std::env::temp_dir().join(format!("fmi-layer-declared-{}-{n}", std::process::id()));
            std::fs::create_dir_all(&path).unwrap();
            Self(path)
        }
        pub fn path(&self) -> &std::path::Path {
            &self.0
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn names_of(source: &str) -> Vec<String> {
    source.lines().take_while(|l| !l.starts_with('#')).map(str::to_owned).collect()
}

fn declared_by(source: &str) -> Declaration<Gains> {
    Declaration { info: info("GainsPackaged"), variables: table(&names_of(source)), source: Some(source.to_owned()) }
}

fn declared(names: &[&str]) -> Declaration<Gains> {
    declared_by(&names.join("\n"))
}

#[test]
fn the_declaration_in_the_resources_is_the_model_description_the_host_must_hold() {
    let dir = resources(&["alpha", "beta"]);
    let d = declared(&["alpha", "beta"]);
    let own = guid_of(&d);
    assert_eq!(own, token(Some(&d)));
    assert_ne!(own, guid::<Gains>(), "another table, another GUID");
    let xml = model_description_of(&d).unwrap();
    assert!(
        xml.contains(&format!("guid=\"{own}\"")) && xml.contains("name=\"alpha\"") && xml.contains("name=\"beta\"")
    );
    let xml3 = model_description_fmi3_of(&d).unwrap();
    assert!(
        xml3.contains(&format!("instantiationToken=\"{own}\"")) && xml3.contains("modelIdentifier=\"GainsPackaged\"")
    );

    let messages = Messages::default();
    let refused = instantiate(&messages, &guid::<Gains>(), dir.path());
    assert!(refused.is_null(), "the build's GUID names another table than the resources declare");
    let said = messages.lock().unwrap().join("\n");
    assert!(said.contains(&own) && said.contains("edited after packaging"), "{said}");

    let c = instantiate(&messages, &own, dir.path());
    assert!(!c.is_null());
    let (mut v, vr) = ([0.0; 2], [0, 1]);
    assert_eq!(unsafe { f3::fmi3GetFloat64(c, vr.as_ptr(), 2, v.as_mut_ptr(), 2) } as i32, 0);
    assert_eq!(v, [1.0, 2.0], "the declared parameters at their start values");
    let unknown = 2;
    assert_ne!(unsafe { f3::fmi3GetFloat64(c, &unknown, 1, v.as_mut_ptr(), 1) } as i32, 0, "only the file's variables");
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn an_edit_of_the_source_the_table_does_not_show_changes_the_guid_and_is_refused() {
    let noted = declared_by("alpha\nbeta\n# measured on the bench");
    assert_eq!(model_description_of(&noted).unwrap().matches("ScalarVariable name=").count(), 2);
    let plain = declared(&["alpha", "beta"]);
    assert_ne!(guid_of(&noted), guid_of(&plain), "the same table from another source");
    let dir = resources(&["alpha", "beta", "# measured on the bench"]);
    let messages = Messages::default();
    assert!(instantiate(&messages, &guid_of(&plain), dir.path()).is_null());
    let said = messages.lock().unwrap().join("\n");
    assert!(said.contains("edited after packaging") && said.contains(FILE), "{said}");
    let c = instantiate(&messages, &guid_of(&noted), dir.path());
    assert!(!c.is_null());
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn a_packaged_guid_without_its_source_names_the_missing_file() {
    let own = guid_of(&declared(&["alpha", "beta"]));
    let dir = tempdir::Dir::new();
    let messages = Messages::default();
    assert!(instantiate(&messages, &own, dir.path()).is_null());
    let said = messages.lock().unwrap().join("\n");
    assert!(said.contains(&format!("{} is missing", dir.path().join(FILE).display())), "{said}");
}

#[test]
fn without_the_file_the_build_declares_the_table() {
    let dir = tempdir::Dir::new();
    let messages = Messages::default();
    let c = instantiate(&messages, &guid::<Gains>(), dir.path());
    assert!(!c.is_null());
    unsafe { f3::fmi3FreeInstance(c) };
}

#[test]
fn a_blob_of_another_declaration_is_refused_even_under_this_instances_guid() {
    let dir = resources(&["alpha", "beta"]);
    let own = token(Some(&declared(&["alpha", "beta"])));
    let messages = Messages::default();
    let c = instantiate(&messages, &own, dir.path());
    assert!(!c.is_null());
    let other = Gains {
        names: vec!["gamma".into(), "delta".into()],
        values: vec![1.0, 2.0],
        source: Some("gamma\ndelta".into()),
        resources: None,
    };
    let experiment = Experiment { start_time: 0.0, stop_time: None, tolerance: None };
    let snapshot = Snapshot { phase: Phase::Instantiated, time: 0.0, experiment, model: other };
    let blob = state::serialize(&snapshot, &own);
    let mut state = std::ptr::null_mut();
    let status = unsafe { f3::fmi3DeserializeFMUState(c, blob.as_ptr(), blob.len(), &mut state) };
    assert_eq!(status as i32, 3, "fmi3Error");
    let said = messages.lock().unwrap().join("\n");
    assert!(said.contains("another declaration"), "{said}");
    unsafe { f3::fmi3FreeInstance(c) };
}
