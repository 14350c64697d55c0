//! What a model provides: its description, its variable table and its behaviour.

use std::path::PathBuf;
use std::sync::Arc;

use serde::{Serialize, de::DeserializeOwned};

use crate::log::Log;

/// An enumeration of the standard's vocabulary, each variant declared with the word the
/// modelDescription writes for it, so that the writer and the variable pages read one list.
macro_rules! vocabulary {
    ($(#[$meta:meta])* pub enum $name:ident { $($variant:ident = $word:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name { $($variant),+ }

        impl $name {
            /// The attribute value (or element name) of the modelDescription.
            pub fn name(self) -> &'static str {
                match self { $(Self::$variant => $word),+ }
            }
        }
    };
}

vocabulary! {
    /// Causality of a variable (the values both standards share).
    pub enum Causality {
        Parameter = "parameter", CalculatedParameter = "calculatedParameter", Input = "input", Output = "output",
        Local = "local",
    }
}

vocabulary! {
    /// Variability of a variable.
    pub enum Variability {
        Constant = "constant", Fixed = "fixed", Tunable = "tunable", Discrete = "discrete", Continuous = "continuous",
    }
}

vocabulary! {
    /// The `initial` attribute.
    pub enum Initial { Exact = "exact", Approx = "approx", Calculated = "calculated" }
}

/// The type of a variable with its type-specific attributes.
#[derive(Clone, Debug, PartialEq)]
pub enum VarType {
    Real {
        unit: Option<Name>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        start: Option<f64>,
    },
    Integer {
        min: Option<i32>,
        max: Option<i32>,
        start: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<String>,
    },
    /// An FMI 2.0 Enumeration: a `SimpleType` named `type_name` in TypeDefinitions whose items
    /// have the values 0, 1, ... in order; accessed as an Integer (fmi2Get/SetInteger).
    Enumeration {
        type_name: String,
        items: Vec<EnumItem>,
        start: Option<i32>,
    },
}

/// One item of an [`VarType::Enumeration`]: its name (what tools show) and what it means.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumItem {
    pub name: String,
    pub description: String,
}

/// Whether `value` is an item's value of an enumeration with `items` (0 .. items.len() - 1).
pub fn is_item_value(items: &[EnumItem], value: i32) -> bool {
    usize::try_from(value).is_ok_and(|v| v < items.len())
}

/// Whether the variable `name` is a continuous state: some variable is declared its derivative.
pub fn is_state<M>(vars: &[Variable<M>], name: &str) -> bool {
    vars.iter().any(|d| d.derivative_of.as_deref() == Some(name))
}

/// Whether `v` of the table `vars` is listed under ModelStructure/InitialUnknowns: outputs,
/// continuous states and state derivatives with initial = approx or calculated, and calculated
/// parameters (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8).
pub fn is_initial_unknown<M>(vars: &[Variable<M>], v: &Variable<M>) -> bool {
    ((v.causality == Causality::Output || v.derivative_of.is_some() || is_state(vars, &v.name))
        && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
        || v.causality == Causality::CalculatedParameter
}

vocabulary! {
    /// The four FMI 2.0 base types, as their elements are named, for value-reference look-ups.
    pub enum BaseType { Real = "Real", Integer = "Integer", Boolean = "Boolean", String = "String" }
}

impl VarType {
    /// A Real with an optional start value and no unit, display unit or bounds (set on the row:
    /// [`Variable::unit`], [`Variable::display_unit`] and [`Variable::real_range`]).
    pub fn real(start: Option<f64>) -> Self {
        Self::Real { unit: None, display_unit: None, min: None, max: None, start }
    }

    pub fn base(&self) -> BaseType {
        match self {
            Self::Real { .. } => BaseType::Real,
            Self::Integer { .. } | Self::Enumeration { .. } => BaseType::Integer,
            Self::Boolean { .. } => BaseType::Boolean,
            Self::String { .. } => BaseType::String,
        }
    }
}

/// How the layer reads a variable from the model.
pub type Getter<M, T> = Arc<dyn Fn(&M) -> T + Send + Sync>;
/// How the layer writes a variable into the model. It runs after the layer's checks (call
/// sequence, type, settability, finiteness, min and max), so it cannot fail.
pub type Setter<M, T> = Arc<dyn Fn(&mut M, T) + Send + Sync>;

/// A variable's access to the model, by base type.
pub enum Access<M> {
    /// Not bound yet: the table check refuses it.
    None,
    Real(Getter<M, f64>, Option<Setter<M, f64>>),
    Integer(Getter<M, i32>, Option<Setter<M, i32>>),
    Boolean(Getter<M, bool>, Option<Setter<M, bool>>),
    String(Getter<M, String>, Option<Setter<M, String>>),
}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        match self {
            Self::None => Self::None,
            Self::Real(g, s) => Self::Real(g.clone(), s.clone()),
            Self::Integer(g, s) => Self::Integer(g.clone(), s.clone()),
            Self::Boolean(g, s) => Self::Boolean(g.clone(), s.clone()),
            Self::String(g, s) => Self::String(g.clone(), s.clone()),
        }
    }
}

