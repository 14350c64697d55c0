//! What every FMU of the layer can and cannot do, once: both model-description writers declare
//! these values, and the functions of what an FMU does not do refuse with the reason given here.
//! What depends on the model (Model Exchange, directional derivatives, the event indicators) is
//! [`Capabilities::of`].

use crate::dialect::Dialect;
use crate::model::{Model, Variable};

/// A capability attribute of `<CoSimulation>` / `<ModelExchange>`, its value for every FMU of the
/// layer, and what follows from that value for a caller.
#[derive(Clone, Copy, Debug)]
pub struct Attribute<T> {
    /// The attribute's name in FMI 2.0 (`None`: FMI 3.0 only).
    pub fmi2: Option<&'static str>,
    /// The attribute's name in FMI 3.0 (`None`: FMI 2.0 only).
    pub fmi3: Option<&'static str>,
    pub value: T,
    /// What the value means for a caller, said in a refusal.
    pub consequence: &'static str,
}

impl<T: std::fmt::Display> Attribute<T> {
    /// Why a call that needs the other value is refused, in the attribute names of the caller's
    /// standard: "canInterpolateInputs is false; ...".
    pub fn refusal(&self, dialect: &Dialect) -> String {
        let name = (dialect.attribute_name)(self.fmi2, self.fmi3).or(self.fmi2).or(self.fmi3);
        format!("{} is {}; {}", name.unwrap_or_default(), self.value, self.consequence)
    }
}

const fn both<T>(name: &'static str, value: T, consequence: &'static str) -> Attribute<T> {
    Attribute { fmi2: Some(name), fmi3: Some(name), value, consequence }
}

/// An attribute the two standards spell differently.
const fn spelt<T>(fmi2: &'static str, fmi3: &'static str, value: T, consequence: &'static str) -> Attribute<T> {
    Attribute { fmi2: Some(fmi2), fmi3: Some(fmi3), value, consequence }
}

const fn fmi2_only<T>(name: &'static str, value: T, consequence: &'static str) -> Attribute<T> {
    Attribute { fmi2: Some(name), fmi3: None, value, consequence }
}

const fn fmi3_only<T>(name: &'static str, value: T, consequence: &'static str) -> Attribute<T> {
    Attribute { fmi2: None, fmi3: Some(name), value, consequence }
}

pub const NEEDS_EXECUTION_TOOL: Attribute<bool> = both("needsExecutionTool", false, "the FMU runs on its own");
pub const ONLY_ONCE_PER_PROCESS: Attribute<bool> =
    both("canBeInstantiatedOnlyOncePerProcess", false, "instances are independent");
pub const GET_AND_SET_STATE: Attribute<bool> =
    spelt("canGetAndSetFMUstate", "canGetAndSetFMUState", true, "FMU states can be saved and restored");
pub const SERIALIZE_STATE: Attribute<bool> =
    spelt("canSerializeFMUstate", "canSerializeFMUState", true, "FMU states can be serialized");
pub const NO_MEMORY_MANAGEMENT: Attribute<bool> =
    fmi2_only("canNotUseMemoryManagementFunctions", true, "the FMU allocates its own memory");
pub const VARIABLE_STEP: Attribute<bool> =
    both("canHandleVariableCommunicationStepSize", true, "each step may have its own size");
pub const MAX_OUTPUT_DERIVATIVE_ORDER: Attribute<u32> =
    both("maxOutputDerivativeOrder", 0, "the FMU provides no output derivatives");
pub const INTERPOLATE_INPUTS: Attribute<bool> =
    fmi2_only("canInterpolateInputs", false, "inputs are held constant over a step");
pub const RUN_ASYNCHRONOUSLY: Attribute<bool> =
    fmi2_only("canRunAsynchronuously", false, "fmi2DoStep always completes before it returns");
/// Model Exchange: the integrator need not call CompletedIntegratorStep (FMI 3.0 states it the
/// other way round, [`NEEDS_COMPLETED_INTEGRATOR_STEP`]).
pub const COMPLETED_INTEGRATOR_STEP_NOT_NEEDED: Attribute<bool> =
    fmi2_only("completedIntegratorStepNotNeeded", true, "completed integrator steps need not be reported");
pub const NEEDS_COMPLETED_INTEGRATOR_STEP: Attribute<bool> = fmi3_only(
    "needsCompletedIntegratorStep",
    !COMPLETED_INTEGRATOR_STEP_NOT_NEEDED.value,
    COMPLETED_INTEGRATOR_STEP_NOT_NEEDED.consequence,
);
pub const INTERMEDIATE_UPDATE: Attribute<bool> =
    fmi3_only("providesIntermediateUpdate", false, "the FMU calls no intermediate update");
pub const EARLY_RETURN: Attribute<bool> =
    fmi3_only("mightReturnEarlyFromDoStep", false, "fmi3DoStep always completes the step");
pub const HAS_EVENT_MODE: Attribute<bool> =
    fmi3_only("hasEventMode", false, "Co-Simulation has no Event Mode: fmi3ExitInitializationMode enters Step Mode");
/// Not written (its default is false) but refused by its function.
pub const EVALUATE_DISCRETE_STATES: Attribute<bool> =
    fmi3_only("providesEvaluateDiscreteStates", false, "discrete states change only in Event Mode");

/// Of a model without directional derivatives (for one with them the value is true): what its
/// refusal says. FMI 3.0 names the adjoint ones apart ([`ADJOINT_DERIVATIVES`]).
pub const DIRECTIONAL_DERIVATIVES: Attribute<bool> =
    spelt("providesDirectionalDerivative", "providesDirectionalDerivatives", false, "the model has no Jacobian");
pub const ADJOINT_DERIVATIVES: Attribute<bool> =
    fmi3_only("providesAdjointDerivatives", false, "the model has no Jacobian");

/// The capability attributes of one `<CoSimulation>` or `<ModelExchange>` element under the names
/// of the writer's standard, in the order the writer adds them (its schema's).
pub(crate) struct Attributes {
    dialect: &'static Dialect,
    written: Vec<(String, String)>,
}

impl Attributes {
    pub(crate) fn new(dialect: &'static Dialect) -> Self {
        Self { dialect, written: Vec::new() }
    }

    /// Adds `attribute` with its value for every FMU of the layer, where `present` (an attribute
    /// of the other interface is left out).
    pub(crate) fn with<T: std::fmt::Display + Copy>(self, present: bool, attribute: &Attribute<T>) -> Self {
        if present { self.with_value(attribute, attribute.value) } else { self }
    }

    /// Adds `attribute` with the value the model gives it.
    pub(crate) fn with_value<T: std::fmt::Display>(mut self, attribute: &Attribute<T>, value: T) -> Self {
        let name = (self.dialect.attribute_name)(attribute.fmi2, attribute.fmi3).expect("an attribute of the standard");
        self.written.push((format!("@{name}"), value.to_string()));
        self
    }
}

impl serde::Serialize for Attributes {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.written.len()))?;
        for (name, value) in &self.written {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// What the model provides beyond Co-Simulation, as the XML declares it.
pub(crate) struct Capabilities {
    pub(crate) directional_derivative: bool,
    /// Model Exchange, with its number of event indicators.
    pub(crate) model_exchange: Option<usize>,
}

impl Capabilities {
    pub(crate) fn of<M: Model>(vars: &[Variable<M>]) -> Self {
        Self {
            directional_derivative: M::provides_directional_derivative(),
            model_exchange: M::provides_model_exchange().then(|| vars.iter().filter(|v| v.event_indicator).count()),
        }
    }
}
