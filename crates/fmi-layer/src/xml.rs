//! modelDescription.xml written from the model's variable table with serde and quick-xml.
//!
//! The GUID is a name-based UUID (v5) of the description written with an empty GUID: it changes
//! whenever anything in the interface changes, and the binary computes the same value from the
//! same table, so a stale modelDescription.xml is caught at fmi2Instantiate.

use serde::Serialize;

use crate::log::LAYER_CATEGORIES;
use crate::model::{
    BaseType, Causality, EnumItem, Initial, ModelInfo, VarType, Variability, Variable, is_item_value, is_state,
};

pub(crate) const GENERATION_TOOL: &str = concat!("fmi-layer ", env!("CARGO_PKG_VERSION"));
/// Namespace of the name-based GUIDs of this layer's FMUs.
pub(crate) const GUID_NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x6f0e_5a1c_9b3d_4e27_a8c4_2d1f_7b60_e913);

#[derive(Serialize)]
pub(crate) struct UnitDefinitions<'a> {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml<'a>>,
}

#[derive(Serialize)]
pub(crate) struct UnitXml<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    base: Option<BaseUnitXml>,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    display: Vec<DisplayUnitXml>,
}

#[derive(Serialize)]
pub(crate) struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

pub(crate) fn is_zero(v: &i32) -> bool {
    *v == 0
}

#[derive(Serialize)]
pub(crate) struct DisplayUnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: f64,
    #[serde(rename = "@offset", skip_serializing_if = "is_zero_f64")]
    offset: f64,
}

pub(crate) fn is_zero_f64(v: &f64) -> bool {
    *v == 0.0
}

#[derive(Serialize)]
pub(crate) struct ItemXml<'a> {
    #[serde(rename = "@name")]
    pub(crate) name: &'a str,
    #[serde(rename = "@value")]
    pub(crate) value: i32,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub(crate) description: &'a str,
}

impl<'a> ItemXml<'a> {
    /// The items of an enumeration, valued 0 .. n - 1 in order.
    pub(crate) fn all(items: &'a [EnumItem]) -> Vec<Self> {
        let item = |(value, item): (usize, &'a EnumItem)| ItemXml {
            name: &item.name,
            value: value as i32,
            description: &item.description,
        };
        items.iter().enumerate().map(item).collect()
    }
}

#[derive(Serialize)]
pub(crate) struct LogCategories<'a> {
    #[serde(rename = "Category")]
    categories: Vec<Category<'a>>,
}

