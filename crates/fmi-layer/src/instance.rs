//! One FMU instance: the call-sequence state machines of Co-Simulation and Model Exchange, FMI
//! 2.0's and FMI 3.0's, around a [`Model`].
//!
//! Every method here takes Rust slices and a [`Log`]; the raw-pointer side lives in `entry`.
//! A call rejected for a bad argument or a wrong call sequence has no effect at all: the
//! instance stays in the state it was in and keeps everything it has computed or learned.

use std::collections::HashSet;
use std::ffi::CString;

use crate::capabilities::{ADJOINT_DERIVATIVES, DIRECTIONAL_DERIVATIVES};
pub use crate::dialect::{Call, CallTable, Dialect, Values};
use crate::log::{Log, Logger, c_string};
use crate::model::{
    Access, Causality, Declaration, DerivativeRequest, EventUpdate, Experiment, Initial, InstantiateContext, Interface,
    Model, Named, StepError, Token, VarType, Variability, Variable, is_item_value, is_state,
};
use crate::state::{self, Phase, Snapshot};
use crate::status::Status;

/// Marks a live instance; cleared when it is freed, which catches a use after free as long as the
/// memory has not been reused.
pub(crate) const LIVE: u64 = 0x464d_4932_4353_4c49;

/// The result of a call body: `Err` carries the status after its message was logged.
pub type CallResult = Result<(), Status>;

/// The variable table with a look-up by value reference: a direct index, since the value
/// references of a model are small numbers and every get and set of every step goes through it.
pub struct Table<M> {
    pub vars: Vec<Variable<M>>,
    by_vr: Vec<Option<u16>>,
    /// Model Exchange: the continuous states and their derivatives (indices into `vars`), in the
    /// order of the derivatives in the table, which is the state vector's order.
    states: Vec<usize>,
    derivatives: Vec<usize>,
    /// Model Exchange: the event indicators (indices into `vars`), in table order.
    indicators: Vec<usize>,
}

impl<M> Table<M> {
    pub fn new(vars: Vec<Variable<M>>) -> Self {
        let top = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        assert!(top <= 1 << 16 && vars.len() <= 1 << 16, "value references are expected to be small");
        let mut by_vr = vec![None; top];
        for (i, v) in vars.iter().enumerate() {
            by_vr[v.vr as usize] = Some(i as u16);
        }
        let derivatives: Vec<usize> = (0..vars.len()).filter(|&i| vars[i].derivative_of.is_some()).collect();
        let states = derivatives
            .iter()
            .map(|&d| {
                vars.iter()
                    .position(|v| Some(&v.name) == vars[d].derivative_of.as_ref())
                    .expect("checked by the table check")
            })
            .collect();
        let indicators = (0..vars.len()).filter(|&i| vars[i].event_indicator).collect();
        Self { vars, by_vr, states, derivatives, indicators }
    }

    /// The number of continuous states.
    pub fn state_count(&self) -> usize {
        self.states.len()
    }

    /// The number of event indicators.
    pub fn indicator_count(&self) -> usize {
        self.indicators.len()
    }

    /// Reads the Reals at `indices` of the table into `out` (of the same length). The table check
    /// proves states, derivatives and event indicators are Reals bound to Real getters.
    fn read_reals(&self, model: &M, indices: &[usize], out: &mut [f64]) {
        for (o, &i) in out.iter_mut().zip(indices) {
            if let Access::Real(get, _) = &self.vars[i].access {
                *o = get(model);
            }
        }
    }

    /// The variable at `vr` if the call names its type: an unknown reference or another type is
    /// refused with a message in the standard's type names.
    fn lookup_as(
        &self,
        log: &Log,
        vr: u32,
        requested: Requested,
        dialect: &Dialect,
    ) -> Result<(usize, &Variable<M>), Status> {
        let index = self.by_vr.get(vr as usize).copied().flatten().map(usize::from);
        match index.map(|i| (i, &self.vars[i])) {
            None => Err(log.error(&format!("unknown value reference {vr}: this FMU has no such variable"))),
            Some((_, v)) if !requested.accepts(&v.ty, dialect) => Err(log.error(&format!(
                "value reference {vr} is '{}' of type {}, not {}",
                v.name,
                (dialect.type_name)(&v.ty),
                requested.name(dialect)
            ))),
            Some(found) => Ok(found),
        }
    }

    /// The position in the state vector of the variable at `index`, if it is a continuous state.
    fn state_slot(&self, index: usize) -> Option<usize> {
        self.states.iter().position(|&s| s == index)
    }
}

/// The type a get or set call names: the kind of its values, or an FMI 3.0 type no variable of
/// this layer has (Float32, Int8, UInt64, Binary, Clock, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Requested {
    Values(Values),
    Other(&'static str),
}