impl<M> Access<M> {
    /// The base type the accessors read and write, if bound.
    pub fn base(&self) -> Option<BaseType> {
        match self {
            Self::None => None,
            Self::Real(..) => Some(BaseType::Real),
            Self::Integer(..) => Some(BaseType::Integer),
            Self::Boolean(..) => Some(BaseType::Boolean),
            Self::String(..) => Some(BaseType::String),
        }
    }

    pub fn has_setter(&self) -> bool {
        match self {
            Self::None => false,
            Self::Real(_, s) => s.is_some(),
            Self::Integer(_, s) => s.is_some(),
            Self::Boolean(_, s) => s.is_some(),
            Self::String(_, s) => s.is_some(),
        }
    }
}

/// The four value types a variable can be bound to.
pub trait Value: Sized + 'static {
    fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M>;
}

macro_rules! value {
    ($t:ty, $variant:ident) => {
        impl Value for $t {
            fn access<M>(get: Getter<M, Self>, set: Option<Setter<M, Self>>) -> Access<M> {
                Access::$variant(get, set)
            }
        }
    };
}
value!(f64, Real);
value!(i32, Integer);
value!(bool, Boolean);
value!(String, String);

/// A variable's name: a literal, or text a model made (a packaged controller's plant signals).
pub type Name = std::borrow::Cow<'static, str>;

/// One row of the variable table of model `M`: everything modelDescription.xml says about a
/// variable, everything the layer needs to check a get or set, and how to read and write it.
pub struct Variable<M> {
    pub name: Name,
    /// Unique over all variables of the model, whatever their type.
    pub vr: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub ty: VarType,
    /// For outputs: the names of the inputs the output depends on directly (in the same
    /// communication point, without a doStep). `Some(vec![])` is "no direct feedthrough"; `None`
    /// declares a dependency on every input.
    pub output_dependencies: Option<Vec<Name>>,
    /// For initial unknowns: the names of the parameters and inputs the initial value is computed
    /// from. `None` declares a dependency on every known.
    pub initial_dependencies: Option<Vec<Name>>,
    /// For a state derivative: the continuous state it is the derivative of, by name. Its direct
    /// dependencies (states and inputs) are in `output_dependencies`.
    pub derivative_of: Option<Name>,
    /// An event indicator (Model Exchange): a state event is where its value changes sign. Its
    /// direct dependencies (states and inputs) are in `output_dependencies`.
    pub event_indicator: bool,
    pub access: Access<M>,
}

impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        Self {
            name: self.name.clone(),
            vr: self.vr,
            description: self.description.clone(),
            causality: self.causality,
            variability: self.variability,
            initial: self.initial,
            ty: self.ty.clone(),
            output_dependencies: self.output_dependencies.clone(),
            initial_dependencies: self.initial_dependencies.clone(),
            derivative_of: self.derivative_of.clone(),
            event_indicator: self.event_indicator,
            access: self.access.clone(),
        }
    }
}

impl<M> std::fmt::Debug for Variable<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Variable").field("name", &self.name).field("vr", &self.vr).field("ty", &self.ty).finish()
    }
}

