//! Gets and sets of variable values, refused by variable, state and value before the model sees them.

use crate::dialect::{Call, Dialect, Values};
use crate::log::{Log, c_string};
use crate::model::{Access, Causality, Initial, Model, Named, VarType, Variability, Variable, is_item_value};
use crate::state::Phase;
use Phase::*;

use super::core::{CallResult, Core};
use super::lookup::Requested;

/// Why `v` may not be set in `phase`, if it may not: the conditions of FMI 2.0 sections 3.2.3 and
/// 4.2.4 (1 to 6) and of FMI 3.0 sections 2.3.2, 2.3.3, 2.3.5, 3.2.1 and 4.2.1, which agree for
/// every variable this layer has (`state`: `v` is a continuous state). Inputs are taken in
/// Instantiated under FMI 2.0 too, as FMI 3.0 takes them (their initial is exact there) and as
/// fmpy sets their start values.
pub(super) fn set_refusal<M>(v: &Variable<M>, state: bool, phase: Phase, dialect: &Dialect) -> Option<String> {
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

pub(super) fn check_real<M>(v: &Variable<M>, value: f64) -> Result<(), String> {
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

pub(super) fn check_integer<M>(v: &Variable<M>, value: i32) -> Result<(), String> {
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
    pub(super) fn is_time(&self, vr: u32, requested: Requested) -> bool {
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
}
