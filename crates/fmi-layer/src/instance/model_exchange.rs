//! Model Exchange: events, time, continuous states, derivatives and event indicators.

use crate::dialect::Call;
use crate::log::Log;
use crate::model::{EventUpdate, Model};
use crate::state::Phase;
use crate::status::Status;
use Phase::*;

use super::core::{CallResult, Core};

impl<M: Model> Core<M> {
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
    pub(super) fn check_count(log: &Log, what: &str, n: usize, k: usize) -> CallResult {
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

    /// fmi3GetNumberOfContinuousStates (or, with `indicators`, fmi3GetNumberOfEventIndicators).
    pub fn count(&self, log: &Log, indicators: bool) -> Result<usize, Status> {
        self.require(log, Call::Counts)?;
        Ok(if indicators { self.table.indicator_count() } else { self.table.state_count() })
    }
}
