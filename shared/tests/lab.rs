//! The control-law lab's core (`swarm_core::lab`, paper §VI). Without noise the mean PD
//! step response (Kp 4, Kd 1) is a point-mass response: the one of our integrator (rapier
//! 0.36: the force integrated over 4 substeps, the damping applied once per step) to 0.05
//! step, and the notes' Box2D one (docs/notes/sandbox-control-laws.md §3.3: rises 10 → 90 %
//! in 26.2 steps, overshoots 1.11 % and settles within 2 % in 40) within 1.1 steps, 0.5
//! points and 1 step. A seed replays bit for bit, the hybrids switch as their flags and
//! thresholds say, and `lab-box.json` loads with every check and lays out the demos' grids.

use swarm_core::controller::pd::PdGains;
use swarm_core::lab::metrics::{hybrid_summary, mean_steps, step_response, StepResponse};
use swarm_core::lab::{LabRun, LabSetup, MEAN_HALF_PERIOD_RECORDED};

const DT: f64 = 1.0 / 60.0;

/// One step of Box2DWeb's integrator (the notes' model): v ← (v + dt·u/m)·(1 − dt·c),
/// x ← x + dt·v.
fn box2d(x: f64, v: f64, a: f64) -> (f64, f64) {
    let v = (v + DT * a) * (1.0 - DT);
    (x + DT * v, v)
}

/// One step of rapier's: four substeps of v ← v + h·a, x ← x + h·v, then the damping
/// v ← v/(1 + dt·c′) with c′ = c/(1 − dt·c) (dynamics.rs), for c = 1.
fn rapier(x: f64, v: f64, a: f64) -> (f64, f64) {
    let h = DT / 4.0;
    let (mut x, mut v) = (x, v);
    for _ in 0..4 {
        v += h * a;
        x += h * v;
    }
    (x, v / (1.0 + DT / (1.0 - DT)))
}

/// A 5 m step from rest of one disc of r 0.2, density 1, damping 1: u is computed from the
/// state after a step and applied on the next. Row 0 is the step's row.
fn point_mass(kp: f64, kd: f64, step: fn(f64, f64, f64) -> (f64, f64)) -> StepResponse {
    let m = std::f64::consts::PI * 0.04;
    let (mut x, mut v) = (0.0, 0.0);
    let mut rows = vec![x];
    for _ in 1..200 {
        let u = kp * (5.0 - x) - kd * v;
        (x, v) = step(x, v, u / m);
        rows.push(x);
    }
    step_response(&rows, 0.0, 5.0)
}

#[test]
fn the_box2d_point_mass_gives_the_notes_numbers() {
    let r = point_mass(4.0, 1.0, box2d);
    assert!((r.rise.unwrap() - 26.2).abs() < 0.05, "{r:?}");
    assert!((r.overshoot_pct - 1.11).abs() < 0.01, "{r:?}");
    assert_eq!(r.settling, Some(40), "{r:?}");
}

/// Noise-free, the swarm's mean follows the point mass of our integrator to 0.05 step in
/// rise and 0.02 points of overshoot; against the notes' Box2D model the tolerance is
/// 1.1 steps of rise, 0.5 points of overshoot and 1 step of settling: rapier advances a
/// body by 5/8 of dt²·a in the step a force starts (Box2D by all of it, damped), which
/// makes the response one step quicker and a little less damped.
#[test]
fn without_noise_the_mean_moves_like_the_point_mass() {
    let setup = LabSetup::mean(PdGains::MEAN_DEMO, MEAN_HALF_PERIOD_RECORDED, 2).with_noise(0.0);
    let samples = LabRun::new(setup, 1).run_to_end();
    let steps = mean_steps(&setup, &samples);
    assert_eq!(steps.len(), 4, "two steps, x and y");
    let ours = point_mass(4.0, 1.0, rapier);
    for (k, axis, r) in steps {
        let rise = r.rise.unwrap();
        assert!(
            (rise - ours.rise.unwrap()).abs() < 0.05,
            "step {k} {axis}: {r:?} vs {ours:?}"
        );
        assert!(
            (r.overshoot_pct - ours.overshoot_pct).abs() < 0.02,
            "step {k} {axis}: {r:?}"
        );
        assert_eq!(r.settling, ours.settling, "step {k} {axis}: {r:?}");
        assert!((rise - 26.2).abs() < 1.1, "step {k} {axis}: {r:?}");
        assert!((r.overshoot_pct - 1.11).abs() < 0.5, "step {k} {axis}: {r:?}");
        assert!(r.settling.unwrap().abs_diff(40) <= 1, "step {k} {axis}: {r:?}");
    }
}

