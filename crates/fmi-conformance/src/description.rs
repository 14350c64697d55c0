//! What the rules need of a modelDescription.xml, read from the file itself (FMI 2.0 or 3.0): the
//! variables with their causality, variability and effective `initial`, the continuous states,
//! the initial unknowns, and the capability flags of each interface.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

use crate::standard::{Interface, Standard};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    StructuralParameter,
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// A variable's type as its get and set functions name it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Type {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Real,
    /// FMI 2.0 Integer, FMI 3.0 Int32.
    Integer,
    /// Read and written as FMI 2.0 Integer or FMI 3.0 Int64.
    Enumeration,
    Boolean,
    String,
    /// An FMI 3.0 type no function of [`crate::drive`] reads or writes per variable (Float32, ...).
    Other(String),
}

#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial` as the file declares it.
    pub declared_initial: Option<Initial>,
    pub start: Option<String>,
    /// The value reference of the state this variable is the derivative of.
    pub derivative_of: Option<u32>,
    pub reinit: bool,
}

/// The capability flags of one interface.
#[derive(Clone, Debug, Default)]
pub struct Capabilities {
    attributes: HashMap<String, String>,
}

impl Capabilities {
    /// A boolean attribute, false when absent (every FMI capability flag defaults to false).
    pub fn flag(&self, name: &str) -> bool {
        self.attributes.get(name).is_some_and(|v| v == "true")
    }

    pub fn number(&self, name: &str) -> i64 {
        self.attributes.get(name).and_then(|v| v.parse().ok()).unwrap_or(0)
    }
}

#[derive(Clone, Debug)]
pub struct Description {
    pub standard: Standard,
    /// FMI 2.0 guid, FMI 3.0 instantiationToken.
    pub token: String,
    pub model_identifier: String,
    pub interfaces: Vec<(Interface, Capabilities)>,
    pub variables: Vec<Variable>,
    /// Value references of the initial unknowns.
    pub initial_unknowns: Vec<u32>,
    pub event_indicators: usize,
}

fn attributes(e: &BytesStart) -> HashMap<String, String> {
    e.attributes()
        .filter_map(Result::ok)
        .map(|a| {
            let key = a.key.as_ref().to_owned();
            let value =
                a.normalized_value(quick_xml::XmlVersion::Explicit1_0).map(|v| v.into_owned()).unwrap_or_default();
            (key, value)
        })
        .collect()
}

/// A variable from the attributes of its element (`variable`: FMI 2.0's ScalarVariable, FMI 3.0's
/// typed element) and of its type (`typed`: FMI 2.0's type element, FMI 3.0's same element);
/// `default` is the variability it has when it declares none. Its derivative is resolved later.
fn variable(
    variable: &HashMap<String, String>,
    typed: &HashMap<String, String>,
    ty: Type,
    default: Variability,
) -> Result<Variable, String> {
    Ok(Variable {
        name: variable.get("name").cloned().unwrap_or_default(),
        vr: variable.get("valueReference").and_then(|v| v.parse().ok()).ok_or("a variable without vr")?,
        ty,
        causality: causality(variable.get("causality"))?,
        variability: variability(variable.get("variability"), default)?,
        declared_initial: initial(variable.get("initial"))?,
        start: typed.get("start").cloned(),
        derivative_of: None,
        reinit: typed.get("reinit").is_some_and(|v| v == "true"),
    })
}

fn causality(s: Option<&String>) -> Result<Causality, String> {
    Ok(match s.map(String::as_str).unwrap_or("local") {
        "structuralParameter" => Causality::StructuralParameter,
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => return Err(format!("unknown causality {other}")),
    })
}

fn variability(s: Option<&String>, default: Variability) -> Result<Variability, String> {
    Ok(match s.map(String::as_str) {
        None => default,
        Some("constant") => Variability::Constant,
        Some("fixed") => Variability::Fixed,
        Some("tunable") => Variability::Tunable,
        Some("discrete") => Variability::Discrete,
        Some("continuous") => Variability::Continuous,
        Some(other) => return Err(format!("unknown variability {other}")),
    })
}

fn initial(s: Option<&String>) -> Result<Option<Initial>, String> {
    Ok(match s.map(String::as_str) {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(other) => return Err(format!("unknown initial {other}")),
    })
}

fn fmi3_type(element: &str) -> Option<Type> {
    Some(match element {
        "Float64" => Type::Real,
        "Int32" => Type::Integer,
        "Enumeration" => Type::Enumeration,
        "Boolean" => Type::Boolean,
        "String" => Type::String,
        "Float32" | "Int8" | "UInt8" | "Int16" | "UInt16" | "UInt32" | "Int64" | "UInt64" | "Binary" | "Clock" => {
            Type::Other(element.to_owned())
        }
        _ => return None,
    })
}

