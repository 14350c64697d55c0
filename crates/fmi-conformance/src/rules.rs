//! What the standards expect of one call: the table's cell, its condition evaluated on the
//! variable the call names, and the capability flags that say whether the FMU offers the function
//! at all; then the deliberate departures a caller declares ([`Deviation`]).

use crate::description::{Causality, Description, Initial, Type, Variability, Variable};
use crate::standard::{Cell, Interface, Standard, State, table};

/// Whether a call must be accepted or refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Allowed,
    Refused,
}

/// A verdict and why: the table cell and its condition, a capability flag, or a deviation.
#[derive(Clone, Debug)]
pub struct Expectation {
    pub verdict: Verdict,
    pub why: String,
}

fn refused(why: impl Into<String>) -> Expectation {
    Expectation { verdict: Verdict::Refused, why: why.into() }
}

fn allowed(why: impl Into<String>) -> Expectation {
    Expectation { verdict: Verdict::Allowed, why: why.into() }
}

/// A deliberate departure from the standard's tables, declared with its reason.
#[derive(Clone, Debug)]
pub struct Deviation {
    pub standard: Option<Standard>,
    pub interface: Option<Interface>,
    pub states: &'static [State],
    pub functions: &'static [&'static str],
    /// Which variables it covers (None: calls that name none).
    pub applies: fn(&Description, Option<&Variable>) -> bool,
    pub verdict: Verdict,
    pub why: &'static str,
}

impl Deviation {
    fn covers(
        &self,
        d: &Description,
        interface: Interface,
        state: State,
        function: &str,
        v: Option<&Variable>,
    ) -> bool {
        self.standard.is_none_or(|s| s == d.standard)
            && self.interface.is_none_or(|i| i == interface)
            && self.states.contains(&state)
            && self.functions.contains(&function)
            && (self.applies)(d, v)
    }
}

/// The FMI 2.0 setters.
pub const FMI2_SETTERS: &[&str] = &["fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"];

/// The departures of this project's FMI layer from the tables, for every FMU it builds.
pub fn layer_deviations() -> Vec<Deviation> {
    vec![
        Deviation {
            standard: Some(Standard::Fmi2),
            interface: None,
            states: &[State::Instantiated],
            functions: FMI2_SETTERS,
            applies: |_, v| v.is_some_and(|v| v.causality == Causality::Input),
            verdict: Verdict::Allowed,
            why: "FMI 2.0 sets inputs from Initialization Mode on (condition 1 names initial = exact or approx, which \
              inputs have not); the layer takes them in Instantiated too, as FMI 3.0 does (inputs have initial = \
              exact there) and as fmpy's simulate_fmu sets their start values",
        },
        Deviation {
            standard: Some(Standard::Fmi2),
            interface: None,
            states: &[State::InitializationMode],
            functions: FMI2_GETTERS,
            applies: |_, v| v.is_some(),
            verdict: Verdict::Allowed,
            why: "FMI 2.0 reads only outputs and initial unknowns in Initialization Mode (condition 2); the layer \
              answers a read of any variable there, as FMI 3.0 does, because masters read every variable (libcosim \
              does, and stops on an error)",
        },
    ]
}

/// FMI 2.0's get functions.
pub const FMI2_GETTERS: &[&str] = &["fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString"];

/// Whether the FMU offers `function` at all, from its capability flags and what it declares; None
/// when it does, or the reason it does not.
fn not_offered(d: &Description, interface: Interface, function: &str) -> Option<String> {
    let caps = d.capabilities(interface)?;
    let flag = |name: &str| caps.flag(name);
    let lacks = |what: &str| Some(format!("the FMU declares {what}"));
    let fmi3 = d.standard == Standard::Fmi3;
    let has_type = |t: &str| d.variables.iter().any(|v| v.ty == Type::Other(t.to_owned()));
    match function {
        "fmi2GetDirectionalDerivative" if !flag("providesDirectionalDerivative") => {
            lacks("providesDirectionalDerivative = false")
        }
        "fmi2SetRealInputDerivatives" if !flag("canInterpolateInputs") => lacks("canInterpolateInputs = false"),
        "fmi2GetRealOutputDerivatives" | "fmi3GetOutputDerivatives" if caps.number("maxOutputDerivativeOrder") < 1 => {
            lacks("maxOutputDerivativeOrder = 0")
        }
        "fmi2CancelStep" if !flag("canRunAsynchronuously") => lacks("canRunAsynchronuously = false"),
        "fmi2GetFMUstate" | "fmi2SetFMUstate" | "fmi2FreeFMUstate" if !flag("canGetAndSetFMUstate") => {
            lacks("canGetAndSetFMUstate = false")
        }
        "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" | "fmi2DeSerializeFMUstate"
            if !flag("canSerializeFMUstate") =>
        {
            lacks("canSerializeFMUstate = false")
        }
        "fmi3GetFMUState" | "fmi3SetFMUState" | "fmi3FreeFMUState" if !flag("canGetAndSetFMUState") => {
            lacks("canGetAndSetFMUState = false")
        }
        "fmi3SerializedFMUStateSize" | "fmi3SerializeFMUState" | "fmi3DeserializeFMUState"
            if !flag("canSerializeFMUState") =>
        {
            lacks("canSerializeFMUState = false")
        }
        "fmi3GetDirectionalDerivative" if !flag("providesDirectionalDerivatives") => {
            lacks("providesDirectionalDerivatives = false")
        }
        "fmi3GetAdjointDerivative" if !flag("providesAdjointDerivatives") => {
            lacks("providesAdjointDerivatives = false")
        }
        "fmi3EvaluateDiscreteStates" if !flag("providesEvaluateDiscreteStates") => {
            lacks("providesEvaluateDiscreteStates = false")
        }
        "fmi3GetNumberOfVariableDependencies" | "fmi3GetVariableDependencies"
            if !flag("providesPerElementDependencies") =>
        {
            lacks("providesPerElementDependencies = false")
        }
        // Co-Simulation's Event Mode exists only for an instance made with eventModeUsed = true,
        // which the driver never asks for (4.2.1: fmi3EnterEventMode "must not be called, if
        // fmi3InstantiateCoSimulation signaled eventModeUsed = false").
        "fmi3EnterEventMode" | "fmi3EnterStepMode" if fmi3 && interface == Interface::CoSimulation => {
            Some("the instance was made with eventModeUsed = false: it has no Event Mode".into())
        }
        "fmi3EnterConfigurationMode" | "fmi3ExitConfigurationMode"
            if !d.variables.iter().any(|v| v.causality == Causality::StructuralParameter) =>
        {
            lacks("no structural parameters")
        }
        "fmi3GetClock"
        | "fmi3SetClock"
        | "fmi3GetIntervalDecimal"
        | "fmi3GetIntervalFraction"
        | "fmi3GetShiftDecimal"
        | "fmi3GetShiftFraction"
        | "fmi3SetIntervalDecimal"
        | "fmi3SetIntervalFraction"
        | "fmi3SetShiftDecimal"
        | "fmi3SetShiftFraction"
            if !has_type("Clock") =>
        {
            lacks("no Clock variables")
        }
        _ => None,
    }
}

