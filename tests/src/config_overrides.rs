//! The controller's switches and a sweep level overridden from the environment, for the
//! examples that measure and trace our preset (`ours_steps`, `tail_trace`): FALLBACK=0|1,
//! RGLIMIT=ticks (0: none), RHO0=m, and ROBOTS=n, NOISE=W, SHAPE=name as `sweep` sets them.

use swarm_core::controller::config::{ControllerConfig, ObjectShape};

/// The environment variable `key` parsed, if it is set and parses.
pub fn env<T: std::str::FromStr>(key: &str) -> Option<T> {
    std::env::var(key).ok().and_then(|v| v.parse().ok())
}

/// `config` with every override the environment sets.
pub fn from_env(mut c: ControllerConfig) -> ControllerConfig {
    if let Some(v) = env("RHO0") {
        c.rho0 = v;
    }
    if let Some(v) = env::<u32>("RGLIMIT") {
        c.regather_limit_ticks = (v != 0).then_some(v);
    }
    if let Some(v) = env::<u8>("FALLBACK") {
        c.empty_region_fallback = v == 1;
    }
    if let Some(v) = env("ROBOTS") {
        c.robot_count = v;
    }
    if let Some(v) = env("NOISE") {
        c.noise_w = v;
    }
    if let Ok(name) = std::env::var("SHAPE") {
        c = c.with_object(ObjectShape::from_name(&name).expect("SHAPE is one of ObjectShape::NAMES"));
    }
    c
}
