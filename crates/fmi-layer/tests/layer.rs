//! The layer's behaviour on a small test model, through the generic entry functions (no cdylib):
//! panics, step failures, status folding, tunable and string variables, state blobs.

use std::ffi::{CString, c_char};
use std::ptr::null_mut;

use fmi_layer::boundary as b;
use fmi_layer::fmi2::entry as e;
use fmi_layer::fmi2::types::{Fmi2CallbackFunctions, Fmi2Component, Fmi2Status};
use fmi_layer::model::Unit;
use fmi_layer::state::{self, BlobError, Phase, Snapshot};
use fmi_layer::{Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

/// x' = k: integrates a gain; misbehaves on demand through `mode`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Ramp {
    x: f64,
    k: f64,
    mode: i32,
    label: String,
    shape: i32,
}

const X: u32 = 0;
const K: u32 = 1;
const MODE: u32 = 2;
const LABEL: u32 = 3;
const SHAPE: u32 = 4;
const PANIC: i32 = 1;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const WARN: i32 = 4;

impl Model for Ramp {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Ramp".into(),
            description: "test model".into(),
            version: "1",
            author: "tests",
            license: "MIT",
            units: vec![],
            log_categories: vec![("logRamp", "ramp details")],
            default_experiment: fmi_layer::DefaultExperiment { step_size: 0.1, stop_time: None },
        }
    }
    fn variables() -> Vec<Variable<Self>> {
        vec![
            Variable::real_output("x", X, Variability::Continuous, "integral of k")
                .initially_from(&[])
                .depends_on_inputs(&[])
                .read(|s: &Ramp| s.x),
            Variable::real_parameter("k", K, 1.0, "gain").tunable().bind(|s: &Ramp| s.k, |s, v| s.k = v),
            Variable::integer_parameter("mode", MODE, 0, "misbehaviour")
                .tunable()
                .bind(|s: &Ramp| s.mode, |s, v| s.mode = v),
            Variable::string_parameter("label", LABEL, "none", "a label")
                .bind(|s: &Ramp| s.label.clone(), |s, v| s.label = v),
            Variable::enumeration_parameter(
                "ramp_shape",
                SHAPE,
                0,
                &[("linear", "x grows as k t"), ("held", "x stays")],
                "a choice",
            )
            .bind(|s: &Ramp| s.shape, |s, v| s.shape = v),
        ]
    }
    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Self { x: 0.0, k: 1.0, mode: 0, label: "none".into(), shape: 0 })
    }
    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        match self.mode {
            PANIC => panic!("deliberate panic in do_step"),
            DISCARD => return Err(StepError::Discard("too long".into())),
            ERROR => return Err(StepError::Error("broken".into())),
            WARN => log.warning("careful"),
            _ => {}
        }
        self.x += self.k * h;
        Ok(())
    }
}

fn callbacks() -> Box<Fmi2CallbackFunctions> {
    Box::new(Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    })
}

/// A Ramp Co-Simulation instance in Instantiated.
fn instantiated(cb: &Fmi2CallbackFunctions) -> Fmi2Component {
    let guid = CString::new(fmi_layer::description::guid::<Ramp>()).unwrap();
    let expected = fmi_layer::description::token::<Ramp>;
    let c = unsafe { e::instantiate::<Ramp>(expected, c"ramp".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), cb, 0, 0) };
    assert!(!c.is_null());
    c
}

fn start(cb: &Fmi2CallbackFunctions) -> Fmi2Component {
    let c = instantiated(cb);
    unsafe {
        assert_eq!(b::enter_initialization_mode::<Ramp>(c, "fmi2EnterInitializationMode"), Fmi2Status::Ok);
        assert_eq!(b::exit_initialization_mode::<Ramp>(c, "fmi2ExitInitializationMode"), Fmi2Status::Ok);
        c
    }
}

