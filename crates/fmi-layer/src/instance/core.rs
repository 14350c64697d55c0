//! The instance and its core: what every call of it works on, and how it is made.

use std::collections::HashSet;
use std::ffi::CString;

use crate::dialect::Dialect;
use crate::log::Logger;
use crate::model::{Declaration, Experiment, InstantiateContext, Interface, Model, Token};
use crate::state::{Phase, Snapshot};
use crate::status::Status;

use super::lookup::Table;

/// Marks a live instance; cleared when it is freed, which catches a use after free as long as the
/// memory has not been reused.
pub(crate) const LIVE: u64 = 0x464d_4932_4353_4c49;

/// The result of a call body: `Err` carries the status after its message was logged.
pub type CallResult = Result<(), Status>;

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
    pub(super) pristine: M,
    pub(super) last_step_status: Status,
    /// Addresses of the snapshots this instance handed out and has not freed.
    pub(super) snapshots: HashSet<usize>,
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

pub(super) const DEFAULT_EXPERIMENT: Experiment = Experiment { start_time: 0.0, stop_time: None, tolerance: None };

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
            let origin = match (&declared, model.declaration_source()) {
                (Some(_), source) => format!(
                    "the interface this FMU's resources/ declare{}: it was edited after packaging, or \
                     modelDescription.xml and resources/ come from different packagings; package the FMU again",
                    source.map_or(String::new(), |p| format!(" ({})", p.display()))
                ),
                (None, Some(source)) if !source.exists() => format!(
                    "this binary's own model description: {} is missing, from which a packaged FMU declares its \
                     variables, or modelDescription.xml and binary come from different builds; package the FMU again",
                    source.display()
                ),
                (None, _) => "this binary: modelDescription.xml and binary come from different builds".into(),
            };
            return Err((logger, format!("{token_name} {given} does not match {guid}, the GUID of {origin}")));
        }
        let Declaration { info, variables: vars, .. } = declared.unwrap_or_else(Declaration::of_build);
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
