//! The status every call returns.

/// The status of a call, ordered from best to worst so that folding is `max`: the codes of
/// fmi2Status and fmi3Status alike (FMI 3.0 has no Pending, which this layer never returns).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    /// The status of two things done in one call: the worse of the two (Pending is not folded).
    pub fn fold(self, other: Self) -> Self {
        self.max(other)
    }
}
