//! The integration tests, as one test binary: each module is one area of the public API, checked
//! from outside the crate as a caller sees it. One binary links the crate and its dependencies
//! once (20 binaries took 8 of the 9 minutes of `cargo test --all-features` on a fresh clone).
//!
//! `common` holds the fixtures the modules share. `allocation` installs this binary's global
//! allocator, which counts the allocations of each thread for that module's tests; the other
//! modules are unaffected (their counts are never read).

mod common;

mod allocation;
mod architecture;
mod cli;
mod confidence;
mod conformance;
mod defects;
mod discrete_track;
mod exponential;
mod fixed_loop;
mod lateral;
mod limits;
mod mattress;
mod measured_roughness;
mod multiple_wheels;
mod one_solver;
mod outputs;
mod properties;
mod scenario;
mod scenario_studies;
mod sound_hostile;
mod study;
mod time_domain;