impl<M> Variable<M> {
    fn new(
        name: impl Into<Name>,
        vr: u32,
        causality: Causality,
        variability: Variability,
        ty: VarType,
        description: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            vr,
            description: description.into(),
            causality,
            variability,
            initial: None,
            ty,
            output_dependencies: None,
            initial_dependencies: None,
            derivative_of: None,
            event_indicator: false,
            access: Access::None,
        }
    }

    fn parameter(name: impl Into<Name>, vr: u32, ty: VarType, description: impl Into<String>) -> Self {
        Self {
            initial: Some(Initial::Exact),
            ..Self::new(name, vr, Causality::Parameter, Variability::Fixed, ty, description)
        }
    }

    /// A fixed Real parameter with a start value; see [`Self::tunable`] and [`Self::unit`].
    pub fn real_parameter(name: impl Into<Name>, vr: u32, start: f64, description: impl Into<String>) -> Self {
        Self::parameter(name, vr, VarType::real(Some(start)), description)
    }

    pub fn integer_parameter(name: impl Into<Name>, vr: u32, start: i32, description: impl Into<String>) -> Self {
        Self::parameter(name, vr, VarType::Integer { min: None, max: None, start: Some(start) }, description)
    }

    pub fn boolean_parameter(name: impl Into<Name>, vr: u32, start: bool, description: impl Into<String>) -> Self {
        Self::parameter(name, vr, VarType::Boolean { start: Some(start) }, description)
    }

    pub fn string_parameter(name: impl Into<Name>, vr: u32, start: &str, description: impl Into<String>) -> Self {
        Self::parameter(name, vr, VarType::String { start: Some(start.to_owned()) }, description)
    }

    /// A choice as an FMI Enumeration parameter: items (name, meaning) with the values 0 ..
    /// items.len() - 1, declared as the SimpleType named after the parameter (`stop_rule` ->
    /// `StopRule`); the layer refuses a value that is not an item's.
    pub fn enumeration_parameter(
        name: impl Into<Name>,
        vr: u32,
        start: i32,
        items: &[(&str, &str)],
        description: &str,
    ) -> Self {
        let name = name.into();
        let type_name = name.split('_').map(|w| w[..1].to_uppercase() + &w[1..]).collect::<String>();
        let items = items
            .iter()
            .map(|(item, meaning)| EnumItem { name: (*item).to_owned(), description: (*meaning).to_owned() })
            .collect();
        Self::parameter(name, vr, VarType::Enumeration { type_name, items, start: Some(start) }, description)
    }

    /// A continuous Real input with a start value.
    pub fn real_input(name: impl Into<Name>, vr: u32, start: f64, description: impl Into<String>) -> Self {
        Self::new(name, vr, Causality::Input, Variability::Continuous, VarType::real(Some(start)), description)
    }

    /// A Boolean input with a start value (discrete).
    pub fn boolean_input(name: impl Into<Name>, vr: u32, start: bool, description: impl Into<String>) -> Self {
        Self::new(
            name,
            vr,
            Causality::Input,
            Variability::Discrete,
            VarType::Boolean { start: Some(start) },
            description,
        )
    }

    /// The time derivative of the continuous state `of` (a local, continuous Real, computed from the
    /// current state and inputs): listed in ModelStructure's Derivatives and a row of the
    /// directional derivatives. Declare its direct dependencies with `depends_on_inputs`, naming
    /// states and inputs.
    pub fn state_derivative(
        name: impl Into<Name>,
        vr: u32,
        of: impl Into<Name>,
        description: impl Into<String>,
    ) -> Self {
        Self { derivative_of: Some(of.into()), ..Self::calculated_local(name, vr, description) }
    }

    /// An event indicator (a local, continuous Real computed from the states and inputs): under
    /// Model Exchange a state event is where it changes sign. Declare its direct dependencies with
    /// `depends_on_inputs`, naming states and inputs.
    pub fn event_indicator(name: impl Into<Name>, vr: u32, description: impl Into<String>) -> Self {
        Self { event_indicator: true, ..Self::calculated_local(name, vr, description) }
    }

    /// A local, continuous Real calculated from the states and inputs.
    fn calculated_local(name: impl Into<Name>, vr: u32, description: impl Into<String>) -> Self {
        Self {
            initial: Some(Initial::Calculated),
            ..Self::new(name, vr, Causality::Local, Variability::Continuous, VarType::real(None), description)
        }
    }

    /// A calculated output of the given variability.
    pub fn output(
        name: impl Into<Name>,
        vr: u32,
        variability: Variability,
        ty: VarType,
        description: impl Into<String>,
    ) -> Self {
        Self {
            initial: Some(Initial::Calculated),
            ..Self::new(name, vr, Causality::Output, variability, ty, description)
        }
    }

    pub fn real_output(
        name: impl Into<Name>,
        vr: u32,
        variability: Variability,
        description: impl Into<String>,
    ) -> Self {
        Self::output(name, vr, variability, VarType::real(None), description)
    }

    /// Reads and writes the variable through `get` and `set`, closures over the model.
    pub fn bind<T: Value>(
        mut self,
        get: impl Fn(&M) -> T + Send + Sync + 'static,
        set: impl Fn(&mut M, T) + Send + Sync + 'static,
    ) -> Self {
        self.access = T::access(Arc::new(get), Some(Arc::new(set)));
        self
    }

    /// Reads the variable through `get`; it cannot be set (outputs).
    pub fn read<T: Value>(mut self, get: impl Fn(&M) -> T + Send + Sync + 'static) -> Self {
        self.access = T::access(Arc::new(get), None);
        self
    }

    /// Changes a continuous variable to discrete (piecewise constant).
    pub fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// An output whose value up to the first step is its start value (`initial = "exact"`), so it is
    /// not an initial unknown. The start value must be set in its type.
    pub fn exact(mut self) -> Self {
        self.initial = Some(Initial::Exact);
        self
    }

    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// The unit of a Real variable (none unless given here), by name: a unit of the layer's table or
    /// one the model declares (a plant interface's).
    pub fn unit(mut self, name: Option<impl Into<Name>>) -> Self {
        if let VarType::Real { unit, .. } = &mut self.ty {
            *unit = name.map(Into::into);
        }
        self
    }

    pub fn display_unit(mut self, display: impl Into<Option<&'static str>>) -> Self {
        if let VarType::Real { display_unit, .. } = &mut self.ty {
            *display_unit = display.into().or(*display_unit);
        }
        self
    }

    /// Inclusive bounds for a Real variable; the layer rejects a set outside them.
    pub fn real_range(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        if let VarType::Real { min, max, .. } = &mut self.ty {
            (*min, *max) = (lo, hi);
        }
        self
    }

    /// Inclusive bounds for an Integer variable; the layer rejects a set outside them.
    pub fn integer_range(mut self, lo: Option<i32>, hi: Option<i32>) -> Self {
        if let VarType::Integer { min, max, .. } = &mut self.ty {
            (*min, *max) = (lo, hi);
        }
        self
    }

    /// Declares the direct (same-instant) dependencies of an output on inputs, by name.
    pub fn depends_on_inputs(mut self, names: &[&'static str]) -> Self {
        self.output_dependencies = Some(names.iter().map(|&n| Name::Borrowed(n)).collect());
        self
    }

    /// Declares what an initial unknown is computed from in Initialization Mode, by name.
    pub fn initially_from(mut self, names: &[&'static str]) -> Self {
        self.initial_dependencies = Some(names.iter().map(|&n| Name::Borrowed(n)).collect());
        self
    }

    /// Whether the host must be able to set this variable (inputs and parameters), so that it
    /// needs a setter.
    pub fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Parameter) && self.variability != Variability::Constant
    }

    /// Whether the variable takes a start value although the FMU computes it (an output or local
    /// with initial = exact or approx): it may have a setter, which the layer calls only before
    /// initialization ends; without one, such a set is refused.
    pub fn takes_start_value(&self) -> bool {
        matches!(self.causality, Causality::Output | Causality::Local)
            && self.variability != Variability::Constant
            && matches!(self.initial, Some(Initial::Exact | Initial::Approx))
    }

    /// A fixed parameter: set only before initialization ends.
    pub fn is_fixed_parameter(&self) -> bool {
        self.causality == Causality::Parameter && self.variability == Variability::Fixed
    }
}

