//! The variable table by value reference, and what a get or set asks for.

use crate::dialect::{Dialect, Values};
use crate::log::Log;
use crate::model::{Access, VarType, Variable};
use crate::status::Status;

/// The variable table with a look-up by value reference: a direct index, since the value
/// references of a model are small numbers and every get and set of every step goes through it.
pub struct Table<M> {
    pub vars: Vec<Variable<M>>,
    pub(super) by_vr: Vec<Option<u16>>,
    /// Model Exchange: the continuous states and their derivatives (indices into `vars`), in the
    /// order of the derivatives in the table, which is the state vector's order.
    pub(super) states: Vec<usize>,
    pub(super) derivatives: Vec<usize>,
    /// Model Exchange: the event indicators (indices into `vars`), in table order.
    pub(super) indicators: Vec<usize>,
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
    pub(super) fn read_reals(&self, model: &M, indices: &[usize], out: &mut [f64]) {
        for (o, &i) in out.iter_mut().zip(indices) {
            if let Access::Real(get, _) = &self.vars[i].access {
                *o = get(model);
            }
        }
    }

    /// The variable at `vr` if the call names its type: an unknown reference or another type is
    /// refused with a message in the standard's type names.
    pub(super) fn lookup_as(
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
    pub(super) fn state_slot(&self, index: usize) -> Option<usize> {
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
    pub(super) fn accepts(self, ty: &VarType, dialect: &Dialect) -> bool {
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

    pub(super) fn name(self, dialect: &Dialect) -> &'static str {
        match self {
            Self::Values(values) => (dialect.values_name)(values),
            Self::Other(name) => name,
        }
    }
}
