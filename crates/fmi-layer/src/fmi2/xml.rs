//! The FMI 2.0 modelDescription.xml of a model: ScalarVariables, SimpleTypes for the
//! Enumerations, and a ModelStructure whose dependencies are 1-based variable indices.

use serde::Serialize;

use super::entry::DIALECT;
use crate::capabilities::{self as caps, Attributes, Capabilities};
use crate::model::{Causality, ModelInfo, Name, VarType, Variable, is_initial_unknown};
use crate::xml::{Bounds, Common, Document, Enumerated, GENERATION_TOOL, Interface, ItemXml, StateRole, to_text};

#[derive(Serialize)]
struct TypeDefinitions<'a> {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType<'a>>,
}

#[derive(Serialize)]
struct SimpleType<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationType<'a>,
}

#[derive(Serialize)]
struct EnumerationType<'a> {
    #[serde(rename = "Item")]
    items: Vec<ItemXml<'a>>,
}

#[derive(Serialize)]
struct ModelVariables<'a> {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable<'a>>,
}

#[derive(Serialize)]
struct ScalarVariable<'a> {
    #[serde(flatten)]
    common: Common<'a>,
    #[serde(rename = "$value")]
    ty: TypeXml<'a>,
}

#[derive(Serialize)]
enum TypeXml<'a> {
    Real {
        #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
        unit: Option<&'a str>,
        #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
        display_unit: Option<&'static str>,
        #[serde(flatten)]
        bounds: Bounds<f64>,
        /// A derivative names its state by the state's 1-based index.
        #[serde(flatten)]
        role: StateRole<usize>,
    },
    Integer {
        #[serde(flatten)]
        bounds: Bounds<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    },
    String {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
        start: Option<String>,
    },
    Enumeration {
        #[serde(flatten)]
        enumerated: Enumerated<'a>,
    },
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Option::is_none")]
    outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives", skip_serializing_if = "Option::is_none")]
    derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Option::is_none")]
    initial_unknowns: Option<Unknowns>,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    /// Space-separated 1-based indices; an empty string means "depends on none".
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
}

/// The 1-based index of the variable `name` (checked to exist by the table check).
fn position<M>(vars: &[Variable<M>], name: &str) -> usize {
    vars.iter().position(|v| v.name == name).expect("checked") + 1
}

fn indices<M>(vars: &[Variable<M>], names: &Option<Vec<Name>>) -> Option<String> {
    names.as_ref().map(|names| {
        let mut idx: Vec<usize> = names.iter().map(|name| position(vars, name)).collect();
        idx.sort_unstable();
        idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
    })
}

pub(crate) fn render<M>(info: &ModelInfo, vars: &[Variable<M>], guid: String, capabilities: &Capabilities) -> String {
    let simple_types: Vec<_> = vars
        .iter()
        .filter_map(|v| match &v.ty {
            VarType::Enumeration { type_name, items, .. } => {
                Some(SimpleType { name: type_name, enumeration: EnumerationType { items: ItemXml::all(items) } })
            }
            _ => None,
        })
        .collect();
    let outputs: Vec<Unknown> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| Unknown { index: i + 1, dependencies: indices(vars, &v.output_dependencies) })
        .collect();
    let derivatives: Vec<Unknown> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.derivative_of.is_some())
        .map(|(i, v)| Unknown { index: i + 1, dependencies: indices(vars, &v.output_dependencies) })
        .collect();
    let initial_unknowns: Vec<Unknown> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| is_initial_unknown(vars, v))
        .map(|(i, v)| Unknown { index: i + 1, dependencies: indices(vars, &v.initial_dependencies) })
        .collect();
    // The attributes both interfaces have, in the schema's order around each interface's own.
    let interface = |co_simulation: bool| Interface {
        model_identifier: &info.model_identifier,
        capabilities: Attributes::new(&DIALECT)
            .with(true, &caps::NEEDS_EXECUTION_TOOL)
            .with(!co_simulation, &caps::COMPLETED_INTEGRATOR_STEP_NOT_NEEDED)
            .with(co_simulation, &caps::VARIABLE_STEP)
            .with(co_simulation, &caps::INTERPOLATE_INPUTS)
            .with(co_simulation, &caps::MAX_OUTPUT_DERIVATIVE_ORDER)
            .with(co_simulation, &caps::RUN_ASYNCHRONOUSLY)
            .with(true, &caps::ONLY_ONCE_PER_PROCESS)
            .with(true, &caps::NO_MEMORY_MANAGEMENT)
            .with(true, &caps::GET_AND_SET_STATE)
            .with(true, &caps::SERIALIZE_STATE)
            .with_value(&caps::DIRECTIONAL_DERIVATIVES, capabilities.directional_derivative),
    };
    let model_exchange = capabilities.model_exchange.is_some();
    let variables = ModelVariables {
        variables: vars
            .iter()
            .map(|v| ScalarVariable {
                common: Common::of(v),
                ty: match &v.ty {
                    VarType::Real { unit, display_unit, min, max, start } => TypeXml::Real {
                        unit: unit.as_deref(),
                        display_unit: *display_unit,
                        bounds: Bounds::of(min, max, start),
                        role: StateRole::of(vars, v, model_exchange, |i, _| i + 1),
                    },
                    VarType::Integer { min, max, start } => TypeXml::Integer { bounds: Bounds::of(min, max, start) },
                    VarType::Boolean { start } => TypeXml::Boolean { start: *start },
                    VarType::String { start } => TypeXml::String { start: start.clone() },
                    VarType::Enumeration { type_name, start, .. } => {
                        TypeXml::Enumeration { enumerated: Enumerated { declared_type: type_name, start: *start } }
                    }
                },
            })
            .collect(),
    };
    let structure = ModelStructure {
        outputs: (!outputs.is_empty()).then_some(Unknowns { unknowns: outputs }),
        derivatives: (!derivatives.is_empty()).then_some(Unknowns { unknowns: derivatives }),
        initial_unknowns: (!initial_unknowns.is_empty()).then_some(Unknowns { unknowns: initial_unknowns }),
    };
    let types = (!simple_types.is_empty()).then_some(TypeDefinitions { types: simple_types });
    let mut md =
        Document::new("2.0", info, vars, GENERATION_TOOL, interface, model_exchange, types, variables, structure);
    md.guid = Some(&guid);
    md.event_indicators = Some(capabilities.model_exchange.unwrap_or(0));
    to_text(md)
}
