//! The driver: for each interface an FMU declares and each state its instances can reach, a fresh
//! instance is brought to that state through the C functions, one function is called with valid
//! arguments (a get or set once per variable of its type, and once naming none), and the answer is
//! compared with [`crate::rules::expected`]. A refused call must return Error and leave the
//! instance as it was: its serialized FMU state before and after the call must be equal.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{null, null_mut};

use crate::description::{Causality, Description, Type, Variable};
use crate::rules::{Deviation, Verdict, expected};
use crate::standard::{Interface, Standard, State, table};

/// Finds an exported function by name.
pub type Resolve<'a> = dyn Fn(&str) -> Option<*const c_void> + 'a;

/// How a model misbehaves on request, to reach Step Failed, Error and Fatal: the value to set
/// `variable` (a tunable parameter or an input, Real, Integer or Enumeration) to before the next
/// step (Co-Simulation) or discrete update (Model Exchange, panic only) for each, where the model
/// can be made to.
#[derive(Clone, Debug)]
pub struct Misbehaviour {
    pub variable: String,
    pub discard: Option<f64>,
    pub error: Option<f64>,
    pub panic: Option<f64>,
    /// The value that makes the model behave again.
    pub normal: f64,
}

impl Misbehaviour {
    fn value(&self, path: Path) -> Option<f64> {
        match path {
            Path::Discarded => self.discard,
            Path::Failed => self.error,
            Path::Fatal => self.panic,
            _ => None,
        }
    }
}

/// An FMU library and its model description.
pub struct Fmu<'a> {
    pub description: Description,
    pub resolve: Box<Resolve<'a>>,
    /// FMI 2.0: the resource URI; FMI 3.0: the resource path (with a trailing separator).
    pub resources: Option<CString>,
    pub misbehaviour: Option<Misbehaviour>,
    pub deviations: Vec<Deviation>,
}

/// What a check found.
#[derive(Debug, Default)]
pub struct Report {
    /// Calls checked, per (interface, state).
    pub checked: Vec<(Interface, State, usize)>,
    /// States of the tables no instance of this FMU can reach, and why.
    pub unreachable: Vec<(Interface, State, String)>,
    pub mismatches: Vec<String>,
}

impl Report {
    pub fn cells(&self) -> usize {
        self.checked.iter().map(|(_, _, n)| n).sum()
    }
}

const OK: c_int = 0;
const WARNING: c_int = 1;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

/// How a state is reached from a fresh instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Path {
    Instantiated,
    Initialization,
    /// After initialization: Step Complete (Step Mode) or Event Mode.
    Initialized,
    ContinuousTime,
    /// A step that returned Discard.
    Discarded,
    Terminated,
    /// A step that returned Error.
    Failed,
    Fatal,
}

impl Path {
    /// The state the path leads to in the standard's tables, or None where the interface has no
    /// such path.
    fn state(self, standard: Standard, interface: Interface) -> Option<State> {
        use Interface::*;
        use Standard::*;
        Some(match (self, standard, interface) {
            (Path::Instantiated, ..) => State::Instantiated,
            (Path::Initialization, ..) => State::InitializationMode,
            (Path::Initialized, _, CoSimulation) => State::StepComplete,
            (Path::Initialized, _, ModelExchange) => State::EventMode,
            (Path::ContinuousTime, _, ModelExchange) => State::ContinuousTimeMode,
            // FMI 3.0, section 2.2.3: after fmi3Discard "the FMU is in the same state as before".
            (Path::Discarded, Fmi2, CoSimulation) => State::StepFailed,
            (Path::Discarded, Fmi3, CoSimulation) => State::StepComplete,
            (Path::Terminated, ..) => State::Terminated,
            (Path::Failed, Fmi2, CoSimulation) => State::Error,
            // FMI 3.0, section 2.3.1: "If any function called in super state FMU State Settable
            // returns fmi3Error, the FMU enters state Terminated."
            (Path::Failed, Fmi3, CoSimulation) => State::Terminated,
            (Path::Fatal, ..) => State::Fatal,
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Path::Instantiated => "after instantiation",
            Path::Initialization => "after entering Initialization Mode",
            Path::Initialized => "after initialization",
            Path::ContinuousTime => "after entering Continuous-Time Mode",
            Path::Discarded => "after a discarded step",
            Path::Terminated => "after terminating",
            Path::Failed => "after a step that failed with Error",
            Path::Fatal => "after a Fatal status",
        }
    }
}

const PATHS: [Path; 8] = [
    Path::Instantiated,
    Path::Initialization,
    Path::Initialized,
    Path::ContinuousTime,
    Path::Discarded,
    Path::Terminated,
    Path::Failed,
    Path::Fatal,
];

/// One call of the check: a function and, for gets and sets, the variable it names.
#[derive(Clone, Copy)]
struct Call<'d> {
    function: &'static str,
    variable: Option<&'d Variable>,
    /// A partial-derivative call with no unknowns and no knowns.
    empty: bool,
}

/// What a call may pass: the number of event indicators, the call's variable (`vrs`, `n` of them)
/// with a valid value, the states now (one per state), and a pair of partials (unknown, known).
struct Arguments {
    nz: usize,
    vrs: Vec<u32>,
    n: usize,
    value: Option<Value>,
    x: Vec<f64>,
    unknown: u32,
    known: u32,
}

const PARTIALS: &[&str] = &["fmi2GetDirectionalDerivative", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative"];

/// The getters and setters of each type, per standard: (type, getter, setter).
fn typed(standard: Standard) -> &'static [(Type2, &'static str, &'static str)] {
    match standard {
        Standard::Fmi2 => &[
            (Type2::Real, "fmi2GetReal", "fmi2SetReal"),
            (Type2::Integer, "fmi2GetInteger", "fmi2SetInteger"),
            (Type2::Boolean, "fmi2GetBoolean", "fmi2SetBoolean"),
            (Type2::String, "fmi2GetString", "fmi2SetString"),
        ],
        Standard::Fmi3 => &[
            (Type2::Real, "fmi3GetFloat64", "fmi3SetFloat64"),
            (Type2::Integer, "fmi3GetInt32", "fmi3SetInt32"),
            (Type2::Int64, "fmi3GetInt64", "fmi3SetInt64"),
            (Type2::Boolean, "fmi3GetBoolean", "fmi3SetBoolean"),
            (Type2::String, "fmi3GetString", "fmi3SetString"),
        ],
    }
}

