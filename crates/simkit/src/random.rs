//! The uniform draw of every seeded stream of the project (plant starts, sensor and actuator
//! noise, the learner's weights and exploration), spelled out so that no library change can move
//! a seeded run: ChaCha8 gives the same 64-bit outputs on every platform and rand version.

use rand_core::Rng;

/// Uniform in [-1, 1) from the top 53 bits of one 64-bit output.
pub fn symmetric_unit(rng: &mut impl Rng) -> f64 {
    let unit = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    2.0 * unit - 1.0
}