impl Requested {
    fn accepts(self, ty: &VarType, dialect: &Dialect) -> bool {
        match (self, ty) {
            (Self::Values(Values::Real), VarType::Real { .. })
            | (Self::Values(Values::Integer), VarType::Integer { .. })
            | (Self::Values(Values::Int64), VarType::Enumeration { .. })
            | (Self::Values(Values::Boolean), VarType::Boolean { .. })
            | (Self::Values(Values::String), VarType::String { .. }) => true,
            (Self::Values(Values::Integer), VarType::Enumeration { .. }) => dialect.enumerations_as_integers,
            _ => false,
        }
    }

    fn name(self, dialect: &Dialect) -> &'static str {
        match self {
            Self::Values(values) => (dialect.values_name)(values),
            Self::Other(name) => name,
        }
    }
}

/// Which product of the Jacobian a derivative request asks for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Product {
    /// `J seed` (fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative).
    Directional,
    /// `seed^T J` (fmi3GetAdjointDerivative).
    Adjoint,
}

pub struct Core<M: Model> {
    pub guid: String,
    pub interface: Interface,
    /// The standard the instance was created through, as its front end states it: its call-state
    /// table and what its messages call states and types.
    pub dialect: &'static Dialect,
    pub table: Table<M>,
    pub phase: Phase,
    pub time: f64,
    pub experiment: Experiment,
    pub model: M,
    /// The model as fmi2Instantiate made it, for fmi2Reset.
    pristine: M,
    last_step_status: Status,
    /// Addresses of the snapshots this instance handed out and has not freed.
    snapshots: HashSet<usize>,
    /// Keeps the strings returned by fmi2GetString alive until the next call.
    pub string_buffer: Vec<CString>,
}

pub struct Instance<M: Model> {
    pub(crate) live: u64,
    pub logger: Logger,
    pub core: Core<M>,
    /// Set after a panic was caught: the instance's invariants may be broken.
    pub fatal: bool,
}

const DEFAULT_EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: None, tolerance: None };

impl<M: Model> Instance<M> {
    /// The instance `ctx` asks for, if the host's GUID (`token`: its argument's name, its value,
    /// and the function giving the GUID of a declaration) is the one of the instance's
    /// declaration, the build's or its own (see [`Model::declaration`]).
    pub fn new(
        logger: Logger,
        (token_name, given, expected): (&str, String, Token<M>),
        ctx: &InstantiateContext,
        dialect: &'static Dialect,
    ) -> Result<Self, (Logger, String)> {
        let model = match M::instantiate(ctx) {
            Ok(model) => model,
            Err(message) => return Err((logger, message)),
        };
        let declared = match model.declaration() {
            Ok(declared) => declared,
            Err(message) => return Err((logger, message)),
        };
        let guid = expected(declared.as_ref());
        if given != guid {
            let origin = match declared {
                Some(_) => {
                    "the interface this FMU's resources/ declare: modelDescription.xml and resources/ come from different packagings"
                }
                None => "this binary: modelDescription.xml and binary come from different builds",
            };
            return Err((logger, format!("{token_name} {given} does not match {guid}, the GUID of {origin}")));
        }
        let Declaration { info, variables: vars } = declared.unwrap_or_else(Declaration::of_build);
        if let Err(m) = crate::xml::check_variable_table(&info, &vars) {
            return Err((logger, format!("the FMU's variable table is inconsistent: {m}")));
        }
        Ok(Self {
            live: LIVE,
            logger,
            core: Core {
                guid,
                interface: ctx.interface,
                dialect,
                table: Table::new(vars),
                phase: Phase::Instantiated,
                time: 0.0,
                experiment: DEFAULT_EXPERIMENT,
                pristine: model.clone(),
                model,
                last_step_status: Status::Ok,
                snapshots: HashSet::new(),
                string_buffer: Vec::new(),
            },
            fatal: false,
        })
    }
}

impl<M: Model> Drop for Core<M> {
    fn drop(&mut self) {
        for addr in self.snapshots.drain() {
            // SAFETY: every address in the set came from Box::into_raw of a Snapshot<M> of this
            // instance and was removed from the set when it was freed.
            drop(unsafe { Box::from_raw(addr as *mut Snapshot<M>) });
        }
    }
}

use Phase::*;