impl Description {
    /// Reads a modelDescription.xml of FMI 2.0 or FMI 3.0.
    pub fn parse(xml: &str) -> Result<Self, String> {
        let mut reader = quick_xml::Reader::from_str(xml);
        let mut standard = None;
        let mut token = String::new();
        let mut model_identifier = String::new();
        let mut interfaces = Vec::new();
        let mut variables: Vec<Variable> = Vec::new();
        let mut event_indicators = 0;
        // FMI 2.0: the ScalarVariable being read, its derivative as a 1-based index.
        let mut scalar: Option<HashMap<String, String>> = None;
        let mut derivative_index: Vec<(usize, usize)> = Vec::new();
        let mut initial_unknowns = Vec::new();
        let mut section = String::new();
        let mut fmi3_derivatives: Vec<(usize, u32)> = Vec::new();
        loop {
            let event = reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))?;
            let (e, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    let name = e.name().as_ref().to_owned();
                    if name == "ScalarVariable" {
                        scalar = None;
                    }
                    if name == section {
                        section.clear();
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.name().as_ref().to_owned();
            let a = attributes(e);
            match name.as_str() {
                "fmiModelDescription" => {
                    let version = a.get("fmiVersion").cloned().unwrap_or_default();
                    standard = Some(if version.starts_with('3') { Standard::Fmi3 } else { Standard::Fmi2 });
                    token = a.get("guid").or_else(|| a.get("instantiationToken")).cloned().unwrap_or_default();
                    event_indicators = a.get("numberOfEventIndicators").and_then(|n| n.parse().ok()).unwrap_or(0);
                }
                "CoSimulation" | "ModelExchange" => {
                    let interface =
                        if name == "CoSimulation" { Interface::CoSimulation } else { Interface::ModelExchange };
                    model_identifier = a.get("modelIdentifier").cloned().unwrap_or_default();
                    interfaces.push((interface, Capabilities { attributes: a }));
                }
                "ModelVariables" | "ModelStructure" | "Outputs" | "Derivatives" | "InitialUnknowns" if !empty => {
                    section = name.clone();
                }
                "ScalarVariable" => scalar = Some(a),
                "Real" | "Integer" | "Boolean" | "String" | "Enumeration" if scalar.is_some() => {
                    let s = scalar.as_ref().expect("checked");
                    let ty = match name.as_str() {
                        "Real" => Type::Real,
                        "Integer" => Type::Integer,
                        "Boolean" => Type::Boolean,
                        "String" => Type::String,
                        _ => Type::Enumeration,
                    };
                    let default = if ty == Type::Real { Variability::Continuous } else { Variability::Discrete };
                    if let Some(d) = a.get("derivative").and_then(|d| d.parse().ok()) {
                        derivative_index.push((variables.len(), d));
                    }
                    variables.push(variable(s, &a, ty, default)?);
                }
                "Unknown" if section == "InitialUnknowns" => {
                    let index: usize = a.get("index").and_then(|i| i.parse().ok()).ok_or("Unknown without index")?;
                    let v = variables.get(index - 1).ok_or("InitialUnknowns index out of range")?;
                    initial_unknowns.push(v.vr);
                }
                "InitialUnknown" if section == "ModelStructure" => {
                    initial_unknowns.push(a.get("valueReference").and_then(|v| v.parse().ok()).ok_or("no vr")?);
                }
                "EventIndicator" if section == "ModelStructure" => event_indicators += 1,
                element if section == "ModelVariables" && standard == Some(Standard::Fmi3) => {
                    let Some(ty) = fmi3_type(element) else { continue };
                    let default = if matches!(ty, Type::Real) || element == "Float32" {
                        Variability::Continuous
                    } else {
                        Variability::Discrete
                    };
                    if let Some(d) = a.get("derivative").and_then(|d| d.parse().ok()) {
                        fmi3_derivatives.push((variables.len(), d));
                    }
                    variables.push(variable(&a, &a, ty, default)?);
                    if !empty {
                        // Skip the variable's children (Dimension, Item, ...).
                        reader.read_to_end(e.name()).map_err(|e| e.to_string())?;
                    }
                }
                _ => {}
            }
        }
        for (i, index) in derivative_index {
            let state = variables.get(index - 1).ok_or("derivative index out of range")?.vr;
            variables[i].derivative_of = Some(state);
        }
        for (i, vr) in fmi3_derivatives {
            variables[i].derivative_of = Some(vr);
        }
        Ok(Self {
            standard: standard.ok_or("no fmiModelDescription element")?,
            token,
            model_identifier,
            interfaces,
            variables,
            initial_unknowns,
            event_indicators,
        })
    }

    pub fn capabilities(&self, interface: Interface) -> Option<&Capabilities> {
        self.interfaces.iter().find(|(i, _)| *i == interface).map(|(_, c)| c)
    }

    /// `initial` as declared, or the default the standard's table gives for the variable's
    /// causality and variability (FMI 2.0 section 2.2.7; FMI 3.0 section 2.4.7.4).
    pub fn initial(&self, v: &Variable) -> Option<Initial> {
        if v.declared_initial.is_some() {
            return v.declared_initial;
        }
        use Causality as C;
        use Variability as V;
        match (v.causality, v.variability) {
            (C::Independent, _) => None,
            (C::Input, _) => (self.standard == Standard::Fmi3).then_some(Initial::Exact),
            (_, V::Constant) => Some(Initial::Exact),
            (C::Parameter | C::StructuralParameter, _) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// Whether `v` is a continuous state: some variable is declared its derivative.
    pub fn is_state(&self, v: &Variable) -> bool {
        self.variables.iter().any(|d| d.derivative_of == Some(v.vr))
    }

    pub fn state_count(&self) -> usize {
        self.variables.iter().filter(|v| v.derivative_of.is_some()).count()
    }

    pub fn is_initial_unknown(&self, v: &Variable) -> bool {
        self.initial_unknowns.contains(&v.vr)
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}
