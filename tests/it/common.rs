//! Small helpers shared by the integration tests.
#![allow(dead_code)]

use wheelrail::roughness::Synthesis;
use wheelrail::solver::RunSettings;

/// Run settings without settling.
pub fn settings(preload_n: f64, sample_rate_hz: f64, duration_s: f64) -> RunSettings {
    settled(preload_n, sample_rate_hz, duration_s, 0.0)
}

/// Run settings with a settling time.
pub fn settled(preload_n: f64, sample_rate_hz: f64, duration_s: f64, settle_s: f64) -> RunSettings {
    RunSettings::builder()
        .preload_n(preload_n)
        .sample_rate_hz(sample_rate_hz)
        .duration_s(duration_s)
        .settle_s(settle_s)
        .build()
        .unwrap()
}

/// A synthesis of `n` samples at `fs`.
pub fn synthesis(speed_m_per_s: f64, fs: f64, n: usize, seed: u64) -> Synthesis {
    Synthesis::builder()
        .speed_m_per_s(speed_m_per_s)
        .sample_rate_hz(fs)
        .samples(n)
        .seed(seed)
        .build()
        .unwrap()
}
