//! The FMI 3.0 modelDescription.xml of a model, from the same variable table as FMI 2.0's: typed
//! variable elements (`Float64`, `Int32`, `Boolean`, `String`, `Enumeration`), the independent
//! variable `time` the layer keeps, `EnumerationType`s, and a ModelStructure whose dependencies
//! are value references.

use serde::Serialize;

use super::entry::DIALECT;
use crate::capabilities::{self as caps, Attributes, Capabilities};
use crate::model::{Causality, ModelInfo, Name, VarType, Variable, is_initial_unknown};
use crate::model::{TIME_NAME, TIME_VR};
use crate::xml::{Bounds, Common, Document, Enumerated, Interface, ItemXml, StateRole, to_text};

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "$value")]
    types: Vec<TypeXml<'a>>,
}

#[derive(Serialize)]
enum TypeXml<'a> {
    /// The unit (and display unit) of Float64 variables, which refer to it by `declaredType`.
    Float64Type {
        #[serde(rename = "@name")]
        name: String,
        #[serde(rename = "@unit")]
        unit: &'a str,
        #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
        display_unit: Option<&'static str>,
    },
    EnumerationType {
        #[serde(rename = "@name")]
        name: &'a str,
        #[serde(rename = "Item")]
        items: Vec<ItemXml<'a>>,
    },
}

/// The name of the Float64Type of a unit and display unit: FMI 3.0 Float64 variables carry their
/// units through a declared type, which every importer reads (some reject `unit` on a variable).
fn unit_type(unit: &str, display_unit: Option<&str>) -> String {
    display_unit.map_or_else(|| unit.to_owned(), |d| format!("{unit}, shown in {d}"))
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "$value")]
    variables: Vec<VariableXml<'a>>,
}

#[derive(Serialize)]
struct StartXml {
    #[serde(rename = "@value")]
    value: String,
}

