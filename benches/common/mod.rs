//! Helpers shared by the benchmarks.
// Each bench file includes this module and uses a part of it.
#![allow(dead_code)]

use criterion::{BenchmarkGroup, measurement::WallTime};
use std::time::Duration;

/// Deterministic pseudo-random numbers in [0, 1) (no RNG dependency in benches).
pub fn uniform(i: usize, salt: u64) -> f64 {
    let mut x = (i as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ salt;
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 29;
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// Short measurements, so that `cargo bench` as a whole takes a few minutes: 1 s of
/// warm-up, 3 s of measurement, `samples` samples.
pub fn short(g: &mut BenchmarkGroup<'_, WallTime>, samples: usize) {
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(samples);
}