/// The value reference of FMI 3.0's independent variable `time`, which the layer adds to every
/// model description (a model's own references stay below it).
pub const TIME_VR: u32 = 65_535;

/// The name of FMI 3.0's independent variable, which the layer declares in every FMI 3.0 model
/// description: no variable of a model may take it, or the description declares it twice.
pub const TIME_NAME: &str = "time";

/// The variables one get or set call names, already checked against the table: a view, so that
/// the model's hooks see them without an allocation on the per-step path.
pub struct Named<'a, M> {
    vars: &'a [Variable<M>],
    /// The index in `vars` of each value reference.
    by_vr: &'a [Option<u16>],
    vrs: &'a [u32],
}

impl<'a, M> Named<'a, M> {
    pub(crate) fn new(vars: &'a [Variable<M>], by_vr: &'a [Option<u16>], vrs: &'a [u32]) -> Self {
        Self { vars, by_vr, vrs }
    }

    pub fn iter(&self) -> impl Iterator<Item = &'a Variable<M>> + '_ {
        let (vars, by_vr) = (self.vars, self.by_vr);
        self.vrs.iter().filter_map(move |&vr| by_vr.get(vr as usize).copied().flatten().map(|i| &vars[i as usize]))
    }
}

/// A unit as in `<UnitDefinitions>`: SI base-unit exponents and optional display units.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: Name,
    /// Exponents of (kg, m, s, A, K, mol, cd, rad); `None` for a unit the model knows only by its
    /// name (a user's unit), declared without `<BaseUnit>`.
    pub base: Option<[i32; 8]>,
    /// (name, factor, offset): display value = factor * value + offset.
    pub display_units: Vec<(&'static str, f64, f64)>,
}

