//! The controller's switches and a sweep level overridden from the environment, for the
//! examples that measure and trace our preset (`ours_steps`, `tail_trace`): FALLBACK=0|1,
//! RGLIMIT=ticks (0: none), RHO0=m, and ROBOTS=n, NOISE=W, SHAPE=name as `sweep` sets them;
//! the look-ahead's LA_STALL, LA_PROGRESS, LA_REGRESS, LA_PERIOD, LA_HOLD, LA_HORIZON,
//! LA_GUARD, LA_MARGIN, LA_EPISODE, LA_COOLDOWN (ticks, m; LA_STALL=0 turns it off).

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
    if let Some(mut la) = c.lookahead {
        let set = |v: &mut u32, key| {
            if let Some(x) = env(key) {
                *v = x;
            }
        };
        set(&mut la.stall_ticks, "LA_STALL");
        set(&mut la.period_ticks, "LA_PERIOD");
        set(&mut la.hold_ticks, "LA_HOLD");
        set(&mut la.horizon_ticks, "LA_HORIZON");
        set(&mut la.episode_ticks, "LA_EPISODE");
        set(&mut la.cooldown_ticks, "LA_COOLDOWN");
        if let Some(v) = env("LA_GUARD") {
            la.guard_m = v;
        }
        if let Some(v) = env("LA_MARGIN") {
            la.margin = v;
        }
        if let Some(v) = env("LA_PROGRESS") {
            la.progress_m = v;
        }
        if let Some(v) = env("LA_REGRESS") {
            la.regress_m = v;
        }
        c.lookahead = (la.stall_ticks != 0).then_some(la);
    }
    if let Ok(name) = std::env::var("SHAPE") {
        c = c.with_object(ObjectShape::from_name(&name).expect("SHAPE is one of ObjectShape::NAMES"));
    }
    c
}