#[derive(Serialize)]
enum VariableXml<'a> {
    Float64 {
        #[serde(flatten)]
        common: Common<'a>,
        /// The Float64Type of its unit ([`unit_type`]).
        #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
        declared_type: Option<String>,
        #[serde(flatten)]
        bounds: Bounds<f64>,
        /// A derivative names its state by the state's value reference.
        #[serde(flatten)]
        role: StateRole<u32>,
    },
    Int32 {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(flatten)]
        bounds: Bounds<i32>,
    },
    Boolean {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    String {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(rename = "Start", skip_serializing_if = "Option::is_none")]
        start: Option<StartXml>,
    },
    Enumeration {
        #[serde(flatten)]
        common: Common<'a>,
        #[serde(flatten)]
        enumerated: Enumerated<'a>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "$value")]
    unknowns: Vec<UnknownXml>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    vr: u32,
    /// Space-separated value references; an empty string means "depends on none".
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

#[derive(Serialize)]
enum UnknownXml {
    Output(Unknown),
    ContinuousStateDerivative(Unknown),
    InitialUnknown(Unknown),
    EventIndicator(Unknown),
}

/// The value references of the variables `names` (checked to exist by the table check), sorted.
fn references<M>(vars: &[Variable<M>], names: &Option<Vec<Name>>) -> Option<String> {
    names.as_ref().map(|names| {
        let mut vrs: Vec<u32> =
            names.iter().map(|name| vars.iter().find(|v| v.name == *name).expect("checked").vr).collect();
        vrs.sort_unstable();
        vrs.iter().map(|vr| vr.to_string()).collect::<Vec<_>>().join(" ")
    })
}

fn variable<'a, M>(vars: &'a [Variable<M>], v: &'a Variable<M>, model_exchange: bool) -> VariableXml<'a> {
    let common = Common::of(v);
    match &v.ty {
        VarType::Real { unit, display_unit, min, max, start } => VariableXml::Float64 {
            common,
            declared_type: unit.as_deref().map(|u| unit_type(u, *display_unit)),
            bounds: Bounds::of(min, max, start),
            role: StateRole::of(vars, v, model_exchange, |_, s| s.vr),
        },
        VarType::Integer { min, max, start } => VariableXml::Int32 { common, bounds: Bounds::of(min, max, start) },
        VarType::Boolean { start } => VariableXml::Boolean { common, start: *start },
        VarType::String { start } => {
            VariableXml::String { common, start: start.clone().map(|value| StartXml { value }) }
        }
        VarType::Enumeration { type_name, start, .. } => {
            VariableXml::Enumeration { common, enumerated: Enumerated { declared_type: type_name, start: *start } }
        }
    }
}

pub(crate) fn render<M>(
    info: &ModelInfo,
    vars: &[Variable<M>],
    token: &str,
    capabilities: &Capabilities,
    generation_tool: &'static str,
) -> String {
    let model_exchange = capabilities.model_exchange.is_some();
    let directional = capabilities.directional_derivative;
    // The attributes both interfaces have, then Co-Simulation's own, in the schema's order.
    let interface = |co_simulation: bool| Interface {
        model_identifier: &info.model_identifier,
        capabilities: Attributes::new(&DIALECT)
            .with(true, &caps::NEEDS_EXECUTION_TOOL)
            .with(true, &caps::ONLY_ONCE_PER_PROCESS)
            .with(true, &caps::GET_AND_SET_STATE)
            .with(true, &caps::SERIALIZE_STATE)
            .with_value(&caps::DIRECTIONAL_DERIVATIVES, directional)
            .with_value(&caps::ADJOINT_DERIVATIVES, directional)
            .with(!co_simulation, &caps::NEEDS_COMPLETED_INTEGRATOR_STEP)
            .with(co_simulation, &caps::VARIABLE_STEP)
            .with(co_simulation, &caps::MAX_OUTPUT_DERIVATIVE_ORDER)
            .with(co_simulation, &caps::INTERMEDIATE_UPDATE)
            .with(co_simulation, &caps::EARLY_RETURN)
            .with(co_simulation, &caps::HAS_EVENT_MODE),
    };
    let mut types: Vec<TypeXml> = vec![];
    for v in vars {
        if let VarType::Real { unit: Some(unit), display_unit, .. } = &v.ty {
            let name = unit_type(unit, *display_unit);
            if !types.iter().any(|t| matches!(t, TypeXml::Float64Type { name: n, .. } if *n == name)) {
                types.push(TypeXml::Float64Type { name, unit, display_unit: *display_unit });
            }
        }
    }
    types.extend(vars.iter().filter_map(|v| match &v.ty {
        VarType::Enumeration { type_name, items, .. } => {
            Some(TypeXml::EnumerationType { name: type_name, items: ItemXml::all(items) })
        }
        _ => None,
    }));
    let time = VariableXml::Float64 {
        common: Common {
            name: TIME_NAME,
            vr: TIME_VR,
            description: "Simulation time",
            causality: "independent",
            variability: "continuous",
            initial: None,
        },
        declared_type: None,
        bounds: Bounds { min: None, max: None, start: None },
        role: StateRole { derivative: None, reinit: None },
    };
    let unknown = |v: &Variable<M>, dependencies: &Option<Vec<Name>>| Unknown {
        vr: v.vr,
        dependencies: references(vars, dependencies),
    };
    let mut structure: Vec<UnknownXml> = vec![];
    structure.extend(
        vars.iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| UnknownXml::Output(unknown(v, &v.output_dependencies))),
    );
    if model_exchange {
        structure.extend(
            vars.iter()
                .filter(|v| v.derivative_of.is_some())
                .map(|v| UnknownXml::ContinuousStateDerivative(unknown(v, &v.output_dependencies))),
        );
    }
    structure.extend(
        vars.iter()
            .filter(|v| is_initial_unknown(vars, v))
            .map(|v| UnknownXml::InitialUnknown(unknown(v, &v.initial_dependencies))),
    );
    if model_exchange {
        structure.extend(
            vars.iter()
                .filter(|v| v.event_indicator)
                .map(|v| UnknownXml::EventIndicator(unknown(v, &v.output_dependencies))),
        );
    }
    let variables = ModelVariables {
        variables: std::iter::once(time).chain(vars.iter().map(|v| variable(vars, v, model_exchange))).collect(),
    };
    let types = (!types.is_empty()).then_some(TypeDefinitions { types });
    let structure = ModelStructure { unknowns: structure };
    let mut md =
        Document::new("3.0", info, vars, generation_tool, interface, model_exchange, types, variables, structure);
    md.instantiation_token = Some(token);
    to_text(md)
}
