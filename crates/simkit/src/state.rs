//! The state vector every plant and the learner share.

/// The state of a four-state plant: (q1, dq1, q2, dq2) for the pendubot, (theta, dtheta, x, dx)
/// for the cart-pole.
pub type State = nalgebra::Vector4<f64>;
