//! The swarm statistics of the visualisation modes (mean, covariance ellipse, convex hull)
//! agree bit for bit between native and wasm: computed on the swarm of a replayed fixture,
//! their hash must equal the one recorded natively (EXPECTED). Runs natively and as wasm
//! under Node.

use swarm_core::games;
use swarm_core::hash::{format_hash, StateHasher};
use swarm_core::sim::Simulation;
use swarm_core::swarm_stats::{convex_hull, Moments, ELLIPSE_SIGMA_SCALE};
use swarm_tests::replay_fixtures;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Recorded natively from the `n100-constant-force` fixture; regenerate with
/// `PRINT_STATS_HASH=1 cargo test -p swarm-tests --test swarm_stats -- --nocapture` after a
/// deliberate change to the simulation or the statistics.
const EXPECTED: &str = "2ea9888cea51f5f4";

#[test]
fn statistics_of_a_replayed_swarm_match_the_native_values() {
    let fixture = replay_fixtures()
        .into_iter()
        .find(|f| f.name == "n100-constant-force")
        .unwrap();
    let r = &fixture.record;
    let mut sim = Simulation::for_trial(
        games::find(&r.game).unwrap(),
        &r.parameter,
        r.variant.as_deref(),
        r.seed,
    )
    .unwrap();
    for input in r.input.iter() {
        sim.step(input);
    }
    let points = sim.robot_positions();
    let m = Moments::of(&points).unwrap();
    let e = m.ellipse(ELLIPSE_SIGMA_SCALE);
    let hull = convex_hull(&points);
    assert!(
        hull.len() >= 3 && e.semi_major > e.semi_minor && e.semi_minor > 0.0,
        "a spread-out swarm"
    );

    let mut h = StateHasher::default();
    for x in [
        m.mean.x,
        m.mean.y,
        m.var_x,
        m.var_y,
        m.cov_xy,
        e.semi_major,
        e.semi_minor,
        e.angle,
    ] {
        h.f32(x);
    }
    h.u32(hull.len() as u32);
    for p in &hull {
        h.f32(p.x);
        h.f32(p.y);
    }
    let got = format_hash(h.finish());
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("PRINT_STATS_HASH").is_some() {
        println!("statistics hash: {got}");
    }
    assert_eq!(got, EXPECTED, "swarm statistics differ from the natively recorded ones");
}