/// The value type of a get or set function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Type2 {
    Real,
    Integer,
    Int64,
    Boolean,
    String,
}

fn value_type(standard: Standard, ty: &Type) -> Option<Type2> {
    Some(match (standard, ty) {
        (_, Type::Real) => Type2::Real,
        (_, Type::Integer) => Type2::Integer,
        (Standard::Fmi2, Type::Enumeration) => Type2::Integer,
        (Standard::Fmi3, Type::Enumeration) => Type2::Int64,
        (_, Type::Boolean) => Type2::Boolean,
        (_, Type::String) => Type2::String,
        _ => return None,
    })
}

/// Functions that may answer Discard when allowed: the FMI 2.0 status queries whose kind has no
/// value of that type.
const MAY_DISCARD: &[&str] = &["fmi2GetIntegerStatus", "fmi2GetStringStatus"];

type C = *mut c_void;

impl Fmu<'_> {
    fn sym<T: Copy>(&self, name: &str) -> Result<T, String> {
        let p = (self.resolve)(name).ok_or_else(|| format!("the library does not export {name}"))?;
        assert_eq!(std::mem::size_of::<T>(), std::mem::size_of::<*const c_void>());
        // SAFETY: T is the function-pointer type of `name` in the standard's header.
        Ok(unsafe { std::mem::transmute_copy::<*const c_void, T>(&p) })
    }

    /// A get or a set of one value (or none) of the C type of `value`, in this FMU's standard: a
    /// set passes `value`, a get the place it writes to. C's `const` does not change how an array
    /// is passed, so both go through the get's signature.
    ///
    /// # Safety
    /// `f` is a get or set function of `value`'s C type, and `vr` holds `n` value references.
    unsafe fn values<T: Copy>(&self, f: &str, c: C, vr: *const u32, n: usize, value: T) -> Result<c_int, String> {
        let mut buffer = [value];
        let values = buffer.as_mut_ptr();
        // SAFETY: as the caller promises; the buffer holds the one value a call of n <= 1 reads or writes.
        Ok(unsafe {
            match self.standard() {
                Standard::Fmi2 => {
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut T) -> c_int>(f)?(c, vr, n, values)
                }
                Standard::Fmi3 => self.sym::<Fmi3Get<T>>(f)?(c, vr, n, values, n),
            }
        })
    }

    /// A call both standards give the same signature under their own prefix (`fmi2` or `fmi3`),
    /// with the states `x` and `nz` event indicators; `None` for any other.
    fn shared(&self, f: &str, c: C, x: &[f64], nz: usize) -> Option<Result<c_int, String>> {
        type Array = unsafe extern "C" fn(C, *mut f64, usize) -> c_int;
        let nx = x.len();
        // SAFETY (every call below): the function with its signature, arrays of the sizes passed.
        let n = match &f[4..] {
            "ExitInitializationMode" | "EnterEventMode" | "EnterContinuousTimeMode" | "Terminate" | "Reset" => {
                return Some(self.sym::<unsafe extern "C" fn(C) -> c_int>(f).map(|call| unsafe { call(c) }));
            }
            "SetTime" => {
                return Some(self.sym::<unsafe extern "C" fn(C, f64) -> c_int>(f).map(|call| unsafe { call(c, 0.0) }));
            }
            "SetContinuousStates" => {
                let call = self.sym::<unsafe extern "C" fn(C, *const f64, usize) -> c_int>(f);
                return Some(call.map(|call| unsafe { call(c, x.as_ptr(), nx) }));
            }
            "GetEventIndicators" => nz,
            "GetContinuousStates"
            | "GetDerivatives"
            | "GetContinuousStateDerivatives"
            | "GetNominalsOfContinuousStates" => nx,
            _ => return None,
        };
        let mut out = vec![0.0; n];
        Some(self.sym::<Array>(f).map(|call| unsafe { call(c, out.as_mut_ptr(), n) }))
    }

    fn standard(&self) -> Standard {
        self.description.standard
    }

    /// Every function the check calls for this FMU's standard: those of both interfaces' tables
    /// (a function of the other interface must be refused) and, for FMI 3.0, Scheduled
    /// Execution's fmi3ActivateModelPartition.
    fn functions(&self) -> Vec<&'static str> {
        let s = self.standard();
        let mut all = table(s, Interface::CoSimulation).functions();
        for f in table(s, Interface::ModelExchange).functions() {
            if !all.contains(&f) {
                all.push(f);
            }
        }
        if s == Standard::Fmi3 {
            all.push("fmi3ActivateModelPartition");
        }
        // Functions without an instance, or that create or destroy one, are checked by reaching
        // the states, not in them.
        all.retain(|f| {
            !matches!(*f, "fmi2GetTypesPlatform" | "fmi2GetVersion" | "fmi2Instantiate" | "fmi2FreeInstance")
        });
        all
    }

    /// The calls of `function`: per variable of its type for gets and sets, and one naming none.
    fn calls(&self, function: &'static str) -> Vec<Call<'_>> {
        let s = self.standard();
        let mut calls = vec![Call { function, variable: None, empty: false }];
        if PARTIALS.contains(&function) {
            calls.push(Call { function, variable: None, empty: true });
        }
        if let Some((ty, ..)) = typed(s).iter().find(|(_, g, set)| *g == function || *set == function) {
            for v in &self.description.variables {
                if value_type(s, &v.ty) == Some(*ty) {
                    calls.push(Call { function, variable: Some(v), empty: false });
                }
            }
        }
        calls
    }

    /// Checks every call in every reachable state of every interface the FMU declares.
    pub fn check(&self) -> Report {
        let mut report = Report::default();
        let s = self.standard();
        let functions = self.functions();
        for (interface, _) in &self.description.interfaces {
            let interface = *interface;
            let mut reached = Vec::new();
            for path in PATHS {
                let Some(state) = path.state(s, interface) else { continue };
                let needs = matches!(path, Path::Discarded | Path::Failed | Path::Fatal);
                if needs && self.misbehaviour.as_ref().and_then(|m| m.value(path)).is_none() {
                    continue;
                }
                if path == Path::Fatal && interface == Interface::ModelExchange && self.misbehaviour_is_real() {
                    // Only a model-made panic reaches Fatal; a Real input cannot ask for one in
                    // Event Mode's discrete update.
                    continue;
                }
                let mut n = 0;
                for &function in &functions {
                    for call in self.calls(function) {
                        n += 1;
                        if let Err(m) = self.check_call(interface, path, state, call) {
                            report.mismatches.push(m);
                        }
                    }
                }
                report.checked.push((interface, state, n));
                reached.push(state);
            }
            for state in table(s, interface).columns() {
                if state != State::StartEnd && !reached.contains(&state) {
                    report.unreachable.push((interface, state, unreachable_reason(s, interface, state)));
                }
            }
        }
        report
    }

    fn check_call(&self, interface: Interface, path: Path, state: State, call: Call) -> Result<(), String> {
        let d = &self.description;
        let s = self.standard();
        let e = expected(d, interface, state, call.function, call.variable, &self.deviations);
        let what = match call.variable {
            Some(v) => format!("{}('{}')", call.function, v.name),
            None if call.empty => format!("{}(no unknowns, no knowns)", call.function),
            None => call.function.to_owned(),
        };
        let place = format!("{} {}, {} {}", d.model_identifier, interface.name(), state.name(s), path.name());
        let c = self.reach(interface, path).map_err(|m| format!("{place}: cannot reach the state: {m}"))?;
        let outcome = (|| {
            let before = if state == State::Fatal { None } else { Some(self.snapshot(c)?) };
            let status = self.invoke(c, call)?;
            match e.verdict {
                Verdict::Allowed => {
                    let fine = status == OK
                        || status == WARNING
                        || (status == DISCARD && MAY_DISCARD.contains(&call.function));
                    if !fine {
                        return Err(format!("{place}: {what} returned {status}, but {}", e.why));
                    }
                }
                Verdict::Refused => {
                    if status != ERROR {
                        return Err(format!("{place}: {what} returned {status}, not Error (3), but {}", e.why));
                    }
                    if let Some(before) = before
                        && self.snapshot(c)? != before
                    {
                        return Err(format!("{place}: {what} was refused but changed the instance's state"));
                    }
                }
            }
            Ok(())
        })();
        self.free(c);
        outcome
    }

    fn free(&self, c: C) {
        let name = if self.standard() == Standard::Fmi2 { "fmi2FreeInstance" } else { "fmi3FreeInstance" };
        if let Ok(free) = self.sym::<unsafe extern "C" fn(C)>(name) {
            // SAFETY: `c` is an instance of this library, freed once.
            unsafe { free(c) };
        }
    }

    /// A fresh instance brought along `path`.
    fn reach(&self, interface: Interface, path: Path) -> Result<C, String> {
        let c = self.instantiate(interface)?;
        let result = self.walk(c, interface, path);
        if let Err(m) = result {
            self.free(c);
            return Err(m);
        }
        Ok(c)
    }

    fn walk(&self, c: C, interface: Interface, path: Path) -> Result<(), String> {
        let expect = |status: c_int, want: c_int, what: &str| {
            if status == want { Ok(()) } else { Err(format!("{what} returned {status}, not {want}")) }
        };
        if path == Path::Instantiated {
            return Ok(());
        }
        self.enter_initialization(c)?;
        if path == Path::Initialization {
            return Ok(());
        }
        expect(self.simple(c, "ExitInitializationMode")?, OK, "exit initialization")?;
        match path {
            Path::Initialized => Ok(()),
            Path::ContinuousTime => {
                self.discrete_update(c)?;
                expect(self.simple(c, "EnterContinuousTimeMode")?, OK, "enter Continuous-Time Mode")
            }
            Path::Terminated => expect(self.simple(c, "Terminate")?, OK, "terminate"),
            Path::Discarded | Path::Failed | Path::Fatal => {
                let m = self.misbehaviour.as_ref().expect("checked by the caller");
                let value = m.value(path).expect("checked by the caller");
                let want = match path {
                    Path::Discarded => DISCARD,
                    Path::Failed => ERROR,
                    _ => FATAL,
                };
                let v = self.description.by_name(&m.variable).ok_or("the misbehaviour variable is missing")?;
                expect(self.set_number(c, v, value)?, OK, "set the misbehaviour")?;
                let status = match interface {
                    Interface::CoSimulation => self.do_step(c, 0.0, 0.01)?,
                    Interface::ModelExchange => self.discrete_update_status(c)?,
                };
                expect(status, want, "the provoked call")?;
                if path == Path::Discarded && self.standard() == Standard::Fmi3 {
                    // Still in Step Mode: the model behaves again, so that a step is a step.
                    expect(self.set_number(c, v, m.normal)?, OK, "reset the misbehaviour")?;
                }
                Ok(())
            }
            Path::Instantiated | Path::Initialization => unreachable!(),
        }
    }

    /// The serialized FMU state of the instance.
    fn snapshot(&self, c: C) -> Result<Vec<u8>, String> {
        let p = self.prefix();
        let get: unsafe extern "C" fn(C, *mut C) -> c_int = self.sym(&format!("{p}GetFMU{}", self.state_word()))?;
        let size_of: unsafe extern "C" fn(C, C, *mut usize) -> c_int =
            self.sym(&format!("{p}SerializedFMU{}Size", self.state_word()))?;
        let serialize: unsafe extern "C" fn(C, C, *mut u8, usize) -> c_int =
            self.sym(&format!("{p}SerializeFMU{}", self.state_word()))?;
        let free: unsafe extern "C" fn(C, *mut C) -> c_int = self.sym(&format!("{p}FreeFMU{}", self.state_word()))?;
        let mut s: C = null_mut();
        let mut size = 0usize;
        // SAFETY: the standard's signatures; every out-pointer is valid for the call.
        unsafe {
            if get(c, &mut s) != OK || size_of(c, s, &mut size) != OK {
                return Err("the FMU state could not be read to compare".into());
            }
            let mut bytes = vec![0u8; size];
            let status = serialize(c, s, bytes.as_mut_ptr(), size);
            free(c, &mut s);
            if status != OK {
                return Err("the FMU state could not be serialized to compare".into());
            }
            Ok(bytes)
        }
    }

    fn prefix(&self) -> &'static str {
        if self.standard() == Standard::Fmi2 { "fmi2" } else { "fmi3" }
    }

    /// FMI 2.0 writes `FMUstate`, FMI 3.0 `FMUState`.
    fn state_word(&self) -> &'static str {
        if self.standard() == Standard::Fmi2 { "state" } else { "State" }
    }

    fn simple(&self, c: C, what: &str) -> Result<c_int, String> {
        let f: unsafe extern "C" fn(C) -> c_int = self.sym(&format!("{}{what}", self.prefix()))?;
        // SAFETY: the standard's signature.
        Ok(unsafe { f(c) })
    }

    fn instantiate(&self, interface: Interface) -> Result<C, String> {
        let token = CString::new(self.description.token.clone()).map_err(|e| e.to_string())?;
        let resources = self.resources.as_ref().map_or(null(), |r| r.as_ptr());
        let name = c"conformance".as_ptr();
        let c = match self.standard() {
            Standard::Fmi2 => {
                let f: Fmi2Instantiate = self.sym("fmi2Instantiate")?;
                let callbacks = Fmi2Callbacks::default();
                let kind = if interface == Interface::CoSimulation { 1 } else { 0 };
                // SAFETY: the standard's signature; the strings outlive the call, and the FMU
                // copies what it keeps.
                unsafe { f(name, kind, token.as_ptr(), resources, &callbacks, 0, 0) }
            }
            Standard::Fmi3 => match interface {
                Interface::CoSimulation => {
                    let f: Fmi3InstantiateCs = self.sym("fmi3InstantiateCoSimulation")?;
                    // SAFETY: as above; no callbacks, eventModeUsed and earlyReturnAllowed false.
                    unsafe { f(name, token.as_ptr(), resources, 0, 0, 0, 0, null(), 0, null_mut(), None, None) }
                }
                Interface::ModelExchange => {
                    let f: Fmi3InstantiateMe = self.sym("fmi3InstantiateModelExchange")?;
                    // SAFETY: as above.
                    unsafe { f(name, token.as_ptr(), resources, 0, 0, null_mut(), None) }
                }
            },
        };
        if c.is_null() { Err(format!("instantiation for {} returned null", interface.name())) } else { Ok(c) }
    }

    fn enter_initialization(&self, c: C) -> Result<(), String> {
        // SAFETY: the standard's signatures.
        let status = unsafe {
            match self.standard() {
                Standard::Fmi2 => {
                    let setup: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> c_int =
                        self.sym("fmi2SetupExperiment")?;
                    let s = setup(c, 0, 0.0, 0.0, 0, 0.0);
                    if s != OK {
                        return Err(format!("fmi2SetupExperiment returned {s}"));
                    }
                    self.simple(c, "EnterInitializationMode")?
                }
                Standard::Fmi3 => {
                    let enter: unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> c_int =
                        self.sym("fmi3EnterInitializationMode")?;
                    enter(c, 0, 0.0, 0.0, 0, 0.0)
                }
            }
        };
        if status == OK { Ok(()) } else { Err(format!("entering Initialization Mode returned {status}")) }
    }

    /// Event iterations until the model needs none.
    fn discrete_update(&self, c: C) -> Result<(), String> {
        for _ in 0..100 {
            let (status, again) = self.discrete_update_once(c)?;
            if status != OK {
                return Err(format!("the discrete update returned {status}"));
            }
            if !again {
                return Ok(());
            }
        }
        Err("the discrete update did not converge in 100 iterations".into())
    }

    fn discrete_update_status(&self, c: C) -> Result<c_int, String> {
        Ok(self.discrete_update_once(c)?.0)
    }

    fn discrete_update_once(&self, c: C) -> Result<(c_int, bool), String> {
        // SAFETY: the standard's signatures; the out-arguments are valid.
        unsafe {
            match self.standard() {
                Standard::Fmi2 => {
                    let f: unsafe extern "C" fn(C, *mut Fmi2EventInfo) -> c_int = self.sym("fmi2NewDiscreteStates")?;
                    let mut info = Fmi2EventInfo::default();
                    let s = f(c, &mut info);
                    Ok((s, info.new_discrete_states_needed != 0))
                }
                Standard::Fmi3 => {
                    let f: Fmi3Update = self.sym("fmi3UpdateDiscreteStates")?;
                    let (mut flags, mut next) = ([0u8; 5], 0.0);
                    let [a, b, cc, d, e] = &mut flags;
                    let s = f(c, a, b, cc, d, e, &mut next);
                    Ok((s, flags[0] != 0))
                }
            }
        }
    }

    fn do_step(&self, c: C, t: f64, h: f64) -> Result<c_int, String> {
        // SAFETY: the standard's signatures.
        unsafe {
            match self.standard() {
                Standard::Fmi2 => {
                    let f: unsafe extern "C" fn(C, f64, f64, c_int) -> c_int = self.sym("fmi2DoStep")?;
                    Ok(f(c, t, h, 1))
                }
                Standard::Fmi3 => {
                    let f: Fmi3DoStep = self.sym("fmi3DoStep")?;
                    let (mut flags, mut last) = ([0u8; 3], 0.0);
                    let [a, b, d] = &mut flags;
                    Ok(f(c, t, h, 1, a, b, d, &mut last))
                }
            }
        }
    }

    fn misbehaviour_is_real(&self) -> bool {
        let m = self.misbehaviour.as_ref();
        m.and_then(|m| self.description.by_name(&m.variable)).is_some_and(|v| v.ty == Type::Real)
    }

    /// Sets a Real, Integer or Enumeration variable.
    fn set_number(&self, c: C, v: &Variable, value: f64) -> Result<c_int, String> {
        if v.ty != Type::Real {
            return self.set_integer(c, v, value as i64);
        }
        // SAFETY: the standard's signatures, one value reference and one value.
        unsafe {
            Ok(match self.standard() {
                Standard::Fmi2 => self
                    .sym::<unsafe extern "C" fn(C, *const u32, usize, *const f64) -> c_int>("fmi2SetReal")?(
                    c, &v.vr, 1, &value,
                ),
                Standard::Fmi3 => self.sym::<Fmi3Set<f64>>("fmi3SetFloat64")?(c, &v.vr, 1, &value, 1),
            })
        }
    }

    fn set_integer(&self, c: C, v: &Variable, value: i64) -> Result<c_int, String> {
        // SAFETY: the standard's signatures, one value reference and one value.
        unsafe {
            Ok(match (self.standard(), &v.ty) {
                (Standard::Fmi2, _) => {
                    let f: unsafe extern "C" fn(C, *const u32, usize, *const c_int) -> c_int =
                        self.sym("fmi2SetInteger")?;
                    f(c, &v.vr, 1, &(value as c_int))
                }
                (Standard::Fmi3, Type::Enumeration) => {
                    let f: Fmi3Set<i64> = self.sym("fmi3SetInt64")?;
                    f(c, &v.vr, 1, &value, 1)
                }
                (Standard::Fmi3, _) => {
                    let f: Fmi3Set<i32> = self.sym("fmi3SetInt32")?;
                    f(c, &v.vr, 1, &(value as i32), 1)
                }
            })
        }
    }

    /// A valid value for a set of `v`: its current value where it can be read, else its start
    /// value, else zero.
    fn value(&self, c: C, v: &Variable) -> Value {
        let start = v.start.clone().unwrap_or_default();
        let s = self.standard();
        // SAFETY: the standard's signatures, one value reference and one value each.
        unsafe {
            match value_type(s, &v.ty) {
                Some(Type2::Real) => {
                    let mut current = f64::NAN;
                    let read = match s {
                        Standard::Fmi2 => self
                            .sym::<unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> c_int>("fmi2GetReal")
                            .map(|get| get(c, &v.vr, 1, &mut current)),
                        Standard::Fmi3 => {
                            self.sym::<Fmi3Get<f64>>("fmi3GetFloat64").map(|get| get(c, &v.vr, 1, &mut current, 1))
                        }
                    };
                    let x = if read == Ok(OK) && current.is_finite() { current } else { start.parse().unwrap_or(0.0) };
                    Value::Real(x)
                }
                Some(Type2::Integer | Type2::Int64) => Value::Integer(start.parse().unwrap_or(0)),
                Some(Type2::Boolean) => Value::Boolean(start == "true" || start == "1"),
                Some(Type2::String) => Value::String(CString::new(start).unwrap_or_default()),
                None => Value::Integer(0),
            }
        }
    }

    /// One call with valid arguments; the status as the FMU returned it.
    fn invoke(&self, c: C, call: Call) -> Result<c_int, String> {
        let arguments = self.arguments(c, &call);
        if let Some(status) = self.shared(call.function, c, &arguments.x, arguments.nz) {
            return status;
        }
        match self.standard() {
            Standard::Fmi2 => self.invoke2(c, call, arguments),
            Standard::Fmi3 => self.invoke3(c, call, arguments),
        }
    }

    /// (unknown, known) for a directional derivative: a state derivative (or a Real output) and a
    /// continuous state (or a Real input).
    fn partial_pair(&self) -> (u32, u32) {
        let d = &self.description;
        let unknown = d
            .variables
            .iter()
            .find(|v| v.derivative_of.is_some())
            .or_else(|| d.variables.iter().find(|v| v.causality == Causality::Output && v.ty == Type::Real))
            .map_or(0, |v| v.vr);
        let known = d
            .variables
            .iter()
            .find(|v| d.is_state(v))
            .or_else(|| d.variables.iter().find(|v| v.causality == Causality::Input && v.ty == Type::Real))
            .map_or(0, |v| v.vr);
        (unknown, known)
    }

    fn states_now(&self, c: C) -> Vec<f64> {
        let n = self.description.state_count();
        let mut x = vec![0.0; n];
        let name =
            if self.standard() == Standard::Fmi2 { "fmi2GetContinuousStates" } else { "fmi3GetContinuousStates" };
        if let Ok(get) = self.sym::<unsafe extern "C" fn(C, *mut f64, usize) -> c_int>(name) {
            // SAFETY: an array of n values.
            if unsafe { get(c, x.as_mut_ptr(), n) } != OK {
                x.fill(0.0);
            }
        }
        x
    }

    /// The valid arguments of `call`, in either standard.
    fn arguments(&self, c: C, call: &Call) -> Arguments {
        let (vrs, n) = match call.variable {
            Some(v) => (vec![v.vr], 1),
            None => (vec![], 0),
        };
        let (unknown, known) = self.partial_pair();
        Arguments {
            nz: self.description.event_indicators,
            vrs,
            n,
            value: call.variable.map(|v| self.value(c, v)),
            x: self.states_now(c),
            unknown,
            known,
        }
    }

    fn invoke2(&self, c: C, call: Call, arguments: Arguments) -> Result<c_int, String> {
        let (f, Arguments { vrs, n, value, unknown, known, .. }) = (call.function, arguments);
        let vp = vrs.as_ptr();
        // SAFETY: each function with its FMI 2.0 signature and arrays of the sizes passed.
        unsafe {
            Ok(match f {
                "fmi2SetDebugLogging" => self
                    .sym::<unsafe extern "C" fn(C, c_int, usize, *const *const c_char) -> c_int>(f)?(
                    c, 1, 0, null()
                ),
                "fmi2SetupExperiment" => self
                    .sym::<unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> c_int>(f)?(
                    c, 0, 0.0, 0.0, 0, 0.0
                ),
                "fmi2EnterInitializationMode" | "fmi2CancelStep" => self.sym::<unsafe extern "C" fn(C) -> c_int>(f)?(c),
                "fmi2GetReal" => self.values(f, c, vp, n, 0.0f64)?,
                "fmi2GetInteger" | "fmi2GetBoolean" => self.values(f, c, vp, n, 0 as c_int)?,
                "fmi2GetString" => self.values(f, c, vp, n, null::<c_char>())?,
                "fmi2SetReal" => self.values(f, c, vp, n, value.as_ref().map_or(0.0, Value::real))?,
                "fmi2SetInteger" | "fmi2SetBoolean" => {
                    self.values(f, c, vp, n, value.as_ref().map_or(0, Value::integer) as c_int)?
                }
                "fmi2SetString" => self.values(f, c, vp, n, value.as_ref().map_or(null(), Value::string))?,
                "fmi2GetFMUstate" => self.get_state(c, f)?,
                "fmi2SetFMUstate" | "fmi2FreeFMUstate" | "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" => {
                    self.with_state(c, f)?
                }
                "fmi2DeSerializeFMUstate" => self.deserialize(c, f)?,
                "fmi2GetDirectionalDerivative" => {
                    let mut out = [0.0];
                    let k = usize::from(!call.empty);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> c_int>(
                        f,
                    )?(c, &unknown, k, &known, k, &1.0, out.as_mut_ptr())
                }
                "fmi2SetRealInputDerivatives" => {
                    let input = self.first(|v| v.causality == Causality::Input && v.ty == Type::Real);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const c_int, *const f64) -> c_int>(f)?(
                        c, &input, 1, &1, &0.0,
                    )
                }
                "fmi2GetRealOutputDerivatives" => {
                    let output = self.first(|v| v.causality == Causality::Output && v.ty == Type::Real);
                    let mut out = 0.0;
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const c_int, *mut f64) -> c_int>(f)?(
                        c, &output, 1, &1, &mut out,
                    )
                }
                "fmi2DoStep" => self.do_step(c, 0.0, 0.01)?,
                "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetBooleanStatus" => {
                    // fmi2DoStepStatus (0) and fmi2Terminated (3) have values; no kind has an
                    // Integer value.
                    let kind = if f == "fmi2GetBooleanStatus" { 3 } else { 0 };
                    let mut out: c_int = 0;
                    self.sym::<unsafe extern "C" fn(C, c_int, *mut c_int) -> c_int>(f)?(c, kind, &mut out)
                }
                "fmi2GetRealStatus" => {
                    let mut out = 0.0;
                    self.sym::<unsafe extern "C" fn(C, c_int, *mut f64) -> c_int>(f)?(c, 2, &mut out)
                }
                "fmi2GetStringStatus" => {
                    let mut out = null::<c_char>();
                    self.sym::<unsafe extern "C" fn(C, c_int, *mut *const c_char) -> c_int>(f)?(c, 1, &mut out)
                }
                "fmi2NewDiscreteStates" => self.discrete_update_status(c)?,
                "fmi2CompletedIntegratorStep" => {
                    let (mut enter, mut stop): (c_int, c_int) = (0, 0);
                    self.sym::<unsafe extern "C" fn(C, c_int, *mut c_int, *mut c_int) -> c_int>(f)?(
                        c, 1, &mut enter, &mut stop,
                    )
                }
                other => return Err(format!("the driver cannot call {other}")),
            })
        }
    }

    fn first(&self, pick: impl Fn(&Variable) -> bool) -> u32 {
        self.description.variables.iter().find(|v| pick(v)).map_or(0, |v| v.vr)
    }

    /// Frees an FMU state the instance handed out (nothing for null).
    fn release(&self, c: C, mut s: C) {
        if s.is_null() {
            return;
        }
        let name = format!("{}FreeFMU{}", self.prefix(), self.state_word());
        if let Ok(free) = self.sym::<unsafe extern "C" fn(C, *mut C) -> c_int>(&name) {
            // SAFETY: `s` is a state of this instance.
            unsafe { free(c, &mut s) };
        }
    }

    /// fmi2GetFMUstate (fmi3GetFMUState): a state taken and freed again.
    fn get_state(&self, c: C, f: &str) -> Result<c_int, String> {
        let mut s: C = null_mut();
        // SAFETY: the standard's signature.
        let status = unsafe { self.sym::<unsafe extern "C" fn(C, *mut C) -> c_int>(f)?(c, &mut s) };
        self.release(c, s);
        Ok(status)
    }

    /// fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize or fmi2SerializeFMUstate
    /// (and FMI 3.0's) on a state the instance handed out at this point, or on a made-up pointer
    /// where it hands out none.
    fn with_state(&self, c: C, f: &str) -> Result<c_int, String> {
        let get: unsafe extern "C" fn(C, *mut C) -> c_int =
            self.sym(&format!("{}GetFMU{}", self.prefix(), self.state_word()))?;
        let mut s: C = null_mut();
        // SAFETY: the standard's signatures.
        unsafe {
            if get(c, &mut s) != OK {
                // Not allowed here: any pointer will do, the call must be refused first.
                s = std::ptr::dangling_mut::<u64>().cast();
            }
            let status = if f.ends_with("SetFMUstate") || f.ends_with("SetFMUState") {
                self.sym::<unsafe extern "C" fn(C, C) -> c_int>(f)?(c, s)
            } else if f.ends_with("FreeFMUstate") || f.ends_with("FreeFMUState") {
                let mut slot = s;
                let status = self.sym::<unsafe extern "C" fn(C, *mut C) -> c_int>(f)?(c, &mut slot);
                if status == OK {
                    return Ok(status);
                }
                status
            } else if f.ends_with("Size") {
                let mut size = 0usize;
                self.sym::<unsafe extern "C" fn(C, C, *mut usize) -> c_int>(f)?(c, s, &mut size)
            } else {
                let mut buffer = vec![0u8; 1 << 16];
                self.sym::<unsafe extern "C" fn(C, C, *mut u8, usize) -> c_int>(f)?(
                    c,
                    s,
                    buffer.as_mut_ptr(),
                    buffer.len(),
                )
            };
            if s != std::ptr::dangling_mut::<u64>().cast() {
                self.release(c, s);
            }
            Ok(status)
        }
    }

    /// fmi2DeSerializeFMUstate (fmi3DeserializeFMUState) of the instance's own state at this
    /// point, or of an empty blob where it hands out none.
    fn deserialize(&self, c: C, f: &str) -> Result<c_int, String> {
        let blob = self.snapshot(c).unwrap_or_default();
        let mut s: C = null_mut();
        // SAFETY: the standard's signature; the blob outlives the call.
        let status = unsafe {
            self.sym::<unsafe extern "C" fn(C, *const u8, usize, *mut C) -> c_int>(f)?(
                c,
                blob.as_ptr(),
                blob.len(),
                &mut s,
            )
        };
        self.release(c, s);
        Ok(status)
    }

    fn invoke3(&self, c: C, call: Call, arguments: Arguments) -> Result<c_int, String> {
        let (f, Arguments { vrs, n, value, unknown, known, .. }) = (call.function, arguments);
        let vp = vrs.as_ptr();
        // SAFETY: each function with its FMI 3.0 signature and arrays of the sizes passed.
        unsafe {
            Ok(match f {
                "fmi3SetDebugLogging" => {
                    self.sym::<unsafe extern "C" fn(C, u8, usize, *const *const c_char) -> c_int>(f)?(c, 1, 0, null())
                }
                "fmi3EnterInitializationMode" => {
                    self.sym::<unsafe extern "C" fn(C, u8, f64, f64, u8, f64) -> c_int>(f)?(c, 0, 0.0, 0.0, 0, 0.0)
                }
                "fmi3EnterConfigurationMode"
                | "fmi3ExitConfigurationMode"
                | "fmi3EvaluateDiscreteStates"
                | "fmi3EnterStepMode" => self.sym::<unsafe extern "C" fn(C) -> c_int>(f)?(c),
                "fmi3GetFloat64" => self.values(f, c, vp, n, 0.0f64)?,
                "fmi3GetInt32" => self.values(f, c, vp, n, 0i32)?,
                "fmi3GetInt64" => self.values(f, c, vp, n, 0i64)?,
                "fmi3GetBoolean" => self.values(f, c, vp, n, 0u8)?,
                "fmi3GetString" => self.values(f, c, vp, n, null::<c_char>())?,
                "fmi3SetFloat64" => self.values(f, c, vp, n, value.as_ref().map_or(0.0, Value::real))?,
                "fmi3SetInt32" => self.values(f, c, vp, n, value.as_ref().map_or(0, Value::integer) as i32)?,
                "fmi3SetInt64" => self.values(f, c, vp, n, value.as_ref().map_or(0, Value::integer))?,
                "fmi3SetBoolean" => self.values(f, c, vp, n, value.as_ref().map_or(0, Value::integer) as u8)?,
                "fmi3SetString" => self.values(f, c, vp, n, value.as_ref().map_or(null(), Value::string))?,
                // The types no variable of this check's reading has: empty calls.
                "fmi3GetFloat32" | "fmi3GetInt8" | "fmi3GetUInt8" | "fmi3GetInt16" | "fmi3GetUInt16"
                | "fmi3GetUInt32" | "fmi3GetUInt64" | "fmi3SetFloat32" | "fmi3SetInt8" | "fmi3SetUInt8"
                | "fmi3SetInt16" | "fmi3SetUInt16" | "fmi3SetUInt32" | "fmi3SetUInt64" => {
                    self.values(f, c, null(), 0, 0u64)?
                }
                "fmi3GetBinary" => {
                    let (mut sizes, mut values) = ([0usize; 1], [null::<u8>(); 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut usize, *mut *const u8, usize) -> c_int>(
                        f,
                    )?(c, null(), 0, sizes.as_mut_ptr(), values.as_mut_ptr(), 0)
                }
                "fmi3SetBinary" => {
                    let (sizes, values) = ([0usize; 1], [null::<u8>(); 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const usize, *const *const u8, usize) -> c_int>(
                        f,
                    )?(c, null(), 0, sizes.as_ptr(), values.as_ptr(), 0)
                }
                "fmi3GetClock" => {
                    let mut out = [0u8; 1];
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut u8) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        out.as_mut_ptr(),
                    )
                }
                "fmi3SetClock" => {
                    let v = [0u8; 1];
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const u8) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        v.as_ptr(),
                    )
                }
                "fmi3GetIntervalDecimal" => {
                    let (mut a, mut q) = ([0.0f64; 1], [0 as c_int; 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut f64, *mut c_int) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_mut_ptr(),
                        q.as_mut_ptr(),
                    )
                }
                "fmi3GetIntervalFraction" => {
                    let (mut a, mut b, mut q) = ([0u64; 1], [0u64; 1], [0 as c_int; 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut u64, *mut u64, *mut c_int) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_mut_ptr(),
                        b.as_mut_ptr(),
                        q.as_mut_ptr(),
                    )
                }
                "fmi3GetShiftDecimal" => {
                    let mut a = [0.0f64; 1];
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut f64) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_mut_ptr(),
                    )
                }
                "fmi3GetShiftFraction" => {
                    let (mut a, mut b) = ([0u64; 1], [0u64; 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *mut u64, *mut u64) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_mut_ptr(),
                        b.as_mut_ptr(),
                    )
                }
                "fmi3SetIntervalDecimal" | "fmi3SetShiftDecimal" => {
                    let a = [0.0f64; 1];
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const f64) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_ptr(),
                    )
                }
                "fmi3SetIntervalFraction" | "fmi3SetShiftFraction" => {
                    let (a, b) = ([0u64; 1], [1u64; 1]);
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const u64, *const u64) -> c_int>(f)?(
                        c,
                        null(),
                        0,
                        a.as_ptr(),
                        b.as_ptr(),
                    )
                }
                "fmi3GetNumberOfVariableDependencies" => {
                    let mut k = 0usize;
                    self.sym::<unsafe extern "C" fn(C, u32, *mut usize) -> c_int>(f)?(c, unknown, &mut k)
                }
                "fmi3GetVariableDependencies" => {
                    let (mut a, mut b, mut e, mut k) = ([0usize; 1], [0u32; 1], [0usize; 1], [0 as c_int; 1]);
                    self.sym::<unsafe extern "C" fn(C, u32, *mut usize, *mut u32, *mut usize, *mut c_int, usize) -> c_int>(
                        f,
                    )?(c, unknown, a.as_mut_ptr(), b.as_mut_ptr(), e.as_mut_ptr(), k.as_mut_ptr(), 0)
                }
                "fmi3GetFMUState" => self.get_state(c, f)?,
                "fmi3SetFMUState" | "fmi3FreeFMUState" | "fmi3SerializedFMUStateSize" | "fmi3SerializeFMUState" => {
                    self.with_state(c, f)?
                }
                "fmi3DeserializeFMUState" => self.deserialize(c, f)?,
                "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative" => {
                    let mut out = [0.0];
                    let k = usize::from(!call.empty);
                    self.sym::<unsafe extern "C" fn(
                        C,
                        *const u32,
                        usize,
                        *const u32,
                        usize,
                        *const f64,
                        usize,
                        *mut f64,
                        usize,
                    ) -> c_int>(f)?(c, &unknown, k, &known, k, &1.0, k, out.as_mut_ptr(), k)
                }
                "fmi3UpdateDiscreteStates" => self.discrete_update_status(c)?,
                "fmi3CompletedIntegratorStep" => {
                    let (mut enter, mut stop) = (0u8, 0u8);
                    self.sym::<unsafe extern "C" fn(C, u8, *mut u8, *mut u8) -> c_int>(f)?(c, 1, &mut enter, &mut stop)
                }
                "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => {
                    let mut k = 0usize;
                    self.sym::<unsafe extern "C" fn(C, *mut usize) -> c_int>(f)?(c, &mut k)
                }
                "fmi3GetOutputDerivatives" => {
                    let output = self.first(|v| v.causality == Causality::Output && v.ty == Type::Real);
                    let mut out = [0.0];
                    self.sym::<unsafe extern "C" fn(C, *const u32, usize, *const i32, *mut f64, usize) -> c_int>(f)?(
                        c,
                        &output,
                        1,
                        &1,
                        out.as_mut_ptr(),
                        1,
                    )
                }
                "fmi3DoStep" => self.do_step(c, 0.0, 0.01)?,
                "fmi3ActivateModelPartition" => self.sym::<unsafe extern "C" fn(C, u32, f64) -> c_int>(f)?(c, 0, 0.0),
                other => return Err(format!("the driver cannot call {other}")),
            })
        }
    }
}