impl Unit {
    /// A unit with its exponents of (kg, m, s, A, K, mol, cd, rad).
    pub fn new(name: &'static str, base: [i32; 8]) -> Self {
        Self { name: name.into(), base: Some(base), display_units: vec![] }
    }

    /// A unit known only by its name: no base-unit exponents, no display units.
    pub fn named(name: impl Into<Name>) -> Self {
        Self { name: name.into(), base: None, display_units: vec![] }
    }

    /// Adds a display unit: display value = factor * value.
    pub fn display(mut self, name: &'static str, factor: f64) -> Self {
        self.display_units.push((name, factor, 0.0));
        self
    }
}

/// The fixed facts of a model for modelDescription.xml.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// modelName and modelIdentifier (the shared library's base name).
    pub model_identifier: Name,
    pub description: Name,
    pub version: &'static str,
    pub author: &'static str,
    pub license: &'static str,
    pub units: Vec<Unit>,
    /// Model-specific log categories (name, description), in addition to the layer's own.
    pub log_categories: Vec<(&'static str, &'static str)>,
    pub default_experiment: DefaultExperiment,
}

/// The model description's `<DefaultExperiment>`, which starts at 0: the communication step a
/// master should take and, where the model has one, how long a run lasts (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub step_size: f64,
    pub stop_time: Option<f64>,
}

/// What a model description says of a model: its description and its variable table, and what
/// else the declaration was made from.
pub struct Declaration<M> {
    pub info: ModelInfo,
    pub variables: Vec<Variable<M>>,
    /// The source an instance declares itself from, in a canonical form (a packaged FMU's interface
    /// file without its comments and layout), where it has one. It enters the GUID beside the
    /// descriptions ([`crate::description::guid_of`]), so that an edit of the source that the
    /// descriptions do not show (a scale, a failure bound) is refused at instantiation as well.
    pub source: Option<String>,
}

/// The GUID an instance must be instantiated with, from its declaration (`description::token`,
/// which the export macros hand to the front ends).
pub type Token<M> = fn(Option<&Declaration<M>>) -> String;

impl<M: Model> Declaration<M> {
    /// The build's own: [`Model::info`] and [`Model::variables`].
    pub fn of_build() -> Self {
        Self { info: M::info(), variables: M::variables(), source: None }
    }
}

/// Which FMI 2.0 interface an instance was instantiated for (fmi2Type).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interface {
    /// fmi2ModelExchange: the host integrates the continuous states with its own solver.
    ModelExchange,
    /// fmi2CoSimulation: the FMU integrates inside fmi2DoStep.
    #[default]
    CoSimulation,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Self::ModelExchange => "Model Exchange",
            Self::CoSimulation => "Co-Simulation",
        }
    }
}

/// What the host gave at instantiation.
#[derive(Clone, Debug, Default)]
pub struct InstantiateContext {
    pub instance_name: String,
    pub interface: Interface,
    /// The decoded `fmuResourceLocation`, when it named a local directory.
    pub resource_dir: Option<PathBuf>,
}

