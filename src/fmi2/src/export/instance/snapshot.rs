//! FMU states of an [`Instance`]: the [`Snapshot`] fmi2GetFMUstate hands out, saving and
//! restoring it, and its bytes.

use super::{Instance, STATE_MAGIC};
use crate::export::envelope::{self, FmiState};
use crate::export::model::Model;

/// A saved FMU state (what fmi2GetFMUstate hands out).
#[derive(Debug)]
pub struct Snapshot<M: Model> {
    /// `STATE_MAGIC` while alive.
    pub magic: u64,
    /// The layer's part.
    pub fmi: FmiState,
    /// The model.
    pub model: M,
}

impl<M: Model> Instance<M> {
    /// Saves the instance into a snapshot.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            magic: STATE_MAGIC,
            fmi: self.fmi,
            model: self.model.clone(),
        }
    }

    /// Restores a snapshot.
    pub fn restore(&mut self, snapshot: &Snapshot<M>) {
        self.fmi = snapshot.fmi;
        self.model = snapshot.model.clone();
    }

    /// The bytes of a snapshot of this instance.
    pub fn serialize(&self, snapshot: &Snapshot<M>) -> Vec<u8> {
        envelope::serialize(&snapshot.fmi, self.interface, &snapshot.model)
    }

    /// The snapshot of bytes written by [`Instance::serialize`]; refused with a message if it is
    /// not a state of this model and interface.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let (fmi, model) = envelope::deserialize::<M>(bytes, self.interface)?;
        Ok(Snapshot {
            magic: STATE_MAGIC,
            fmi,
            model,
        })
    }
}
