//! The controller's switches and a sweep level overridden from the environment, for the
//! examples that measure and trace our preset (`ours_steps`, `tail_trace`): FALLBACK=0|1,
//! RGLIMIT=ticks (0: none), RHO0=m, and ROBOTS=n, NOISE=W, SHAPE=name as `sweep` sets them;
//! the look-ahead's LA_STALL, LA_PROGRESS, LA_REGRESS, LA_PERIOD, LA_HOLD, LA_HORIZON,
//! LA_GUARD, LA_MARGIN, LA_EPISODE, LA_COOLDOWN (ticks, m; LA_STALL=0 turns it off).

use swarm_core::controller::config::{ControllerConfig, ObjectShape};

/// `*v` replaced by the variable `key`, where it is set.
fn set<T: std::str::FromStr>(v: &mut T, key: &str) {
    if let Some(x) = env(key) {
        *v = x;
    }
}

/// The environment variable `key` parsed, if it is set and parses.
pub fn env<T: std::str::FromStr>(key: &str) -> Option<T> {
    std::env::var(key).ok().and_then(|v| v.parse().ok())
}

/// `config` with every override the environment sets.
pub fn from_env(mut c: ControllerConfig) -> ControllerConfig {
    set(&mut c.rho0, "RHO0");
    if let Some(v) = env::<u32>("RGLIMIT") {
        c.regather_limit_ticks = (v != 0).then_some(v);
    }
    if let Some(v) = env::<u8>("FALLBACK") {
        c.empty_region_fallback = v == 1;
    }
    set(&mut c.robot_count, "ROBOTS");
    set(&mut c.noise_w, "NOISE");
    if let Some(mut la) = c.lookahead {
        set(&mut la.stall_ticks, "LA_STALL");
        set(&mut la.period_ticks, "LA_PERIOD");
        set(&mut la.hold_ticks, "LA_HOLD");
        set(&mut la.horizon_ticks, "LA_HORIZON");
        set(&mut la.episode_ticks, "LA_EPISODE");
        set(&mut la.cooldown_ticks, "LA_COOLDOWN");
        set(&mut la.guard_m, "LA_GUARD");
        set(&mut la.margin, "LA_MARGIN");
        set(&mut la.progress_m, "LA_PROGRESS");
        set(&mut la.regress_m, "LA_REGRESS");
        c.lookahead = (la.stall_ticks != 0).then_some(la);
    }
    if let Ok(name) = std::env::var("SHAPE") {
        c = c.with_object(ObjectShape::from_name(&name).expect("SHAPE is one of ObjectShape::NAMES"));
    }
    c
}