/// One value of `vr` through the layer's body of every get and set, as FMI 2.0's exports call it.
///
/// # Safety
/// `c` is an instance of `Ramp` and the transfer's pointer is valid for one value.
unsafe fn one(c: Fmi2Component, function: &'static str, vr: &u32, transfer: impl b::Transfer<Ramp>) -> Fmi2Status {
    unsafe { b::values::<Ramp>(c, function, e::ARRAYS, vr, 1, transfer, e::unguarded) }
}

fn x(c: Fmi2Component) -> Result<f64, Fmi2Status> {
    let mut v = f64::NAN;
    match unsafe { one(c, "fmi2GetReal", &X, b::Get(&mut v, b::read_real)) } {
        Fmi2Status::Ok => Ok(v),
        s => Err(s),
    }
}

fn set_mode(c: Fmi2Component, mode: i32) -> Fmi2Status {
    unsafe { one(c, "fmi2SetInteger", &MODE, b::Set(&mode, b::write_integer)) }
}

#[test]
fn a_panic_becomes_fatal_and_the_instance_can_still_be_freed() {
    let cb = callbacks();
    let c = start(&cb);
    assert_eq!(set_mode(c, PANIC), Fmi2Status::Ok);
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) }, Fmi2Status::Fatal);
    assert_eq!(x(c), Err(Fmi2Status::Error), "a fatal instance refuses further calls");
    unsafe { b::free_instance::<Ramp>(c) };
}

#[test]
fn a_discarded_step_leaves_step_failed_and_allows_terminate() {
    let cb = callbacks();
    let c = start(&cb);
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) }, Fmi2Status::Ok);
    assert_eq!(set_mode(c, DISCARD), Fmi2Status::Ok);
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.1, 0.1) }, Fmi2Status::Discard);
    assert!((x(c).unwrap() - 0.1).abs() < 1e-15, "the model is unchanged");
    let mut status = -1;
    assert_eq!(unsafe { e::get_status::<Ramp>(c, "fmi2GetStatus", 0, &mut status) }, Fmi2Status::Ok);
    assert_eq!(status, Fmi2Status::Discard as i32);
    let mut t = 0.0;
    assert_eq!(unsafe { e::get_real_status::<Ramp>(c, "fmi2GetRealStatus", 2, &mut t) }, Fmi2Status::Ok);
    assert!((t - 0.1).abs() < 1e-15, "last successful time");
    assert_eq!(
        unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.1, 0.1) },
        Fmi2Status::Error,
        "no stepping in Step Failed"
    );
    assert_eq!(set_mode(c, 0), Fmi2Status::Error, "no setting in Step Failed");
    assert_eq!(unsafe { b::terminate::<Ramp>(c, "fmi2Terminate") }, Fmi2Status::Ok);
    unsafe { b::free_instance::<Ramp>(c) };
}

#[test]
fn an_error_step_is_recovered_from_a_saved_state() {
    let cb = callbacks();
    let c = start(&cb);
    let mut saved = null_mut();
    assert_eq!(unsafe { b::get_fmu_state::<Ramp>(c, "fmi2GetFMUstate", &mut saved) }, Fmi2Status::Ok);
    assert_eq!(set_mode(c, ERROR), Fmi2Status::Ok);
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) }, Fmi2Status::Error);
    assert_eq!(x(c), Ok(0.0), "outputs stay readable in the Error state");
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) }, Fmi2Status::Error);
    assert_eq!(unsafe { b::set_fmu_state::<Ramp>(c, "fmi2SetFMUstate", saved) }, Fmi2Status::Ok);
    assert_eq!(
        unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) },
        Fmi2Status::Ok,
        "mode 0 again, stepping again"
    );
    unsafe { b::free_instance::<Ramp>(c) }; // frees the saved state too
}

#[test]
fn warnings_fold_into_the_return_status() {
    let cb = callbacks();
    let c = start(&cb);
    assert_eq!(set_mode(c, WARN), Fmi2Status::Ok);
    assert_eq!(unsafe { b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.1) }, Fmi2Status::Warning);
    assert!((x(c).unwrap() - 0.1).abs() < 1e-15, "a warning still completes the step");
    unsafe { b::free_instance::<Ramp>(c) };
}