/// The states each call is allowed in, for both interfaces, where FMI 2.0's tables (sections
/// 3.2.3 and 4.2.4, whose interfaces' own states are disjoint) and FMI 3.0's allowed function calls
/// of each state (sections 2.3.1-2.3.8, 3.2.1, 4.2.1) agree; `None` for the calls where they
/// differ, whose rows each front end states in its own [`CallTable`] (`fmi2::entry::allowed`,
/// `fmi3::entry::allowed`). Under FMI 3.0 the layer's Error state is the standard's Terminated
/// entered by an Error (section 2.3.1), and a discarded step leaves the instance in Step Mode
/// (section 2.2.3). Which variables a set may name in each state is [`set_refusal`]'s; a get may
/// name any.
pub const fn allowed_in_both(call: Call) -> Option<&'static [Phase]> {
    const ANY: &[Phase] =
        &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error];
    Some(match call {
        Call::Get | Call::EnterEventMode | Call::SetTime | Call::GetNominals => return None,
        Call::Set => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete],
        Call::SetupExperiment | Call::EnterInitialization => &[Instantiated],
        Call::ExitInitialization => &[InitializationMode],
        Call::DoStep => &[StepComplete],
        Call::Terminate => &[EventMode, ContinuousTimeMode, StepComplete, StepFailed],
        Call::Reset | Call::State => ANY,
        Call::Status => &[StepComplete, StepFailed, Terminated],
        Call::DirectionalDerivative => {
            &[InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error]
        }
        Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[EventMode],
        Call::CompletedIntegratorStep | Call::SetContinuousStates => &[ContinuousTimeMode],
        Call::GetContinuousStates | Call::GetDerivatives => {
            &[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]
        }
        // FMI 3.0 only (sections 2.3.2 and 2.3.5).
        Call::Counts => &[Instantiated, EventMode],
    })
}

impl<M: Model> Core<M> {
    /// Refuses a call of the other interface, or one not allowed in the current state.
    fn require(&self, log: &Log, call: Call) -> CallResult {
        if let Some(own) = call.interface().filter(|own| *own != self.interface) {
            return Err(log.error(&format!(
                "a {} function, but this instance was instantiated for {}",
                own.name(),
                self.interface.name()
            )));
        }
        let d = self.dialect;
        let allowed = (d.allowed)(call);
        if allowed.contains(&self.phase) {
            return Ok(());
        }
        let names: Vec<&str> = allowed
            .iter()
            .filter(|&&p| p.belongs_to(self.interface) && (d.lists_phase)(p))
            .map(|&p| (d.phase_name)(p))
            .collect();
        Err(log.error(&format!(
            "not allowed in state {}; allowed in: {}",
            (d.phase_name)(self.phase),
            names.join(", ")
        )))
    }
}

/// Why `v` may not be set in `phase`, if it may not: the conditions of FMI 2.0 sections 3.2.3 and
/// 4.2.4 (1 to 6) and of FMI 3.0 sections 2.3.2, 2.3.3, 2.3.5, 3.2.1 and 4.2.1, which agree for
/// every variable this layer has (`state`: `v` is a continuous state). Inputs are taken in
/// Instantiated under FMI 2.0 too, as FMI 3.0 takes them (their initial is exact there) and as
/// fmpy sets their start values.
fn set_refusal<M>(v: &Variable<M>, state: bool, phase: Phase, dialect: &Dialect) -> Option<String> {
    let fmi = dialect.prefix;
    let name = &v.name;
    let computed = || {
        Some(match v.causality {
            Causality::CalculatedParameter => format!("'{name}' is a calculated parameter and cannot be set"),
            Causality::Output => format!("'{name}' is an output computed by the FMU; it cannot be set now"),
            _ => format!("'{name}' is a local variable computed by the FMU; it cannot be set now"),
        })
    };
    if v.variability == Variability::Constant {
        return Some(format!("'{name}' is a constant"));
    }
    let tunable = v.causality == Causality::Parameter && v.variability == Variability::Tunable;
    match phase {
        // Start and guess values (initial = exact or approx); Initialization Mode takes exact ones.
        Instantiated | InitializationMode => {
            let start = match phase {
                Instantiated => matches!(v.initial, Some(Initial::Exact | Initial::Approx)),
                _ => v.initial == Some(Initial::Exact),
            };
            match v.causality {
                Causality::Input | Causality::Parameter => None,
                _ if start && (state || v.access.has_setter()) => None,
                _ if start => Some(format!("'{name}' is computed by this FMU, which takes no start value for it")),
                _ => computed(),
            }
        }
        EventMode | StepComplete => match v.causality {
            Causality::Input => None,
            _ if tunable => None,
            Causality::Parameter => Some(format!(
                "'{name}' is a fixed parameter: set it before {fmi}ExitInitializationMode (now in state {})",
                (dialect.phase_name)(phase)
            )),
            _ => computed(),
        },
        ContinuousTimeMode => match v.causality {
            Causality::Input if v.variability == Variability::Continuous => None,
            _ if state => None,
            Causality::Input => {
                Some(format!("'{name}' is a discrete input: set it in Event Mode (call {fmi}EnterEventMode first)"))
            }
            _ if tunable => Some(format!(
                "'{name}' is a tunable parameter: in Model Exchange set it in Event Mode (now in state {})",
                (dialect.phase_name)(phase)
            )),
            Causality::Parameter => Some(format!(
                "'{name}' is a fixed parameter: set it before {fmi}ExitInitializationMode (now in state {})",
                (dialect.phase_name)(phase)
            )),
            _ => computed(),
        },
        _ => Some(format!("nothing can be set in state {}", (dialect.phase_name)(phase))),
    }
}