#[derive(Serialize)]
pub(crate) struct Category<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperimentXml {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime", skip_serializing_if = "Option::is_none")]
    stop_time: Option<f64>,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

/// Why `text` cannot stand in a model description as it is, if it cannot. XML 1.0 holds no
/// control character but tab, line feed and carriage return, and neither U+FFFE nor U+FFFF; and a
/// parser hands an attribute's tab, line feed and carriage return to the importer as spaces
/// (attribute-value normalization), so those are refused too: what an importer reads is what the
/// model declared, character for character.
pub fn text_problem(text: &str) -> Option<String> {
    let (at, c) = text.char_indices().find(|&(_, c)| c.is_control() || c == '\u{FFFE}' || c == '\u{FFFF}')?;
    let position = text[..at].chars().count() + 1;
    Some(format!(
        "holds U+{:04X} at character {position}, which a model description cannot carry: control characters \
         (tabs and line breaks among them), U+FFFE and U+FFFF are not text of an XML attribute",
        c as u32
    ))
}

/// Checks the table for what the XML schema and FMI 2.0 forbid, so that a mistake in a model's
/// table fails its tests rather than an importer.
pub fn check_variable_table<M>(info: &ModelInfo, vars: &[Variable<M>]) -> Result<(), String> {
    // Borrowed, not copied: the check runs at every instantiation.
    fn texts<M>(v: &Variable<M>) -> Vec<(&'static str, &str)> {
        let mut texts = vec![("name", v.name.as_ref()), ("description", v.description.as_str())];
        match &v.ty {
            VarType::Real { unit, display_unit, .. } => {
                texts.extend(unit.as_deref().map(|u| ("unit", u)));
                texts.extend(display_unit.map(|d| ("display unit", d)));
            }
            VarType::String { start: Some(start) } => texts.push(("start", start)),
            VarType::Enumeration { type_name, items, .. } => {
                texts.push(("enumeration type", type_name));
                for item in items {
                    texts.push(("item", &item.name));
                    texts.push(("item description", &item.description));
                }
            }
            _ => {}
        }
        texts
    }
    let model_texts = [("modelIdentifier", info.model_identifier.as_ref()), ("description", info.description.as_ref())]
        .into_iter()
        .chain(info.units.iter().map(|u| ("unit", u.name.as_ref())))
        .chain(info.units.iter().flat_map(|u| u.display_units.iter().map(|d| ("display unit", d.0))));
    for (what, text) in model_texts {
        if let Some(problem) = text_problem(text) {
            return Err(format!("the model's {what} {text:?} {problem}"));
        }
    }
    let mut names = std::collections::HashSet::new();
    let mut vrs = std::collections::HashSet::new();
    let mut type_names = std::collections::HashSet::new();
    for v in vars {
        for (what, text) in texts(v) {
            if let Some(problem) = text_problem(text) {
                return Err(format!("'{}': its {what} {text:?} {problem}", v.name));
            }
        }
        if v.name.is_empty() {
            return Err("a variable has an empty name".into());
        }
        if v.name.as_ref() == crate::model::TIME_NAME {
            return Err(format!(
                "variable name '{}' is FMI 3.0's independent variable, which the layer declares itself",
                v.name
            ));
        }
        if !names.insert(&v.name) {
            return Err(format!("variable name '{}' is used twice", v.name));
        }
        if v.vr >= crate::model::TIME_VR {
            return Err(format!("'{}': value references from {} up are the layer's", v.name, crate::model::TIME_VR));
        }
        if !vrs.insert(v.vr) {
            return Err(format!("value reference {} is used twice ('{}')", v.vr, v.name));
        }
        if v.ty.base() != BaseType::Real && v.variability == Variability::Continuous {
            return Err(format!("'{}' is not Real and cannot be continuous", v.name));
        }
        let has_start = match &v.ty {
            VarType::Real { start, .. } => start.is_some(),
            VarType::Integer { start, .. } => start.is_some(),
            VarType::Boolean { start } => start.is_some(),
            VarType::String { start } => start.is_some(),
            VarType::Enumeration { start, .. } => start.is_some(),
        };
        let needs_start =
            v.causality == Causality::Input || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
        if needs_start != has_start {
            return Err(format!("'{}': a start value is required exactly for inputs and initial exact/approx", v.name));
        }
        if v.event_indicator {
            if v.ty.base() != BaseType::Real || v.variability != Variability::Continuous {
                return Err(format!("'{}': an event indicator must be a continuous Real", v.name));
            }
            for dep in v.output_dependencies.iter().flatten() {
                let known = vars.iter().find(|k| k.name == *dep);
                if !known.is_some_and(|k| k.causality == Causality::Input || is_state(vars, dep)) {
                    return Err(format!("'{}' depends on '{dep}', which is neither a state nor an input", v.name));
                }
            }
        }
        if let Some(of) = &v.derivative_of {
            let state = vars
                .iter()
                .find(|s| s.name == *of)
                .ok_or_else(|| format!("'{}' is the derivative of '{of}', which is not a variable", v.name))?;
            if state.ty.base() != BaseType::Real || state.variability != Variability::Continuous {
                return Err(format!("'{}': its state '{of}' must be a continuous Real", v.name));
            }
            if v.ty.base() != BaseType::Real || v.variability != Variability::Continuous {
                return Err(format!("'{}': a state derivative must be a continuous Real", v.name));
            }
            for dep in v.output_dependencies.iter().flatten() {
                let known = vars.iter().find(|k| k.name == *dep);
                if !known.is_some_and(|k| k.causality == Causality::Input || is_state(vars, dep)) {
                    return Err(format!("'{}' depends on '{dep}', which is neither a state nor an input", v.name));
                }
            }
        }
        if let VarType::Enumeration { type_name, items, start } = &v.ty {
            if items.is_empty() {
                return Err(format!("'{}': an enumeration needs at least one item", v.name));
            }
            if !type_names.insert(type_name.as_str()) {
                return Err(format!("'{}': the enumeration type {type_name} is declared twice", v.name));
            }
            let mut item_names = std::collections::HashSet::new();
            if let Some(dup) = items.iter().find(|i| !item_names.insert(i.name.as_str())) {
                return Err(format!("'{}': item '{}' appears twice", v.name, dup.name));
            }
            if let Some(s) = start.filter(|s| !is_item_value(items, *s)) {
                return Err(format!("'{}': start {s} is not an item's value", v.name));
            }
        }
        if let VarType::Real { unit: Some(u), display_unit, .. } = &v.ty {
            let unit = info
                .units
                .iter()
                .find(|x| x.name == *u)
                .ok_or_else(|| format!("'{}': unit '{u}' is not defined", v.name))?;
            if let Some(d) = display_unit
                && !unit.display_units.iter().any(|(n, _, _)| n == d)
            {
                return Err(format!("'{}': display unit '{d}' is not defined for unit '{u}'", v.name));
            }
        }
        for dep in v.output_dependencies.iter().flatten().chain(v.initial_dependencies.iter().flatten()) {
            if !vars.iter().any(|w| w.name == *dep) {
                return Err(format!("'{}' depends on '{dep}', which is not a variable", v.name));
            }
        }
        match v.access.base() {
            None => return Err(format!("'{}' is not bound to the model (Variable::bind or read)", v.name)),
            Some(b) if b != v.ty.base() => {
                return Err(format!("'{}' is {} but bound to {} accessors", v.name, v.ty.base().name(), b.name()));
            }
            Some(_) if v.is_settable() && !v.access.has_setter() => {
                return Err(format!("'{}' can be set by the host but has no setter", v.name));
            }
            Some(_) if is_state(vars, &v.name) && v.access.has_setter() => {
                return Err(format!(
                    "'{}' is a continuous state: the layer sets it through Model::set_continuous_states; use \
                     Variable::read",
                    v.name
                ));
            }
            Some(_) if !v.is_settable() && !v.takes_start_value() && v.access.has_setter() => {
                return Err(format!("'{}' cannot be set by the host but has a setter: use Variable::read", v.name));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// `<UnitDefinitions>` of the units some variable uses (the same in both standards).
pub(crate) fn unit_definitions<'a, M>(info: &'a ModelInfo, vars: &[Variable<M>]) -> Option<UnitDefinitions<'a>> {
    let used_units: Vec<_> = info
        .units
        .iter()
        .filter(|u| vars.iter().any(|v| matches!(&v.ty, VarType::Real { unit: Some(name), .. } if *name == u.name)))
        .map(|u| UnitXml {
            name: &u.name,
            base: u.base.map(|[kg, m, s, a, k, mol, cd, rad]| BaseUnitXml { kg, m, s, a, k, mol, cd, rad }),
            display: u
                .display_units
                .iter()
                .map(|&(name, factor, offset)| DisplayUnitXml { name, factor, offset })
                .collect(),
        })
        .collect();
    (!used_units.is_empty()).then_some(UnitDefinitions { units: used_units })
}

/// `<LogCategories>`: the layer's, then the model's.
pub(crate) fn log_categories(info: &ModelInfo) -> LogCategories<'_> {
    LogCategories {
        categories: LAYER_CATEGORIES
            .iter()
            .chain(&info.log_categories)
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

pub(crate) fn default_experiment(info: &ModelInfo) -> DefaultExperimentXml {
    let experiment = info.default_experiment;
    DefaultExperimentXml { start_time: 0.0, stop_time: experiment.stop_time, step_size: experiment.step_size }
}

/// The bounds and start value of a number, which FMI 2.0's Real and Integer elements and FMI 3.0's
/// Float64 and Int32 variables write alike.
#[derive(Serialize)]
pub(crate) struct Bounds<T> {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub(crate) min: Option<T>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub(crate) max: Option<T>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub(crate) start: Option<T>,
}

impl<T: Copy> Bounds<T> {
    pub(crate) fn of(min: &Option<T>, max: &Option<T>, start: &Option<T>) -> Self {
        Self { min: *min, max: *max, start: *start }
    }
}

/// What a continuous state and a state derivative add to a real variable: the derivative's state
/// (`S`: FMI 2.0 names it by its 1-based index, FMI 3.0 by its value reference) and a state's
/// `reinit` (Model Exchange: the FMU may reinitialize it at an event).
#[derive(Serialize)]
pub(crate) struct StateRole<S> {
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub(crate) derivative: Option<S>,
    #[serde(rename = "@reinit", skip_serializing_if = "Option::is_none")]
    pub(crate) reinit: Option<bool>,
}

impl<S> StateRole<S> {
    /// The role of `v` in `vars`, with `state_id` naming a derivative's state from its position in
    /// `vars` and the state itself.
    pub(crate) fn of<M>(
        vars: &[Variable<M>],
        v: &Variable<M>,
        model_exchange: bool,
        state_id: impl Fn(usize, &Variable<M>) -> S,
    ) -> Self {
        let state = |of: &crate::model::Name| {
            let i = vars.iter().position(|s| &s.name == of).expect("checked");
            state_id(i, &vars[i])
        };
        Self {
            derivative: v.derivative_of.as_ref().map(state),
            reinit: (model_exchange && is_state(vars, &v.name)).then_some(true),
        }
    }
}

/// An enumeration variable's type and start value, in both standards.
#[derive(Serialize)]
pub(crate) struct Enumerated<'a> {
    #[serde(rename = "@declaredType")]
    pub(crate) declared_type: &'a str,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub(crate) start: Option<i32>,
}

/// `<ModelExchange>` or `<CoSimulation>`: the model identifier and the capability attributes.
#[derive(Serialize)]
pub(crate) struct Interface<'a> {
    #[serde(rename = "@modelIdentifier")]
    pub(crate) model_identifier: &'a str,
    #[serde(flatten)]
    pub(crate) capabilities: crate::capabilities::Attributes,
}

/// The attributes every variable element has, in both standards.
#[derive(Serialize)]
pub(crate) struct Common<'a> {
    #[serde(rename = "@name")]
    pub(crate) name: &'a str,
    #[serde(rename = "@valueReference")]
    pub(crate) vr: u32,
    #[serde(rename = "@description", skip_serializing_if = "str::is_empty")]
    pub(crate) description: &'a str,
    #[serde(rename = "@causality")]
    pub(crate) causality: &'static str,
    #[serde(rename = "@variability")]
    pub(crate) variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub(crate) initial: Option<&'static str>,
}

impl<'a> Common<'a> {
    pub(crate) fn of<M>(v: &'a Variable<M>) -> Self {
        Self {
            name: &v.name,
            vr: v.vr,
            description: &v.description,
            causality: v.causality.name(),
            variability: v.variability.name(),
            initial: v.initial.map(Initial::name),
        }
    }
}

/// `<fmiModelDescription>` of either standard: the attributes and sections both have, in the
/// schemas' order, around each standard's own (the name of its token's attribute, FMI 2.0's
/// `numberOfEventIndicators`) and with its own element types: interfaces `I`, type definitions
/// `T`, model variables `V`, model structure `S`.
#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
pub(crate) struct Document<'a, I, T, V, S> {
    #[serde(rename = "@fmiVersion")]
    pub(crate) fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub(crate) model_name: &'a str,
    #[serde(rename = "@guid", skip_serializing_if = "Option::is_none")]
    pub(crate) guid: Option<&'a str>,
    #[serde(rename = "@instantiationToken", skip_serializing_if = "Option::is_none")]
    pub(crate) instantiation_token: Option<&'a str>,
    #[serde(rename = "@description")]
    pub(crate) description: &'a str,
    #[serde(rename = "@author")]
    pub(crate) author: &'a str,
    #[serde(rename = "@version")]
    pub(crate) version: &'a str,
    #[serde(rename = "@license")]
    pub(crate) license: &'a str,
    #[serde(rename = "@generationTool")]
    pub(crate) generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    pub(crate) naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators", skip_serializing_if = "Option::is_none")]
    pub(crate) event_indicators: Option<usize>,
    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    pub(crate) model_exchange: Option<I>,
    #[serde(rename = "CoSimulation")]
    pub(crate) co_simulation: I,
    #[serde(rename = "UnitDefinitions", skip_serializing_if = "Option::is_none")]
    pub(crate) unit_definitions: Option<UnitDefinitions<'a>>,
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    pub(crate) type_definitions: Option<T>,
    #[serde(rename = "LogCategories")]
    pub(crate) log_categories: LogCategories<'a>,
    #[serde(rename = "DefaultExperiment")]
    pub(crate) default_experiment: DefaultExperimentXml,
    #[serde(rename = "ModelVariables")]
    pub(crate) model_variables: V,
    #[serde(rename = "ModelStructure")]
    pub(crate) model_structure: S,
}

impl<'a, I, T, V, S> Document<'a, I, T, V, S> {
    /// The document of `info` with the sections of one standard; `guid` or `instantiation_token`
    /// and `event_indicators` are the caller's to set.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new<M>(
        fmi_version: &'static str,
        info: &'a ModelInfo,
        vars: &[Variable<M>],
        generation_tool: &'static str,
        interface: impl Fn(bool) -> I,
        model_exchange: bool,
        type_definitions: Option<T>,
        model_variables: V,
        model_structure: S,
    ) -> Self {
        Self {
            fmi_version,
            model_name: &info.model_identifier,
            guid: None,
            instantiation_token: None,
            description: &info.description,
            author: info.author,
            version: info.version,
            license: info.license,
            generation_tool,
            naming: "flat",
            event_indicators: None,
            model_exchange: model_exchange.then(|| interface(false)),
            co_simulation: interface(true),
            unit_definitions: unit_definitions(info, vars),
            type_definitions,
            log_categories: log_categories(info),
            default_experiment: default_experiment(info),
            model_variables,
            model_structure,
        }
    }
}

/// A model description as text, with the XML declaration.
pub(crate) fn to_text(md: impl Serialize) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser).expect("the model description serializes");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}