/// Why no instance of this layer's FMUs reaches `state`.
fn unreachable_reason(standard: Standard, interface: Interface, state: State) -> String {
    match (standard, interface, state) {
        (_, _, State::StepInProgress | State::StepCanceled) => {
            "fmi2DoStep always completes before it returns (canRunAsynchronuously = false)".into()
        }
        (Standard::Fmi2, Interface::ModelExchange, State::Error) => {
            "a refused call leaves the instance in its state, and no Model Exchange function fails the model".into()
        }
        (Standard::Fmi3, Interface::CoSimulation, State::EventMode) => {
            "instances are made with eventModeUsed = false (hasEventMode = false)".into()
        }
        (_, _, State::StepFailed | State::Error | State::Fatal) => {
            "the model cannot be made to discard, fail or panic on request".into()
        }
        _ => "no path of the driver leads there".into(),
    }
}

enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(CString),
}

impl Value {
    fn real(&self) -> f64 {
        if let Value::Real(x) = self { *x } else { 0.0 }
    }

    fn integer(&self) -> i64 {
        match self {
            Value::Integer(i) => *i,
            Value::Boolean(b) => i64::from(*b),
            _ => 0,
        }
    }

    fn string(&self) -> *const c_char {
        if let Value::String(s) = self { s.as_ptr() } else { c"".as_ptr() }
    }
}

