//! FMU states: snapshots held for the host, their blobs, and their restoration.

use crate::dialect::Call;
use crate::log::Log;
use crate::model::Model;
use crate::state::{self, Snapshot};
use crate::status::Status;

use super::core::{CallResult, Core};

impl<M: Model> Core<M> {
    pub(super) fn snapshot(&self) -> Snapshot<M> {
        Snapshot { phase: self.phase, time: self.time, experiment: self.experiment, model: self.model.clone() }
    }

    pub(super) fn restore(&mut self, s: &Snapshot<M>) {
        self.phase = s.phase;
        self.time = s.time;
        self.experiment = s.experiment;
        self.model = s.model.clone();
        self.last_step_status = Status::Ok;
    }

    pub(super) fn owned_snapshot(&self, log: &Log, addr: usize) -> Result<&Snapshot<M>, Status> {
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
    pub(super) fn store(&mut self, log: &Log, slot: usize, snapshot: Snapshot<M>) -> Result<usize, Status> {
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
    pub(super) fn check_interface(&self, log: &Log, snapshot: &Snapshot<M>) -> CallResult {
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