/// Whether condition `mark` of the table holds for `v`.
fn condition(d: &Description, interface: Interface, mark: char, v: &Variable) -> bool {
    let variable = v.variability != Variability::Constant;
    let initial = d.initial(v);
    let input = v.causality == Causality::Input;
    let tunable_parameter = v.causality == Causality::Parameter && v.variability == Variability::Tunable;
    let state = d.is_state(v);
    match (d.standard, mark) {
        (Standard::Fmi2, '1') | (Standard::Fmi3, 's') => {
            variable && matches!(initial, Some(Initial::Exact | Initial::Approx))
        }
        (Standard::Fmi2, '2') => v.causality == Causality::Output || d.is_initial_unknown(v),
        (Standard::Fmi2, '3') => variable && (initial == Some(Initial::Exact) || input),
        (Standard::Fmi3, 'e') => variable && initial == Some(Initial::Exact),
        (Standard::Fmi2, '4' | '6') | (Standard::Fmi3, 't') => input || tunable_parameter,
        (Standard::Fmi2, '5') | (Standard::Fmi3, 'c') => (input && v.variability == Variability::Continuous) || state,
        (Standard::Fmi3, 'v') => input || tunable_parameter || (state && !v.reinit),
        (Standard::Fmi2, '7') => true,
        (Standard::Fmi2, '8') if interface == Interface::CoSimulation => true,
        _ => panic!("no condition {mark} in the {:?} tables", d.standard),
    }
}

/// What the standard expects of `function` called in `state` of an `interface` instance, naming
/// `v` (or no variable), before any deviation.
pub fn standard(
    d: &Description,
    interface: Interface,
    state: State,
    function: &str,
    v: Option<&Variable>,
) -> Expectation {
    let t = table(d.standard, interface);
    if state == State::Fatal {
        return refused("Fatal: no function may be called any more");
    }
    let Some(cell) = t.cell(function, state) else {
        return refused(format!("{function} is not a function of {} ({})", interface.name(), t.source()));
    };
    if let Some(why) = not_offered(d, interface, function) {
        return refused(format!("{function} is not offered: {why}"));
    }
    let here = format!("{function} in {} ({})", state.name(d.standard), t.source());
    match (cell, v) {
        (Cell::No, _) => refused(format!("{here}: not allowed")),
        (Cell::Yes, _) => allowed(format!("{here}: allowed")),
        // A condition on the FMU, not on a variable.
        (Cell::If('8'), _) if d.standard == Standard::Fmi2 && interface == Interface::ModelExchange => {
            if d.state_count() == 0 {
                allowed(format!("{here}: {}", t.meaning('8')))
            } else {
                refused(format!("{here}: {}, and this FMU has continuous states", t.meaning('8')))
            }
        }
        // A call naming no variable breaks no condition on variables.
        (Cell::If(m), None) => allowed(format!("{here}: allowed {} (no variable named)", t.meaning(m))),
        (Cell::If(m), Some(v)) if condition(d, interface, m, v) => {
            allowed(format!("{here}: '{}' meets condition {m}: {}", v.name, t.meaning(m)))
        }
        (Cell::If(m), Some(v)) => {
            refused(format!("{here}: '{}' does not meet condition {m}: {}", v.name, t.meaning(m)))
        }
    }
}

/// [`standard`], then the first of `deviations` that covers the call.
pub fn expected(
    d: &Description,
    interface: Interface,
    state: State,
    function: &str,
    v: Option<&Variable>,
    deviations: &[Deviation],
) -> Expectation {
    let e = standard(d, interface, state, function, v);
    match deviations.iter().find(|dev| dev.covers(d, interface, state, function, v)) {
        Some(dev) if dev.verdict != e.verdict => {
            Expectation { verdict: dev.verdict, why: format!("deviation: {} (the standard: {})", dev.why, e.why) }
        }
        _ => e,
    }
}