fn check_real<M>(v: &Variable<M>, value: f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!("value {value} for '{}' (vr {}) is not finite", v.name, v.vr));
    }
    if let VarType::Real { min, max, unit, .. } = &v.ty {
        let unit = unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default();
        if let Some(lo) = min.filter(|lo| value < *lo) {
            return Err(format!("value {value} for '{}' is below its minimum {lo}{unit}", v.name));
        }
        if let Some(hi) = max.filter(|hi| value > *hi) {
            return Err(format!("value {value} for '{}' is above its maximum {hi}{unit}", v.name));
        }
    }
    Ok(())
}

fn check_integer<M>(v: &Variable<M>, value: i32) -> Result<(), String> {
    if let VarType::Enumeration { type_name, items, .. } = &v.ty
        && !is_item_value(items, value)
    {
        let listed: Vec<String> =
            items.iter().enumerate().map(|(code, item)| format!("{code} = {}", item.name)).collect();
        return Err(format!(
            "value {value} for '{}' is not an item of its enumeration {type_name}: {}",
            v.name,
            listed.join(", ")
        ));
    }
    if let VarType::Integer { min, max, .. } = &v.ty {
        if let Some(lo) = min.filter(|lo| value < *lo) {
            return Err(format!("value {value} for '{}' is below its minimum {lo}", v.name));
        }
        if let Some(hi) = max.filter(|hi| value > *hi) {
            return Err(format!("value {value} for '{}' is above its maximum {hi}", v.name));
        }
    }
    Ok(())
}