/// What [`Model::directional_derivative`] is asked for, once the layer has checked it: the
/// unknowns are state derivatives or Real outputs, the knowns continuous states or Real inputs,
/// and the seed is finite, one entry per known.
#[derive(Clone, Copy, Debug)]
pub struct DerivativeRequest<'a> {
    pub unknowns: &'a [u32],
    pub knowns: &'a [u32],
    pub seed: &'a [f64],
}

/// The experiment set up by fmi2SetupExperiment.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
}

/// How a step that could not be completed ends.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// fmi2Discard: the step was not taken, the model is unchanged, a shorter step may work.
    Discard(String),
    /// fmi2Error: the step was not taken and the model is unchanged, but the simulation cannot go on
    /// without a restored FMU state or a reset.
    Error(String),
}

/// What fmi2NewDiscreteStates reports after the model updated its discrete states at an event
/// (fmi2EventInfo without the flag of a further iteration, which the layer never needs: one
/// update reaches the event's fixed point).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventUpdate {
    /// The continuous states jumped (a reinitialization): the host must read them again.
    pub states_changed: bool,
    /// The next time event, if one is scheduled.
    pub next_event_time: Option<f64>,
}

/// A model behind the FMI layer. Its variable table binds every variable to a getter and every
/// settable one to a setter ([`Variable::bind`]); the layer has already checked the call sequence,
/// the value reference, the base type, whether the variable may be set now, and (for Reals)
/// finiteness and min/max before it calls them, so they are infallible.
///
/// The whole model state is the value of `Self`: the layer clones it for fmi2GetFMUstate and
/// serializes it with serde for fmi2SerializeFMUstate, so every field must be plain data.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The description of the build's own model description (and of every instance whose
    /// [`Model::declaration`] is `None`).
    fn info() -> ModelInfo;
    /// The build's own variable table.
    fn variables() -> Vec<Variable<Self>>;

    /// A model with every variable at its start value.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// The description and variable table of this instance, when it declares its own (from a
    /// file in its resources/) instead of the build's; `Err` refuses the instantiation with that
    /// message. The host's GUID must then be the GUID of this declaration
    /// (`description::guid_of`), so a model description and resources from different packagings
    /// are refused at instantiation.
    fn declaration(&self) -> Result<Option<Declaration<Self>>, String> {
        Ok(None)
    }

    /// The file this instance declares itself from, or would if it were there: a packaged FMU's
    /// source in its resources/ ([`Model::declaration`]). The message refusing a GUID names it
    /// where it is missing, since an instance without it declares the build's variables.
    fn declaration_source(&self) -> Option<PathBuf> {
        None
    }

    /// Whether a state restored from a blob was saved by an instance of the same declaration:
    /// the blob's GUID says so for blobs this FMU wrote; this checks the model's own record of it.
    fn same_declaration(&self, _restored: &Self) -> bool {
        true
    }

    /// Called after every accepted fmi2Set* call with the variables it set, once their setters ran:
    /// for what depends on several variables at once (rebuilding a plant from its parameters).
    fn after_set(&mut self, _set: Named<'_, Self>) {}

    /// Validates the parameters and computes the initial outputs. On error the instance stays in
    /// Initialization Mode, so the host can correct a parameter and try again.
    fn exit_initialization(&mut self, experiment: &Experiment, log: &Log) -> Result<(), String>;

    /// Called before the variables `read` are read in Step Complete: a model whose outputs depend
    /// directly on its inputs (declared in ModelStructure) computes them here from the inputs set
    /// at the current communication point. `Err` refuses the read with fmi2Error.
    fn evaluate_outputs(&mut self, _read: Named<'_, Self>, _log: &Log) -> Result<(), String> {
        Ok(())
    }

    /// Whether one communication step of `h` seconds is within the work this model allows a single
    /// call; checked by the layer before `do_step`. `Err` refuses the step with fmi2Error and no
    /// effect, so that no call can run unbounded work in its host (see [`work`]).
    fn check_step_work(&self, _h: f64) -> Result<(), String> {
        Ok(())
    }

    /// One communication step from `t` to `t + h`. On error the model must be left as it was.
    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError>;

    fn terminate(&mut self, _log: &Log) -> Result<(), String> {
        Ok(())
    }

    /// Whether [`Model::directional_derivative`] is implemented (`providesDirectionalDerivative`).
    fn provides_directional_derivative() -> bool {
        false
    }

    /// `out = J seed`: the directional derivative of the request's unknowns along its seed, at the
    /// current state and inputs; `out` has one entry per unknown.
    fn directional_derivative(&self, _request: DerivativeRequest<'_>, _out: &mut [f64]) -> Result<(), String> {
        Err("this FMU provides no directional derivatives".into())
    }

    /// Whether the model also provides Model Exchange. Its continuous states are the variables its
    /// state derivatives ([`Variable::state_derivative`]) name, in the order of the derivatives in
    /// the table, and its event indicators the variables declared [`Variable::event_indicator`];
    /// the layer reads states, derivatives and indicators through their getters.
    fn provides_model_exchange() -> bool {
        false
    }

    /// fmi2SetContinuousStates: `x` in the state order, checked finite and of the right length.
    fn set_continuous_states(&mut self, _x: &[f64]) {}

    /// fmi2GetNominalsOfContinuousStates: the states' orders of magnitude, for the host's error control.
    fn nominals_of_continuous_states(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    /// fmi2NewDiscreteStates at `time`: the event's discrete changes (a state event's, a time
    /// event's, or those an input changed in Event Mode caused). Called once per
    /// fmi2NewDiscreteStates; a second call at the same instant must change nothing more.
    fn update_discrete_states(&mut self, _time: f64, _log: &Log) -> Result<EventUpdate, String> {
        Ok(EventUpdate::default())
    }

    /// Consistency check of a deserialized state beyond what its types guarantee.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }
}

/// The bound on the work of one fmi2DoStep, shared by every FMU that integrates in substeps.
///
/// A step of `h` seconds takes ceil(h / max_step) substeps, a cost linear in `h`. A step needing
/// more than `max_substeps` of them is refused before anything changes; the default allows a
/// single step over 10^4 s of the pendubot's 1 ms substeps (about a second of CPU), far beyond
/// every DefaultExperiment, and `max_substeps` raises it for a master that wants longer steps.
pub mod work {
    use super::Variable;

    /// Name of the Integer parameter that raises the bound.
    pub const MAX_SUBSTEPS: &str = "max_substeps";
    /// Its start value.
    pub const DEFAULT_MAX_SUBSTEPS: i32 = 10_000_000;
    /// Its maximum: about a minute of CPU for the pendubot's RK4, the longest one call may ever take.
    pub const MAX_MAX_SUBSTEPS: i32 = 1_000_000_000;
    /// The rule that ties `max_substeps` to a plant's `max_step`, said in both descriptions.
    pub const SUBSTEP_RULE: &str = "a step of h seconds takes ceil(h / max_step) substeps, at most max_substeps";

    /// The `max_substeps` parameter, at value reference `vr`.
    pub fn max_substeps_parameter<M>(vr: u32) -> Variable<M> {
        Variable::integer_parameter(
            MAX_SUBSTEPS,
            vr,
            DEFAULT_MAX_SUBSTEPS,
            format!("Most integrator substeps one doStep may take ({SUBSTEP_RULE}); a longer step is refused with an Error status and no effect"),
        )
        .integer_range(Some(1), Some(MAX_MAX_SUBSTEPS))
        .tunable()
    }

    /// Ok when `substeps` (of at most `max_step` seconds, for a step of `h`) is within `max_substeps`.
    pub fn check_substeps(h: f64, max_step: f64, substeps: u64, max_substeps: i32) -> Result<(), String> {
        let limit = u64::try_from(max_substeps).unwrap_or(0);
        if substeps <= limit {
            return Ok(());
        }
        Err(format!(
            "a step of {h} s needs {substeps} substeps of at most max_step = {max_step} s, more than \
             {MAX_SUBSTEPS} = {max_substeps}; take shorter steps, or raise {MAX_SUBSTEPS} (or max_step)"
        ))
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn the_bound_names_the_limit_and_the_parameter() {
            assert!(check_substeps(60.0, 1e-3, 60_000, DEFAULT_MAX_SUBSTEPS).is_ok());
            let e = check_substeps(1e9, 1e-3, 1_000_000_000_000, DEFAULT_MAX_SUBSTEPS).unwrap_err();
            assert!(e.contains("max_substeps = 10000000") && e.contains("1000000000000 substeps"), "{e}");
        }
    }
}