#[repr(C)]
#[derive(Default)]
struct Fmi2EventInfo {
    new_discrete_states_needed: c_int,
    terminate_simulation: c_int,
    nominals_changed: c_int,
    values_changed: c_int,
    next_event_time_defined: c_int,
    next_event_time: f64,
}

/// fmi2CallbackFunctions with no logger: the FMUs of this layer accept it.
#[repr(C)]
struct Fmi2Callbacks {
    logger: Option<unsafe extern "C" fn()>,
    allocate: Option<unsafe extern "C" fn()>,
    free: Option<unsafe extern "C" fn()>,
    step_finished: Option<unsafe extern "C" fn()>,
    environment: *mut c_void,
}

impl Default for Fmi2Callbacks {
    fn default() -> Self {
        Self { logger: None, allocate: None, free: None, step_finished: None, environment: null_mut() }
    }
}

type Fmi2Instantiate =
    unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const Fmi2Callbacks, c_int, c_int) -> C;
type Fmi3InstantiateCs = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    u8,
    u8,
    u8,
    u8,
    *const u32,
    usize,
    C,
    Option<unsafe extern "C" fn()>,
    Option<unsafe extern "C" fn()>,
) -> C;
type Fmi3InstantiateMe =
    unsafe extern "C" fn(*const c_char, *const c_char, *const c_char, u8, u8, C, Option<unsafe extern "C" fn()>) -> C;
type Fmi3Update = unsafe extern "C" fn(C, *mut u8, *mut u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
type Fmi3DoStep = unsafe extern "C" fn(C, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
type Fmi3Get<T> = unsafe extern "C" fn(C, *const u32, usize, *mut T, usize) -> c_int;
type Fmi3Set<T> = unsafe extern "C" fn(C, *const u32, usize, *const T, usize) -> c_int;
