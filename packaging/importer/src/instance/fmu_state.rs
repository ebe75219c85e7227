//! FMU states of an [`Instance`]: getting, setting, freeing, serialising and deserialising
//! them.

use fmi2::{fmi2Byte, fmi2FMUstate};

use super::Instance;
use crate::status::Status;

/// An opaque FMU state obtained from `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate`; free it
/// with [`Instance::free_fmu_state`].
#[derive(Debug)]
pub struct FmuState(pub fmi2FMUstate);

impl Instance<'_> {
    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: st is a valid out pointer initialised to NULL (new state).
        let s = unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut st) };
        Status::from_raw(s).check().map(|_| FmuState(st))
    }

    /// `fmi2GetFMUstate` overwriting an existing state.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Status {
        // SAFETY: state.0 came from this FMU.
        Status::from_raw(unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut state.0) })
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Status {
        // SAFETY: state.0 came from this FMU.
        Status::from_raw(unsafe { (self.f().fmi2SetFMUstate)(self.component, state.0) })
    }

    /// `fmi2FreeFMUstate` (consumes the state).
    pub fn free_fmu_state(&mut self, state: FmuState) -> Status {
        let mut p = state.0;
        // SAFETY: p came from this FMU and is freed once.
        Status::from_raw(unsafe { (self.f().fmi2FreeFMUstate)(self.component, &mut p) })
    }

    /// `fmi2SerializedFMUstateSize`, bytes.
    pub fn serialized_fmu_state_size(&self, state: &FmuState) -> Result<usize, Status> {
        let mut n: usize = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2SerializedFMUstateSize)(self.component, state.0, &mut n) };
        Status::from_raw(s).check().map(|_| n)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&self, state: &FmuState) -> Result<Vec<u8>, Status> {
        let n = self.serialized_fmu_state_size(state)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf has n bytes.
        let s = unsafe {
            (self.f().fmi2SerializeFMUstate)(
                self.component,
                state.0,
                buf.as_mut_ptr() as *mut fmi2Byte,
                n,
            )
        };
        Status::from_raw(s).check().map(|_| buf)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes has bytes.len() bytes; st is a valid out pointer.
        let s = unsafe {
            (self.f().fmi2DeSerializeFMUstate)(
                self.component,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        Status::from_raw(s).check().map(|_| FmuState(st))
    }
}