#[test]
fn tunable_and_string_variables() {
    let cb = callbacks();
    unsafe {
        let c = instantiated(&cb);
        let label = CString::new("étiquette").unwrap();
        assert_eq!(one(c, "fmi2SetString", &LABEL, b::Set(&label.as_ptr(), b::write_string)), Fmi2Status::Ok);
        let bad = [0xc3u8, 0x28, 0].as_ptr() as *const c_char;
        assert_eq!(one(c, "fmi2SetString", &LABEL, b::Set(&bad, b::write_string)), Fmi2Status::Error);
        assert_eq!(b::enter_initialization_mode::<Ramp>(c, "fmi2EnterInitializationMode"), Fmi2Status::Ok);
        assert_eq!(b::exit_initialization_mode::<Ramp>(c, "fmi2ExitInitializationMode"), Fmi2Status::Ok);
        let mut out: *const c_char = std::ptr::null();
        assert_eq!(one(c, "fmi2GetString", &LABEL, b::Get(&mut out, b::read_string)), Fmi2Status::Ok);
        assert_eq!(std::ffi::CStr::from_ptr(out).to_str().unwrap(), "étiquette");
        assert_eq!(
            one(c, "fmi2SetString", &LABEL, b::Set(&label.as_ptr(), b::write_string)),
            Fmi2Status::Error,
            "fixed after init"
        );
        assert_eq!(one(c, "fmi2SetReal", &K, b::Set(&2.0, b::write_real)), Fmi2Status::Ok, "tunable after init");
        assert_eq!(b::do_step::<Ramp>(c, "fmi2DoStep", 0.0, 0.5), Fmi2Status::Ok);
        assert_eq!(x(c), Ok(1.0));
        b::free_instance::<Ramp>(c);
    }
}

#[test]
fn blobs_round_trip_and_every_corruption_is_named() {
    let guid = fmi_layer::description::guid::<Ramp>();
    let snapshot = Snapshot {
        phase: Phase::StepComplete,
        time: 1.5,
        experiment: Experiment { start_time: 0.0, stop_time: Some(3.0), tolerance: None },
        model: Ramp { x: 0.1 + 0.2, k: -3.0e-300, mode: 7, label: "ü".into(), shape: 1 },
    };
    let blob = state::serialize(&snapshot, &guid);
    let back: Snapshot<Ramp> = state::deserialize(&blob, &guid).unwrap();
    assert_eq!(back.model, snapshot.model);
    assert_eq!((back.time.to_bits(), back.phase), (snapshot.time.to_bits(), snapshot.phase));
    assert_eq!(state::deserialize::<Ramp>(&blob[..5], &guid).unwrap_err(), BlobError::TooShort(5));
    assert!(matches!(state::deserialize::<Ramp>(&blob, "{other}"), Err(BlobError::ForeignGuid { .. })));
    for i in 0..blob.len() {
        let mut bad = blob.clone();
        bad[i] ^= 0x01;
        assert!(state::deserialize::<Ramp>(&bad, &guid).is_err(), "a flipped bit at byte {i} went unnoticed");
    }
    for n in 0..blob.len() {
        assert!(state::deserialize::<Ramp>(&blob[..n], &guid).is_err(), "truncated to {n} bytes");
    }
}

