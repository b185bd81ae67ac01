//! The predator game (`experiments/predator.json`): a pursuer that chases the nearest robot
//! on its own (mass 1.8, about 10 units a second); a robot it touches is caught and one at
//! home saved, and either way it leaves the field (not drawn, pushed or counted in the
//! mean); the trial ends when none is left or at the time limit, and its result is the
//! share saved (`percent-saved`), not a time: measured as a time, a trial without a win has
//! none.

use swarm_core::experiment;
use swarm_core::game::{GameDefinition, Measure, ParameterValue, Scene};
use swarm_core::input::{ControlInput, InputLog, InputRun};
use swarm_core::sim::Simulation;
use swarm_core::trial_run::{play_log, End, TrialRules};
use swarm_core::Vec2;

const PREDATOR: &str = include_str!("../../experiments/predator.json");

fn game() -> &'static GameDefinition {
    Box::leak(Box::new(experiment::load(PREDATOR).unwrap()))
}

fn scene(controller: &str) -> Scene {
    game()
        .scene(&ParameterValue::Choice(controller.into()), None, 1)
        .unwrap()
}

/// The scene with only the robots at `at` and the pursuer at `pursuer`.
fn with_robots(at: &[Vec2], pursuer: Vec2) -> Scene {
    let mut s = scene("attractive");
    let template = s.robots[0].clone();
    s.robots = at
        .iter()
        .map(|&position| swarm_core::game::Robot {
            position,
            ..template.clone()
        })
        .collect();
    s.workpieces[0].position = pursuer;
    s
}

#[test]
fn the_file_is_a_predator_game_measured_by_the_share_saved() {
    let g = game();
    assert_eq!(g.measure, Measure::PercentSaved);
    assert_eq!(g.max_ticks, 180 * 60);
    let s = scene("global");
    assert_eq!((s.robots.len(), s.workpieces.len()), (100, 1));
    let p = s.predation.unwrap();
    assert_eq!((p.pursuer, p.force, p.reach), (0, 100.0, 50.0));
    // Every robot starts in the field, clear of home and of the pursuer's start region
    // (the original spawned some in the walls and some already home).
    for r in &s.robots {
        assert!((r.position - p.home_center).length() >= p.home_radius + r.radius);
        assert!(r.position.x >= 0.7 && r.position.x <= 19.3 && r.position.y >= 0.7 && r.position.y <= 19.3);
    }
    let start = s.workpieces[0].position;
    assert!(
        (0.5..=6.5).contains(&start.x) && (14.0..=19.3).contains(&start.y),
        "{start}"
    );
}

#[test]
fn the_pursuer_chases_the_nearest_robot_on_its_own() {
    let near = Vec2::new(12.0, 17.0);
    let far = Vec2::new(18.0, 3.0);
    let mut sim = Simulation::new(with_robots(&[far, near], Vec2::new(8.0, 17.0)), 1);
    for _ in 0..30 {
        sim.step(ControlInput::default());
    }
    let (at, _) = sim.workpiece_pose(0);
    assert!(at.x > 8.5 && (at.y - 17.0).abs() < 0.2, "toward the nearer robot: {at}");
    // Mass 1.8 (0.6² · 5), force 100, damping 5: about 10 units a second at full speed.
    assert!((sim.workpiece_mass(0) - 1.8).abs() < 1e-3);
}

#[test]
fn a_touched_robot_is_caught_and_one_at_home_is_saved_and_both_leave_the_field() {
    let home = Vec2::new(3.35, 16.5);
    let prey = Vec2::new(12.0, 10.0);
    let mut sim = Simulation::new(with_robots(&[home, prey], Vec2::new(12.7, 10.0)), 1);
    sim.step(ControlInput::default());
    assert_eq!(sim.robots_saved(), 1, "a robot inside home is saved at once");
    assert!(!sim.robot_present(0));
    let mut ticks = 1;
    while sim.robot_present(1) && ticks < 120 {
        sim.step(ControlInput::default());
        ticks += 1;
    }
    assert_eq!(
        (sim.robots_saved(), sim.robots_caught()),
        (1, 1),
        "caught after {ticks} ticks"
    );
    assert!(sim.is_won(), "no robot left: the game is over");
    assert_eq!(sim.percent_saved(), 50.0);
    // The caught robot no longer moves or counts toward the swarm's statistics.
    assert!(sim.swarm_moments().is_none());
}

#[test]
fn a_trial_nobody_steers_runs_to_the_time_limit_and_its_result_is_the_share_saved() {
    let g = game();
    // Nobody steers. The pursuer, which like the original's ignores walls, presses against
    // the lower bar under the nearest robot and catches none; nobody is saved.
    let sim = Simulation::for_trial(g, &ParameterValue::Choice("global".into()), None, 3).unwrap();
    let rules = TrialRules {
        idle_pause_ticks: None,
        ..TrialRules::for_people(g)
    };
    let log = InputLog::from_runs(vec![InputRun::keys(g.max_ticks, 0)]);
    let (run, end) = play_log(sim, rules, &log);
    assert_eq!(end, Ok(End::TimeLimit));
    assert_eq!(run.result(Measure::PercentSaved), Some(run.sim().percent_saved()));
    assert_eq!(
        run.result(Measure::CompletionTime),
        None,
        "a time measure has no result without a win"
    );
}

#[test]
fn a_won_trial_has_both_results() {
    let mut s = with_robots(&[Vec2::new(3.35, 16.5), Vec2::new(12.0, 10.0)], Vec2::new(12.7, 10.0));
    s.noise_max_force = 0.0;
    let log = InputLog::from_runs(vec![InputRun::keys(120, 0)]);
    // The log goes on after the win, which the replay stops at.
    let (run, _) = play_log(Simulation::new(s, 1), TrialRules::win_test_only(), &log);
    assert_eq!(run.end(), Some(End::Won));
    assert_eq!(run.result(Measure::PercentSaved), Some(50.0));
    assert_eq!(run.result(Measure::CompletionTime), Some(f64::from(run.tick()) / 60.0));
}