/// A value as the host passed it, before it is handed to the model.
pub enum Incoming<'a> {
    Real(&'a [f64]),
    /// FMI 2.0 Integers and Enumerations; FMI 3.0 Int32 variables.
    Integer(&'a [i32]),
    /// FMI 3.0 Enumerations (fmi3SetInt64).
    Int64(&'a [i64]),
    /// 0 or 1 as the host passed them (fmi2Boolean or fmi3Boolean's byte); anything else is refused.
    Boolean(&'a [i32]),
    String(&'a [String]),
}

/// A destination for values read from the model.
pub enum Outgoing<'a> {
    Real(&'a mut [f64]),
    Integer(&'a mut [i32]),
    Int64(&'a mut [i64]),
    Boolean(&'a mut [i32]),
    String(&'a mut [*const std::ffi::c_char]),
}

/// The values an [`Incoming`] or an [`Outgoing`] carries: both name their variants after [`Values`]'.
macro_rules! requested {
    ($($buffer:ident),+) => {
        $(impl $buffer<'_> {
            fn requested(&self) -> Requested {
                Requested::Values(match self {
                    Self::Real(_) => Values::Real,
                    Self::Integer(_) => Values::Integer,
                    Self::Int64(_) => Values::Int64,
                    Self::Boolean(_) => Values::Boolean,
                    Self::String(_) => Values::String,
                })
            }
        })+
    };
}
requested!(Incoming, Outgoing);

impl<M: Model> Core<M> {
    /// Whether `vr` is the standard's independent variable, which the layer keeps itself.
    fn is_time(&self, vr: u32, requested: Requested) -> bool {
        self.dialect.independent == Some(vr) && requested == Requested::Values(Values::Real)
    }

    pub fn set_values(&mut self, log: &Log, vrs: &[u32], values: Incoming) -> CallResult {
        self.require(log, Call::Set)?;
        // FMI 2.0, section 3.2.3: fmi2SetInteger, fmi2SetBoolean and fmi2SetString are not allowed
        // in Continuous-Time Mode, whatever they name.
        let only_reals = (self.dialect.continuous_time_sets_reals_only
            && self.phase == ContinuousTimeMode
            && !matches!(values, Incoming::Real(_)))
        .then(|| {
            format!(
                "in Continuous-Time Mode only Reals can be set (continuous inputs and states); set discrete variables \
                 in Event Mode (call {}EnterEventMode first)",
                self.dialect.prefix
            )
        });
        if let (Some(why), true) = (&only_reals, vrs.is_empty()) {
            return Err(log.error(why));
        }
        let requested = values.requested();
        // Check everything first so that a rejected call changes nothing.
        for (i, &vr) in vrs.iter().enumerate() {
            if self.is_time(vr, requested) {
                return Err(log.error(&format!(
                    "'time' is the independent variable: set it with {}SetTime (Model Exchange)",
                    self.dialect.prefix
                )));
            }
            let (index, v) = self.table.lookup_as(log, vr, requested, self.dialect)?;
            let state = self.table.state_slot(index).is_some();
            if let Some(why) = set_refusal(v, state, self.phase, self.dialect).or(only_reals.clone()) {
                return Err(log.error(&why));
            }
            let verdict = match &values {
                Incoming::Real(x) => check_real(v, x[i]),
                Incoming::Integer(x) => check_integer(v, x[i]),
                Incoming::Int64(x) => i32::try_from(x[i])
                    .map_err(|_| format!("value {} for '{}' is not an item of its enumeration", x[i], v.name))
                    .and_then(|x| check_integer(v, x)),
                Incoming::Boolean(x) if !matches!(x[i], 0 | 1) => {
                    let fmi = self.dialect.prefix;
                    Err(format!("value {} for '{}' is neither {fmi}True (1) nor {fmi}False (0)", x[i], v.name))
                }
                Incoming::Boolean(_) | Incoming::String(_) => Ok(()),
            };
            verdict.map_err(|m| log.error(&m))?;
        }
        // Continuous states are set through the model's state vector, all of them at once.
        let mut states: Option<Vec<f64>> = None;
        for (i, &vr) in vrs.iter().enumerate() {
            let (index, v) = self.table.lookup_as(log, vr, requested, self.dialect)?;
            if let (Some(slot), Incoming::Real(x)) = (self.table.state_slot(index), &values) {
                let table = &self.table;
                let model = &self.model;
                states.get_or_insert_with(|| {
                    let mut now = vec![0.0; table.state_count()];
                    table.read_reals(model, &table.states, &mut now);
                    now
                })[slot] = x[i];
                continue;
            }
            let model = &mut self.model;
            match (&v.access, &values) {
                (Access::Real(_, Some(f)), Incoming::Real(x)) => f(model, x[i]),
                (Access::Integer(_, Some(f)), Incoming::Integer(x)) => f(model, x[i]),
                // Checked above to fit and to be an item's value.
                (Access::Integer(_, Some(f)), Incoming::Int64(x)) => f(model, x[i] as i32),
                (Access::Boolean(_, Some(f)), Incoming::Boolean(x)) => f(model, x[i] == 1),
                (Access::String(_, Some(f)), Incoming::String(x)) => f(model, x[i].clone()),
                // The table check at instantiation proves every settable variable has a setter of its type.
                _ => {
                    return Err(log.error(&format!(
                        "'{}' has no setter of type {}",
                        v.name,
                        requested.name(self.dialect)
                    )));
                }
            }
        }
        if let Some(x) = states {
            self.model.set_continuous_states(&x);
        }
        self.model.after_set(Named::new(&self.table.vars, &self.table.by_vr, vrs));
        Ok(())
    }

    pub fn get_values(&mut self, log: &Log, vrs: &[u32], mut out: Outgoing) -> CallResult {
        self.require(log, Call::Get)?;
        let requested = out.requested();
        for &vr in vrs {
            // Every variable is read wherever a get is allowed: FMI 3.0's rule, and under FMI 2.0
            // more than its condition 2 (outputs and initial unknowns in Initialization Mode)
            // asks, because masters read every variable there (libcosim does, and stops on an
            // error).
            if !self.is_time(vr, requested) {
                self.table.lookup_as(log, vr, requested, self.dialect)?;
            }
        }
        if self.phase == StepComplete {
            self.model
                .evaluate_outputs(Named::new(&self.table.vars, &self.table.by_vr, vrs), log)
                .map_err(|m| log.error(&m))?;
        }
        if let Outgoing::String(_) = out {
            self.string_buffer.clear();
        }
        let model = &self.model;
        for (i, &vr) in vrs.iter().enumerate() {
            if self.is_time(vr, requested) {
                if let Outgoing::Real(x) = &mut out {
                    x[i] = self.time;
                }
                continue;
            }
            let (_, v) = self.table.lookup_as(log, vr, requested, self.dialect)?;
            match (&v.access, &mut out) {
                (Access::Real(f, _), Outgoing::Real(x)) => x[i] = f(model),
                (Access::Integer(f, _), Outgoing::Integer(x)) => x[i] = f(model),
                (Access::Integer(f, _), Outgoing::Int64(x)) => x[i] = i64::from(f(model)),
                (Access::Boolean(f, _), Outgoing::Boolean(x)) => x[i] = i32::from(f(model)),
                (Access::String(f, _), Outgoing::String(x)) => {
                    self.string_buffer.push(c_string(&f(model)));
                    x[i] = self.string_buffer.last().expect("just pushed").as_ptr();
                }
                // The table check at instantiation proves every variable has a getter of its type.
                _ => {
                    return Err(log.error(&format!(
                        "'{}' has no getter of type {}",
                        v.name,
                        requested.name(self.dialect)
                    )));
                }
            }
        }
        Ok(())
    }

    /// A get or set of an FMI 3.0 type no variable of this layer has: refused with the type of
    /// the first variable named, or Ok for an empty call.
    pub fn refuse_type(&self, log: &Log, vrs: &[u32], type_name: &'static str, call: Call) -> CallResult {
        self.require(log, call)?;
        match vrs.first() {
            None => Ok(()),
            Some(&vr) => self.table.lookup_as(log, vr, Requested::Other(type_name), self.dialect).map(|_| ()),
        }
    }

    pub fn setup_experiment(&mut self, log: &Log, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> CallResult {
        self.require(log, Call::SetupExperiment)?;
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(log.error(&format!("tolerance {tol} must be finite and > 0")));
        }
        if !start.is_finite() {
            return Err(log.error(&format!("startTime {start} is not finite")));
        }
        if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s >= start)) {
            return Err(log.error(&format!("stopTime {stop} must be finite and >= startTime {start}")));
        }
        self.experiment = Experiment { start_time: start, stop_time: stop, tolerance };
        self.time = start;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::EnterInitialization)?;
        self.phase = InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::ExitInitialization)?;
        let experiment = self.experiment;
        self.model.exit_initialization(&experiment, log).map_err(|m| {
            log.error(&format!("{m}; the instance stays in Initialization Mode, correct it and call again"))
        })?;
        self.phase = match self.interface {
            Interface::ModelExchange => EventMode,
            Interface::CoSimulation => StepComplete,
        };
        log.event(&format!("initialized at t = {}", self.time));
        Ok(())
    }

    pub fn do_step(&mut self, log: &Log, t: f64, h: f64) -> CallResult {
        self.require(log, Call::DoStep)?;
        if !(h.is_finite() && h > 0.0) {
            return Err(log.error(&format!("communicationStepSize {h} must be finite and > 0")));
        }
        let slack = 1e-9 * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > slack {
            return Err(log.error(&format!(
                "currentCommunicationPoint {t} does not match the FMU's time {}; step from the time of the last completed step",
                self.time
            )));
        }
        if let Some(stop) = self.experiment.stop_time.filter(|stop| t + h > stop + slack) {
            return Err(log.error(&format!("a step to {} would pass stopTime {stop}", t + h)));
        }
        self.model.check_step_work(h).map_err(|m| log.error(&m))?;
        match self.model.do_step(t, h, log) {
            Ok(()) => {
                self.time = t + h;
                self.last_step_status = log.status();
                Ok(())
            }
            Err(StepError::Discard(m)) => {
                log.report(Status::Discard, &m);
                // FMI 3.0, section 2.2.3: after fmi3Discard the FMU is in the state it was in.
                if self.dialect.discard_fails_step {
                    self.phase = StepFailed;
                }
                self.last_step_status = Status::Discard;
                Err(Status::Discard)
            }
            Err(StepError::Error(m)) => {
                self.phase = Error;
                self.last_step_status = Status::Error;
                Err(log.error(&format!("{m}; restore an FMU state or reset the instance to go on")))
            }
        }
    }

    pub fn terminate(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::Terminate)?;
        // The state changes only once the model accepted: a refused terminate leaves the instance
        // usable where it was.
        self.model
            .terminate(log)
            .map_err(|m| log.error(&format!("{m}; the instance stays in state {}", self.phase.name())))?;
        self.phase = Terminated;
        log.event(&format!("terminated at t = {}", self.time));
        Ok(())
    }

    pub fn reset(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::Reset)?;
        self.model = self.pristine.clone();
        self.phase = Instantiated;
        self.time = 0.0;
        self.experiment = DEFAULT_EXPERIMENT;
        self.last_step_status = Status::Ok;
        log.event(&format!("reset to the state after {}Instantiate", self.dialect.prefix));
        Ok(())
    }

    /// A product of the Jacobian (`product`) for the declared unknowns (state derivatives, Real
    /// outputs) and knowns (continuous states, Real inputs); `seed` and `out` have the lengths the
    /// product needs (the boundary checks them).
    pub fn partial_derivatives(
        &self,
        log: &Log,
        product: Product,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> CallResult {
        self.require(log, Call::DirectionalDerivative)?;
        if !M::provides_directional_derivative() {
            let capability = match product {
                Product::Directional => DIRECTIONAL_DERIVATIVES,
                Product::Adjoint => ADJOINT_DERIVATIVES,
            };
            return Err(log.error(&format!("not supported: {}", capability.refusal(self.dialect))));
        }
        match product {
            Product::Directional => self.directional(log, unknowns, knowns, seed, out),
            Product::Adjoint => self.adjoint(log, unknowns, knowns, seed, out),
        }
    }

    /// `out = J seed`; an unknown or known of another kind is refused by name.
    fn directional(&self, log: &Log, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> CallResult {
        for &vr in unknowns {
            let (_, v) = self.table.lookup_as(log, vr, Requested::Values(Values::Real), self.dialect)?;
            if v.derivative_of.is_none() && v.causality != Causality::Output {
                return Err(log.error(&format!(
                    "'{}' (value reference {vr}) is not an unknown: give state derivatives or outputs",
                    v.name
                )));
            }
        }
        for &vr in knowns {
            let (_, v) = self.table.lookup_as(log, vr, Requested::Values(Values::Real), self.dialect)?;
            if !is_state(&self.table.vars, &v.name) && v.causality != Causality::Input {
                return Err(log.error(&format!(
                    "'{}' (value reference {vr}) is not a known: give continuous states or inputs",
                    v.name
                )));
            }
        }
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("dvKnown[{i}] = {} is not finite", seed[i])));
        }
        let mut result = vec![0.0; out.len()];
        let request = DerivativeRequest { unknowns, knowns, seed };
        self.model.directional_derivative(request, &mut result).map_err(|m| log.error(&m))?;
        if let Some(i) = result.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("the directional derivative of unknown {i} is not finite here")));
        }
        out.copy_from_slice(&result);
        Ok(())
    }

    pub fn enter_event_mode(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::EnterEventMode)?;
        self.phase = EventMode;
        Ok(())
    }

    /// fmi2NewDiscreteStates: the model's discrete update at the current time.
    pub fn new_discrete_states(&mut self, log: &Log) -> Result<EventUpdate, Status> {
        self.require(log, Call::NewDiscreteStates)?;
        let update = self.model.update_discrete_states(self.time, log).map_err(|m| log.error(&m))?;
        if let Some(t) = update.next_event_time.filter(|t| !(t.is_finite() && *t >= self.time)) {
            return Err(log.error(&format!("the model scheduled its next event at {t}, before now ({})", self.time)));
        }
        Ok(update)
    }

    pub fn enter_continuous_time_mode(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::EnterContinuousTimeMode)?;
        self.phase = ContinuousTimeMode;
        Ok(())
    }

    /// fmi2CompletedIntegratorStep: the models of this layer have no step events.
    pub fn completed_integrator_step(&mut self, log: &Log) -> CallResult {
        self.require(log, Call::CompletedIntegratorStep)
    }

    pub fn set_time(&mut self, log: &Log, time: f64) -> CallResult {
        self.require(log, Call::SetTime)?;
        if self.phase == EventMode && self.table.state_count() > 0 {
            // FMI 2.0, section 3.2.3 (condition 8): only a pure discrete-time FMU sets the time in
            // Event Mode; FMI 3.0 never does.
            return Err(log.error(&format!(
                "not allowed in state Event Mode for an FMU with continuous states; call {}EnterContinuousTimeMode \
                 first",
                self.dialect.prefix
            )));
        }
        if !time.is_finite() {
            return Err(log.error(&format!("time {time} is not finite")));
        }
        self.time = time;
        Ok(())
    }

    /// Refuses an array of `n` values for the `k` continuous states or event indicators.
    fn check_count(log: &Log, what: &str, n: usize, k: usize) -> CallResult {
        if n == k {
            return Ok(());
        }
        Err(log.error(&format!("{n} values given, but this FMU has {k} {what}")))
    }

    pub fn set_continuous_states(&mut self, log: &Log, x: &[f64]) -> CallResult {
        self.require(log, Call::SetContinuousStates)?;
        Self::check_count(log, "continuous states", x.len(), self.table.state_count())?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let name = &self.table.vars[self.table.states[i]].name;
            return Err(log.error(&format!("x[{i}] = {} (state '{name}') is not finite", x[i])));
        }
        self.model.set_continuous_states(x);
        Ok(())
    }

    pub fn get_continuous_states(&self, log: &Log, out: &mut [f64]) -> CallResult {
        self.require(log, Call::GetContinuousStates)?;
        Self::check_count(log, "continuous states", out.len(), self.table.state_count())?;
        self.table.read_reals(&self.model, &self.table.states, out);
        Ok(())
    }

    pub fn get_derivatives(&self, log: &Log, out: &mut [f64]) -> CallResult {
        self.require(log, Call::GetDerivatives)?;
        Self::check_count(log, "continuous states", out.len(), self.table.state_count())?;
        let mut values = vec![0.0; out.len()];
        self.table.read_reals(&self.model, &self.table.derivatives, &mut values);
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            let name = &self.table.vars[self.table.derivatives[i]].name;
            return Err(log.error(&format!("'{name}' is not finite at this state and input")));
        }
        out.copy_from_slice(&values);
        Ok(())
    }

    pub fn get_event_indicators(&self, log: &Log, out: &mut [f64]) -> CallResult {
        self.require(log, Call::GetContinuousStates)?;
        Self::check_count(log, "event indicators", out.len(), self.table.indicators.len())?;
        self.table.read_reals(&self.model, &self.table.indicators, out);
        Ok(())
    }

    pub fn get_nominals(&self, log: &Log, out: &mut [f64]) -> CallResult {
        self.require(log, Call::GetNominals)?;
        Self::check_count(log, "continuous states", out.len(), self.table.state_count())?;
        self.model.nominals_of_continuous_states(out);
        Ok(())
    }

    /// `out = seed^T J` (the adjoint derivative, FMI 3.0), one directional derivative per known:
    /// the models of this layer give J column by column, and their knowns are few.
    fn adjoint(&self, log: &Log, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> CallResult {
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return Err(log.error(&format!("seed[{i}] = {} is not finite", seed[i])));
        }
        let mut column = vec![0.0; unknowns.len()];
        let mut result = vec![0.0; knowns.len()];
        for (r, known) in result.iter_mut().zip(knowns) {
            self.directional(log, unknowns, std::slice::from_ref(known), &[1.0], &mut column)?;
            *r = column.iter().zip(seed).map(|(j, s)| j * s).sum();
        }
        out.copy_from_slice(&result);
        Ok(())
    }

    /// fmi3GetNumberOfContinuousStates (or, with `indicators`, fmi3GetNumberOfEventIndicators).
    pub fn count(&self, log: &Log, indicators: bool) -> Result<usize, Status> {
        self.require(log, Call::Counts)?;
        Ok(if indicators { self.table.indicator_count() } else { self.table.state_count() })
    }

    pub fn last_step_status(&self, log: &Log) -> Result<Status, Status> {
        self.require(log, Call::Status)?;
        Ok(self.last_step_status)
    }

    pub fn last_successful_time(&self, log: &Log) -> Result<f64, Status> {
        self.require(log, Call::Status)?;
        Ok(self.time)
    }

    pub fn require_status_phase(&self, log: &Log) -> CallResult {
        self.require(log, Call::Status)
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot { phase: self.phase, time: self.time, experiment: self.experiment, model: self.model.clone() }
    }

    fn restore(&mut self, s: &Snapshot<M>) {
        self.phase = s.phase;
        self.time = s.time;
        self.experiment = s.experiment;
        self.model = s.model.clone();
        self.last_step_status = Status::Ok;
    }

    fn owned_snapshot(&self, log: &Log, addr: usize) -> Result<&Snapshot<M>, Status> {
        if !self.snapshots.contains(&addr) {
            return Err(
                log.error(&format!("FMU state {addr:#x} was not created by this instance, or was already freed"))
            );
        }
        // SAFETY: the address is in the set, so it is a live Box<Snapshot<M>> owned by this instance.
        Ok(unsafe { &*(addr as *const Snapshot<M>) })
    }

    /// Stores `snapshot` at `*slot`: in place when the slot already holds one of this instance's
    /// states, in a new allocation when it is null.
    fn store(&mut self, log: &Log, slot: usize, snapshot: Snapshot<M>) -> Result<usize, Status> {
        if slot == 0 {
            let addr = Box::into_raw(Box::new(snapshot)) as usize;
            self.snapshots.insert(addr);
            return Ok(addr);
        }
        self.owned_snapshot(log, slot)?;
        // SAFETY: checked above that `slot` is a live snapshot of this instance; no reference to it
        // is held.
        unsafe { *(slot as *mut Snapshot<M>) = snapshot };
        Ok(slot)
    }

    pub fn get_state(&mut self, log: &Log, slot: usize) -> Result<usize, Status> {
        self.require(log, Call::State)?;
        let snapshot = self.snapshot();
        self.store(log, slot, snapshot)
    }

    pub fn set_state(&mut self, log: &Log, addr: usize) -> CallResult {
        self.require(log, Call::State)?;
        let snapshot = self.owned_snapshot(log, addr)?.clone();
        self.check_interface(log, &snapshot)?;
        self.restore(&snapshot);
        log.event(&format!("FMU state restored: t = {}, state {}", self.time, self.phase.name()));
        Ok(())
    }

    pub fn free_state(&mut self, log: &Log, addr: usize) -> CallResult {
        if addr == 0 {
            return Ok(());
        }
        self.owned_snapshot(log, addr)?;
        self.snapshots.remove(&addr);
        // SAFETY: the address was in the set (checked above) and is now removed, so this is the
        // only release of that Box.
        drop(unsafe { Box::from_raw(addr as *mut Snapshot<M>) });
        Ok(())
    }

    pub fn serialize_state(&self, log: &Log, addr: usize) -> Result<Vec<u8>, Status> {
        self.require(log, Call::State)?;
        Ok(state::serialize(self.owned_snapshot(log, addr)?, &self.guid))
    }

    pub fn deserialize_state(&mut self, log: &Log, blob: &[u8], slot: usize) -> Result<usize, Status> {
        self.require(log, Call::State)?;
        let snapshot = state::deserialize::<M>(blob, &self.guid).map_err(|e| log.error(&e.to_string()))?;
        if !self.model.same_declaration(&snapshot.model) {
            return Err(log.error("the FMU state was saved by an instance of another declaration than this one's"));
        }
        self.check_interface(log, &snapshot)?;
        self.store(log, slot, snapshot)
    }

    /// A state saved in a state of the other interface (a blob of a Co-Simulation instance given
    /// to a Model Exchange one) is refused: its call sequence cannot go on here.
    fn check_interface(&self, log: &Log, snapshot: &Snapshot<M>) -> CallResult {
        if snapshot.phase.belongs_to(self.interface) {
            return Ok(());
        }
        Err(log.error(&format!(
            "the FMU state was saved in state {}, which a {} instance does not have",
            snapshot.phase.name(),
            self.interface.name()
        )))
    }
}