#[test]
fn an_enumeration_is_declared_once_and_takes_only_its_items() {
    let xml = fmi_layer::description::model_description::<Ramp>().unwrap();
    let declared = r#"<SimpleType name="RampShape">
      <Enumeration>
        <Item name="linear" value="0" description="x grows as k t"/>
        <Item name="held" value="1" description="x stays"/>
      </Enumeration>
    </SimpleType>"#;
    assert!(xml.contains(declared), "{xml}");
    assert!(xml.contains(r#"<Enumeration declaredType="RampShape" start="0"/>"#));
    assert!(xml.find("<TypeDefinitions>").unwrap() < xml.find("<LogCategories>").unwrap(), "schema order");
    let cb = callbacks();
    unsafe {
        let c = instantiated(&cb);
        assert_eq!(b::enter_initialization_mode::<Ramp>(c, "fmi2EnterInitializationMode"), Fmi2Status::Ok);
        assert_eq!(one(c, "fmi2SetInteger", &SHAPE, b::Set(&1, b::write_integer)), Fmi2Status::Ok);
        for bad in [2, -1, i32::MAX] {
            assert_eq!(one(c, "fmi2SetInteger", &SHAPE, b::Set(&bad, b::write_integer)), Fmi2Status::Error, "{bad}");
        }
        assert_eq!(b::exit_initialization_mode::<Ramp>(c, "fmi2ExitInitializationMode"), Fmi2Status::Ok);
        let mut v = -1;
        assert_eq!(one(c, "fmi2GetInteger", &SHAPE, b::Get(&mut v, b::read_integer)), Fmi2Status::Ok);
        assert_eq!(v, 1, "a refused value changes nothing");
        b::free_instance::<Ramp>(c);
    }
    unsafe {
        let c = start(&cb);
        let mut out = [f64::NAN];
        let partials = b::Partials {
            unknowns: &X,
            n_unknowns: 1,
            knowns: &K,
            n_knowns: 1,
            seed: [1.0].as_ptr(),
            n_seed: 1,
            out: out.as_mut_ptr(),
            n_out: 1,
        };
        let status =
            b::get_partial_derivatives::<Ramp>(c, "fmi2GetDirectionalDerivative", b::Product::Directional, partials);
        assert_eq!(status, Fmi2Status::Error, "a model without the hook refuses");
        assert!(out[0].is_nan());
        b::free_instance::<Ramp>(c);
    }
    let info = Ramp::info();
    let with = |ty| {
        let mut vars = Ramp::variables();
        vars[4].ty = ty;
        fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err()
    };
    let item = |name: &str| fmi_layer::EnumItem { name: name.into(), description: String::new() };
    let enumeration = |items, start| fmi_layer::VarType::Enumeration { type_name: "RampShape".into(), items, start };
    assert!(with(enumeration(vec![], Some(0))).contains("at least one item"));
    assert!(with(enumeration(vec![item("a"), item("a")], Some(0))).contains("item 'a' appears twice"));
    assert!(with(enumeration(vec![item("a")], Some(1))).contains("start 1 is not an item's value"));
    let mut vars = Ramp::variables();
    let mut twin = vars[4].clone();
    (twin.name, twin.vr) = ("twin".into(), 9);
    vars.push(twin);
    assert!(fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err().contains("RampShape is declared twice"));
}

#[test]
fn model_description_lists_model_categories_and_checks_the_table() {
    let xml = fmi_layer::description::model_description::<Ramp>().unwrap();
    assert!(xml.contains(r#"<Category name="logRamp" description="ramp details"/>"#));
    assert!(xml.contains(r#"<String start="none"/>"#));
    assert!(xml.contains(r#"guid="{"#));
    let info = Ramp::info();
    let mut vars = Ramp::variables();
    vars[1].vr = X;
    assert!(fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err().contains("used twice"));
    let mut vars = Ramp::variables();
    vars[0] = vars[0].clone().unit(Some("furlong"));
    assert!(fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err().contains("furlong"));
    // Every variable is bound, every settable one has a setter, and outputs have none.
    let mut vars = Ramp::variables();
    vars[1] = vars[1].clone().read(|s: &Ramp| s.k);
    assert!(
        fmi_layer::xml::check_variable_table(&info, &vars)
            .unwrap_err()
            .contains("'k' can be set by the host but has no setter")
    );
    let mut vars = Ramp::variables();
    vars[0].access = fmi_layer::model::Access::None;
    assert!(fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err().contains("'x' is not bound"));
    let mut vars = Ramp::variables();
    vars[2] = vars[2].clone().bind(|s: &Ramp| s.k, |s, v| s.k = v);
    assert!(fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err().contains("bound to Real accessors"));
}

#[test]
fn the_table_check_refuses_undeclared_display_units_and_setters_the_host_cannot_reach() {
    let mut info = Ramp::info();
    info.units = vec![fmi_layer::model::Unit { display_units: vec![("deg", 57.29, 0.0)], ..Unit::new("rad", RAD) }];
    let with_display = |display: &'static str| {
        let mut vars = Ramp::variables();
        vars[0].ty =
            VarType::Real { unit: Some("rad".into()), display_unit: Some(display), min: None, max: None, start: None };
        fmi_layer::xml::check_variable_table(&info, &vars)
    };
    with_display("deg").unwrap();
    assert!(with_display("grad").unwrap_err().contains("display unit 'grad' is not defined for unit 'rad'"));
    // A calculated output the host never sets must not bind a setter.
    let mut vars = Ramp::variables();
    vars[0] = vars[0].clone().bind(|s: &Ramp| s.x, |s, v| s.x = v);
    assert!(
        fmi_layer::xml::check_variable_table(&Ramp::info(), &vars)
            .unwrap_err()
            .contains("'x' cannot be set by the host but has a setter")
    );
}

const RAD: [i32; 8] = [0, 0, 0, 0, 0, 0, 0, 1];

/// The checks behind every FMU crate's model-description test: a current file passes, a stale one
/// fails and names the command that regenerates it (the file is left alone unless the update
/// switch is set, and then the check fails all the same).
#[cfg(feature = "testing")]
#[test]
fn a_stale_model_description_or_variable_page_fails_its_check() {
    use fmi_layer::testing::{TABLE_BEGIN, TABLE_END, check_model, check_variable_page, variable_table};
    let dir = std::env::temp_dir().join(format!("fmi-layer-testing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xml = dir.join("Ramp.xml");
    std::fs::write(&xml, fmi_layer::description::model_description::<Ramp>().unwrap()).unwrap();
    check_model::<Ramp>(&xml).unwrap();
    std::fs::write(&xml, "<fmiModelDescription/>").unwrap();
    assert!(check_model::<Ramp>(&xml).unwrap_err().contains("Ramp.xml"));
    let page = dir.join("ramp.md");
    let current = format!("# Ramp\n\n{TABLE_BEGIN}\n{}{TABLE_END}\n", variable_table::<Ramp>());
    std::fs::write(&page, &current).unwrap();
    check_variable_page::<Ramp>(&page).unwrap();
    std::fs::write(&page, current.replace("integral of k", "integral of k, stale")).unwrap();
    assert!(check_variable_page::<Ramp>(&page).unwrap_err().contains("ramp.md"));
    std::fs::write(&page, "# Ramp\n").unwrap();
    assert!(check_variable_page::<Ramp>(&page).unwrap_err().contains("has no generated variable table"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Units, display units and an event indicator: what the XML writers and the table check say of them.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct Gauge {
    angle: f64,
    temperature: f64,
    u: f64,
}

impl Model for Gauge {
    fn info() -> ModelInfo {
        let kelvin = Unit { display_units: vec![("degC", 1.0, -273.15)], ..Unit::new("K", [0, 0, 0, 0, 1, 0, 0, 0]) };
        ModelInfo {
            model_identifier: "Gauge".into(),
            units: vec![
                Unit { display_units: vec![("deg", 180.0 / std::f64::consts::PI, 0.0)], ..Unit::new("rad", RAD) },
                kelvin,
                Unit::new("m", [0, 1, 0, 0, 0, 0, 0, 0]),
            ],
            ..Ramp::info()
        }
    }
    fn variables() -> Vec<Variable<Self>> {
        vec![
            Variable::real_parameter("angle", 0, 0.0, "an angle shown in degrees")
                .unit(Some("rad"))
                .display_unit("deg")
                .bind(|s: &Gauge| s.angle, |s, v| s.angle = v),
            Variable::real_parameter("angle_raw", 1, 0.0, "an angle in radians")
                .unit(Some("rad"))
                .bind(|s: &Gauge| s.angle, |s, v| s.angle = v),
            Variable::real_parameter("other_angle", 2, 0.0, "another angle shown in degrees")
                .unit(Some("rad"))
                .display_unit("deg")
                .bind(|s: &Gauge| s.angle, |s, v| s.angle = v),
            Variable::real_parameter("temperature", 3, 300.0, "shown in degrees Celsius")
                .unit(Some("K"))
                .display_unit("degC")
                .bind(|s: &Gauge| s.temperature, |s, v| s.temperature = v),
            Variable::real_input("u", 4, 0.0, "an input").bind(|s: &Gauge| s.u, |s, v| s.u = v),
            Variable::event_indicator("crossing", 5, "changes sign where u does")
                .depends_on_inputs(&["u"])
                .read(|s: &Gauge| s.u),
        ]
    }
    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Self::default())
    }
    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &Log) -> Result<(), StepError> {
        Ok(())
    }
}

#[test]
fn units_and_their_display_units_are_declared_once_each_as_the_standards_write_them() {
    let count = |xml: &str, what: &str| xml.matches(what).count();
    for xml in [
        fmi_layer::description::model_description::<Gauge>().unwrap(),
        fmi_layer::description::model_description_fmi3::<Gauge>().unwrap(),
    ] {
        // The units some variable uses, each once; the unused one not at all.
        assert_eq!(count(&xml, "<UnitDefinitions>"), 1, "{xml}");
        assert_eq!(count(&xml, r#"<Unit name="rad">"#), 1, "{xml}");
        assert_eq!(count(&xml, r#"<Unit name="K">"#), 1, "{xml}");
        assert_eq!(count(&xml, r#"<Unit name="m""#), 0, "{xml}");
        // An offset is written where it is not zero, only there.
        assert_eq!(count(&xml, "offset="), 1, "{xml}");
        assert!(xml.contains(r#"offset="-273.15""#), "{xml}");
    }
    // FMI 3.0 declares one Float64Type per unit and display unit: three here (rad as deg, rad, K as degC).
    let fmi3 = fmi_layer::description::model_description_fmi3::<Gauge>().unwrap();
    assert_eq!(count(&fmi3, "<Float64Type "), 3, "{fmi3}");
}

#[test]
fn an_event_indicator_may_depend_on_an_input_and_not_on_a_parameter() {
    let info = Gauge::info();
    fmi_layer::xml::check_variable_table(&info, &Gauge::variables()).unwrap();
    let mut vars = Gauge::variables();
    vars[5] = vars[5].clone().depends_on_inputs(&["angle"]);
    assert!(
        fmi_layer::xml::check_variable_table(&info, &vars)
            .unwrap_err()
            .contains("'crossing' depends on 'angle', which is neither a state nor an input")
    );
}

/// The variable page shows each Real's unit, with its display unit where it has one.
#[cfg(feature = "testing")]
#[test]
fn the_variable_page_shows_units_and_display_units() {
    let table = fmi_layer::testing::variable_table::<Gauge>();
    assert!(table.contains("| `angle` | 0 | parameter | fixed | Real | rad (shown in deg) |"), "{table}");
    assert!(table.contains("| `angle_raw` | 1 | parameter | fixed | Real | rad |"), "{table}");
}

/// The FMI 3.0 model description is checked as the FMI 2.0 one is.
#[cfg(feature = "testing")]
#[test]
fn a_stale_fmi3_model_description_fails_its_check() {
    use fmi_layer::testing::check_model_fmi3;
    let dir = std::env::temp_dir().join(format!("fmi-layer-testing-fmi3-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xml = dir.join("Ramp.xml");
    std::fs::write(&xml, fmi_layer::description::model_description_fmi3::<Ramp>().unwrap()).unwrap();
    check_model_fmi3::<Ramp>(&xml).unwrap();
    std::fs::write(&xml, fmi_layer::description::model_description::<Ramp>().unwrap()).unwrap();
    assert!(check_model_fmi3::<Ramp>(&xml).unwrap_err().contains("is stale"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn each_fixed_capability_is_declared_as_its_data_says_in_both_standards() {
    use fmi_layer::capabilities as c;
    let fmi2 = fmi_layer::description::model_description::<Ramp>().unwrap();
    let fmi3 = fmi_layer::description::model_description_fmi3::<Ramp>().unwrap();
    let flags = [
        c::NEEDS_EXECUTION_TOOL,
        c::ONLY_ONCE_PER_PROCESS,
        c::GET_AND_SET_STATE,
        c::SERIALIZE_STATE,
        c::NO_MEMORY_MANAGEMENT,
        c::VARIABLE_STEP,
        c::INTERPOLATE_INPUTS,
        c::RUN_ASYNCHRONOUSLY,
        c::INTERMEDIATE_UPDATE,
        c::EARLY_RETURN,
        c::HAS_EVENT_MODE,
    ];
    let order = c::MAX_OUTPUT_DERIVATIVE_ORDER;
    let mut declared = 0;
    for (xml, name, value) in flags
        .iter()
        .flat_map(|a| [(&fmi2, a.fmi2, a.value.to_string()), (&fmi3, a.fmi3, a.value.to_string())])
        .chain([(&fmi2, order.fmi2, order.value.to_string()), (&fmi3, order.fmi3, order.value.to_string())])
    {
        if let Some(name) = name {
            assert!(xml.contains(&format!(" {name}=\"{value}\"")), "{name}=\"{value}\" not declared");
            declared += 1;
        }
    }
    assert_eq!(declared, 18, "every attribute of the data is checked in each standard that has it");
    assert_eq!(
        c::INTERPOLATE_INPUTS.refusal(&fmi_layer::fmi2::entry::DIALECT),
        "canInterpolateInputs is false; inputs are held constant over a step"
    );
    assert_eq!(
        c::DIRECTIONAL_DERIVATIVES.refusal(&fmi_layer::fmi3::entry::DIALECT),
        "providesDirectionalDerivatives is false; the model has no Jacobian"
    );
}

/// XML 1.0's `Char` production (§2.2), written out from the standard.
fn xml_char(c: u32) -> bool {
    matches!(c, 0x9 | 0xA | 0xD | 0x20..=0xD7FF | 0xE000..=0xFFFD | 0x10000..=0x10FFFF)
}

#[test]
fn texts_outside_xml_and_the_name_time_are_refused_before_any_description_is_written() {
    // Refused: what XML 1.0 cannot hold, and the control characters it holds but an attribute does
    // not keep (tab, line feed, carriage return become spaces) or that no reader wants (DEL, C1).
    for c in (0..0x11_0000u32).filter(|c| !(0xD800..0xE000).contains(c)) {
        let text = format!("a{}b", char::from_u32(c).unwrap());
        let control = c < 0x20 || (0x7F..=0x9F).contains(&c);
        assert_eq!(fmi_layer::xml::text_problem(&text).is_some(), !xml_char(c) || control, "U+{c:04X}");
    }
    let problem = fmi_layer::xml::text_problem("ok\u{0}").unwrap();
    assert!(problem.starts_with("holds U+0000 at character 3"), "{problem}");
    let info = Ramp::info();
    let mut vars = Ramp::variables();
    vars[1].description = "gain\u{FFFE}".into();
    let e = fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err();
    assert!(e.starts_with("'k': its description \"gain\\u{fffe}\" holds U+FFFE at character 5"), "{e}");
    let mut vars = Ramp::variables();
    vars[1].name = fmi_layer::TIME_NAME.into();
    let e = fmi_layer::xml::check_variable_table(&info, &vars).unwrap_err();
    assert!(e.contains("'time' is FMI 3.0's independent variable"), "{e}");
    assert!(
        fmi_layer::description::model_description_fmi3_of(&fmi_layer::Declaration {
            info: info.clone(),
            variables: vars,
            source: None
        })
        .is_err()
    );
    let mut bad = info.clone();
    bad.description = "line one\nline two".into();
    let e = fmi_layer::xml::check_variable_table(&bad, &Ramp::variables()).unwrap_err();
    assert!(e.starts_with("the model's description") && e.contains("U+000A"), "{e}");
}
