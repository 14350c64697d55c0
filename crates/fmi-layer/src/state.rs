//! FMU states: in-memory snapshots for fmi2Get/SetFMUstate and their serialized form.
//!
//! Blob layout (all integers little-endian):
//!
//! | bytes        | field                                                   |
//! |--------------|---------------------------------------------------------|
//! | 8            | magic `FMI2CSst`                                        |
//! | 4            | format version (u32), currently 2                       |
//! | 4            | GUID length g (u32)                                     |
//! | g            | GUID of the FMU that wrote the blob (UTF-8)             |
//! | 8            | payload length p (u64)                                  |
//! | p            | payload: the [`Snapshot`] encoded with postcard (serde) |
//! | 4            | CRC-32 of every byte before it                          |
//!
//! The payload is the model's fields one by one through serde; no pointer or padding is ever
//! copied, so a blob restores into a fresh process.

use serde::{Deserialize, Serialize};

use crate::model::{Experiment, Interface, Model};

const MAGIC: &[u8; 8] = b"FMI2CSst";
/// 2: the controller's configuration is laid out in its option table's order.
pub const FORMAT_VERSION: u32 = 2;

/// The FMI state of an instance as a snapshot holds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    /// Model Exchange: discrete states may change, relations are not frozen.
    EventMode,
    /// Model Exchange: the host integrates the continuous states.
    ContinuousTimeMode,
}

impl Phase {
    /// Whether an instance of `interface` can be in this state.
    pub fn belongs_to(self, interface: Interface) -> bool {
        match self {
            Self::StepComplete | Self::StepFailed => interface == Interface::CoSimulation,
            Self::EventMode | Self::ContinuousTimeMode => interface == Interface::ModelExchange,
            _ => true,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "Initialization Mode",
            Self::StepComplete => "Step Complete",
            Self::StepFailed => "Step Failed",
            Self::Terminated => "Terminated",
            Self::Error => "Error",
            Self::EventMode => "Event Mode",
            Self::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }
}

/// Everything that fmi2SetFMUstate restores.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Snapshot<M: Model> {
    pub phase: Phase,
    pub time: f64,
    pub experiment: Experiment,
    pub model: M,
}

/// Why a blob was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BlobError {
    #[error("the blob is {0} bytes, too short for a serialized FMU state")]
    TooShort(usize),
    #[error(
        "the blob does not start with this FMU's serialized-state marker: it is not a serialized FMU state of this FMU"
    )]
    BadMagic,
    #[error("the blob has format version {0}; this FMU reads version {FORMAT_VERSION}")]
    Version(u32),
    #[error("the blob was written by an FMU with GUID {found}, not this one ({expected})")]
    ForeignGuid { found: String, expected: String },
    #[error("the blob is {actual} bytes but its header describes {expected} bytes")]
    Length { actual: usize, expected: u128 },
    #[error("the blob's checksum does not match its content: it is corrupted")]
    Checksum,
    #[error("the blob's content does not decode as this FMU's state: {0}")]
    Payload(String),
    #[error("the restored state is inconsistent: {0}")]
    Inconsistent(String),
}

pub fn serialize<M: Model>(snapshot: &Snapshot<M>, guid: &str) -> Vec<u8> {
    let payload = postcard::to_stdvec(snapshot).expect("model state serializes");
    let mut blob = Vec::with_capacity(32 + guid.len() + payload.len());
    blob.extend_from_slice(MAGIC);
    blob.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    blob.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    blob.extend_from_slice(guid.as_bytes());
    blob.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    blob.extend_from_slice(&payload);
    let crc = crc32fast::hash(&blob);
    blob.extend_from_slice(&crc.to_le_bytes());
    blob
}

fn take<'a>(bytes: &mut &'a [u8], n: usize, total: usize) -> Result<&'a [u8], BlobError> {
    if bytes.len() < n {
        return Err(BlobError::TooShort(total));
    }
    let (head, rest) = bytes.split_at(n);
    *bytes = rest;
    Ok(head)
}

/// The GUID and the payload of a blob whose frame (marker, version, lengths, checksum) is sound.
fn frame(blob: &[u8]) -> Result<(&[u8], &[u8]), BlobError> {
    let total = blob.len();
    let mut rest = blob;
    if take(&mut rest, 8, total)? != MAGIC {
        return Err(BlobError::BadMagic);
    }
    let version = u32::from_le_bytes(take(&mut rest, 4, total)?.try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(BlobError::Version(version));
    }
    let guid_len = u32::from_le_bytes(take(&mut rest, 4, total)?.try_into().expect("4 bytes")) as usize;
    let found = take(&mut rest, guid_len, total)?;
    let payload_len = u64::from_le_bytes(take(&mut rest, 8, total)?.try_into().expect("8 bytes"));
    let expected = (total - rest.len()) as u128 + payload_len as u128 + 4;
    if expected != total as u128 {
        return Err(BlobError::Length { actual: total, expected });
    }
    let (body, crc) = blob.split_at(total - 4);
    if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().expect("4 bytes")) {
        return Err(BlobError::Checksum);
    }
    Ok((found, &rest[..payload_len as usize]))
}

/// The state of the call sequence a blob was saved in: what a host that only sees statuses
/// cannot always tell (a step refused, or failed).
pub fn phase_of(blob: &[u8]) -> Result<Phase, BlobError> {
    let (_, payload) = frame(blob)?;
    postcard::take_from_bytes::<Phase>(payload).map(|(phase, _)| phase).map_err(|e| BlobError::Payload(e.to_string()))
}

pub fn deserialize<M: Model>(blob: &[u8], guid: &str) -> Result<Snapshot<M>, BlobError> {
    let (found, payload) = frame(blob)?;
    if found != guid.as_bytes() {
        return Err(BlobError::ForeignGuid {
            found: String::from_utf8_lossy(found).into_owned(),
            expected: guid.to_owned(),
        });
    }
    let (snapshot, unread): (Snapshot<M>, _) =
        postcard::take_from_bytes(payload).map_err(|e| BlobError::Payload(e.to_string()))?;
    if !unread.is_empty() {
        return Err(BlobError::Payload(format!("{} bytes left over after the state", unread.len())));
    }
    snapshot.model.check_restored().map_err(BlobError::Inconsistent)?;
    if !snapshot.time.is_finite() {
        return Err(BlobError::Inconsistent(format!("time {} is not finite", snapshot.time)));
    }
    Ok(snapshot)
}
