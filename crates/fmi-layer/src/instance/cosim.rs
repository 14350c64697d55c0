//! The life cycle of an instance and its Co-Simulation steps.

use crate::dialect::Call;
use crate::log::Log;
use crate::model::{Experiment, Interface, Model, StepError};
use crate::state::Phase;
use crate::status::Status;
use Phase::*;

use super::core::{CallResult, Core, DEFAULT_EXPERIMENT};

impl<M: Model> Core<M> {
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
}