#[test]
fn a_seed_replays_bit_for_bit_and_seeds_differ() {
    let setup = LabSetup::hybrid_coded(50, 120);
    let a = LabRun::new(setup, 7).run_to_end();
    assert_eq!(a, LabRun::new(setup, 7).run_to_end());
    assert_ne!(a, LabRun::new(setup, 8).run_to_end());
    // The first step applies nothing; afterwards each tick applies the previous one's u.
    assert_eq!(a[0].applied, swarm_core::Vec2::ZERO);
    for w in a.windows(2) {
        assert!((w[1].applied - w[0].control).length() < 0.02, "{:?}", w);
    }
}

#[test]
fn the_hybrids_flags_follow_their_thresholds() {
    // The coded hybrid with W = 0: σx² starts at 1.94, below σ²max 4, so never switches.
    let calm = LabRun::new(LabSetup::hybrid_coded(100, 200).with_noise(0.0), 1).run_to_end();
    assert_eq!(hybrid_summary(&calm).entries_x, 0);
    // Alg. 1 with a band below the start variances: both flags set on the first tick, and
    // y's goal is the wall's while x's is too.
    let mut setup = LabSetup::hybrid_paper(100, 30);
    if let swarm_core::lab::Law::Hybrid { rule, .. } = &mut setup.law {
        *rule = swarm_core::controller::hysteresis::ThresholdRule::Fixed { max: 0.5, min: 0.1 };
    }
    let s = LabRun::new(setup, 1).step();
    assert!(s.flags.x && s.flags.y, "{s:?}");
    assert_eq!(s.goal, swarm_core::Vec2::splat(0.4));
    assert_eq!(s.band.unwrap().max, 0.5);
}

#[test]
fn the_box_file_loads_with_every_check_and_lays_out_the_demos_worlds() {
    use swarm_core::lab::{world, Layout};
    swarm_core::experiment::load(include_str!("../experiments/lab-box.json")).unwrap_or_else(|e| panic!("{e}"));
    let s = world::scene(Layout::VarianceDemo, 0.5);
    assert_eq!(s.noise_max_force, 0.5);
    assert_eq!(s.robots.len(), 100);
    assert_eq!(s.walls.len(), 4);
    assert_eq!(s.materials.robot_damping_box2d, 1.0);
    // Robot i at (0.5 + (i mod 12)·0.4, 19.5 − floor(i/12)·0.4), force 150 so that
    // Force's ±4·max_force clamp (600 N) is above anything the lab commands.
    let r = &s.robots[13];
    assert!((r.position - swarm_core::Vec2::new(0.9, 19.1)).length() < 1e-5, "{r:?}");
    assert_eq!((r.radius, r.max_force), (0.2, 150.0));
    let mean = world::scene(Layout::MeanDemo, 1.0);
    assert!((mean.robots[0].position.y - 6.5).abs() < 1e-6);
    let dense = world::scene(Layout::Dense, 1.0);
    assert_eq!((dense.robots.len(), dense.robots[0].radius), (200, 0.1));
    assert!((dense.robots[25].position - swarm_core::Vec2::new(0.5, 19.3)).length() < 1e-5);
}
