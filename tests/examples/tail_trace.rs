//! Traces automatic-controller trials in the journal maze and draws one SVG per trial: the
//! walls and goal, the object's path, the swarm mean's path coloured by the controller's
//! mode, and the robots and object at the start of the trial's longest stall (the longest
//! stretch in which the object stayed within 1 m). Prints one line per trial: outcome,
//! time, the stall's span and place, and the modes the controller spent it in. Written to
//! explain the slow and failed trials of docs/controller/tail.md.
//! `cargo run --release -p swarm-tests --example tail_trace -- vi-pf-or docs/controller/tail 9 27 …`
//! (the preset's switches and sweep level overridden as `swarm_tests::config_overrides` reads
//! them, e.g. `SHAPE=long-rect`).

use std::fmt::Write as _;

use swarm_core::controller::ai_trial::AiRun;
use swarm_core::controller::autopilot::Autopilot;
use swarm_core::controller::config::Preset;
use swarm_core::controller::hybrid::{DecisionMode, SolvedPlanner};
use swarm_core::controller::hysteresis::Region;
use swarm_core::controller::layout::MazeLayout;
use swarm_core::controller::world::scene_for;
use swarm_core::games::journal_maze;
use swarm_core::Vec2;

/// One sample every this many ticks (0.5 s): enough for the paths, small files.
const EVERY: u32 = 30;
/// The object counts as stalled while it stays this close to where the stall began, m.
const STALL_RADIUS: f32 = 1.0;

struct Sample {
    tick: u32,
    object: Vec2,
    angle: f32,
    mean: Vec2,
    mode: DecisionMode,
    count: usize,
    region: Option<Region>,
    corner: Option<usize>,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = Preset::from_name(args.first().map_or("vi-pf-or", String::as_str)).expect("a preset name");
    let dir = args.get(1).map_or("docs/controller/tail", String::as_str);
    std::fs::create_dir_all(dir).expect("the output directory");
    let config = swarm_tests::config_overrides::from_env(preset.config());
    let scene = scene_for(&config);
    let planner = SolvedPlanner::for_scene(&scene, &config).expect("the maze has a goal");
    for seed in args.iter().skip(2).map(|s| s.parse::<u64>().expect("a seed")) {
        let pilot = Autopilot::with_planner(config.clone(), planner.clone());
        let mut run = AiRun::new(scene.clone(), pilot, seed, config.timeout_ticks);
        let mut samples = Vec::new();
        let mut robots = Vec::new();
        let mut modes = [0u32; 5];
        let outcome = loop {
            let done = run.step(None);
            let d = *run.pilot().decision().expect("a decision after a tick");
            modes[mode_index(d.mode)] += 1;
            let tick = run.sim().tick();
            if tick.is_multiple_of(EVERY) || done.is_some() {
                let (object, angle) = run.sim().workpiece_pose(0);
                let n = run.sim().robot_count();
                robots.push((0..n).map(|i| run.sim().robot_position(i)).collect::<Vec<_>>());
                samples.push(Sample {
                    tick,
                    object,
                    angle,
                    mean: d.mean,
                    mode: d.mode,
                    count: d.count,
                    region: d.region,
                    corner: d.corner,
                });
            }
            if let Some(o) = done {
                break o;
            }
        };
        let (a, b) = longest_stall(&samples);
        let mut stall_modes = [0u32; 5];
        for s in &samples[a..=b] {
            stall_modes[mode_index(s.mode)] += 1;
        }
        let end = samples.last().expect("a sample");
        let pct = |m: [u32; 5], i: usize| 100 * m[i] / m.iter().sum::<u32>().max(1);
        println!(
            "seed {seed:3} {:9} {:7.1} s | modes % push {} var {} regather {} stuck {} | stall {:.0}–{:.0} s at object ({:.1}, {:.1}), mean ({:.1}, {:.1}) n={}: push {} var {} regather {} stuck {} % | end object ({:.1}, {:.1}) mean ({:.1}, {:.1}) n={}",
            outcome.as_str(),
            f64::from(end.tick) / 60.0,
            pct(modes, 0),
            pct(modes, 1),
            pct(modes, 2),
            pct(modes, 3),
            f64::from(samples[a].tick) / 60.0,
            f64::from(samples[b].tick) / 60.0,
            samples[a].object.x,
            samples[a].object.y,
            samples[(a + b) / 2].mean.x,
            samples[(a + b) / 2].mean.y,
            samples[(a + b) / 2].count,
            pct(stall_modes, 0),
            pct(stall_modes, 1),
            pct(stall_modes, 2),
            pct(stall_modes, 3),
            end.object.x,
            end.object.y,
            end.mean.x,
            end.mean.y,
            end.count,
        );
        let mid = &samples[(a + b) / 2];
        let counts = [
            Region::Main(0),
            Region::Main(1),
            Region::Main(2),
            Region::Transfer(0),
            Region::Transfer(1),
        ]
        .map(|r| MazeLayout::JOURNAL.count_in(r, &robots[(a + b) / 2]));
        println!(
            "         at the stall's middle: region {:?}, corner {:?}, robots in M0 M1 M2 T0 T1 {counts:?}",
            mid.region, mid.corner
        );
        // The robots at the stall's middle: where the swarm sits while the object waits.
        let snap = (a + b) / 2;
        let title = format!(
            "{} seed {seed}: {} at {:.1} s; robots at {:.0} s (stall {:.0}–{:.0} s)",
            preset.name(),
            outcome.as_str(),
            f64::from(end.tick) / 60.0,
            f64::from(samples[snap].tick) / 60.0,
            f64::from(samples[a].tick) / 60.0,
            f64::from(samples[b].tick) / 60.0,
        );
        let svg = picture(&scene, &samples, &robots[snap], &samples[snap], &title);
        let path = format!("{dir}/{}-seed{seed}.svg", preset.name());
        std::fs::write(&path, svg).expect("write the picture");
    }
}

fn mode_index(mode: DecisionMode) -> usize {
    match mode {
        DecisionMode::Push => 0,
        DecisionMode::Variance => 1,
        DecisionMode::Regather => 2,
        DecisionMode::Stuck => 3,
        DecisionMode::Failed => 4,
    }
}

fn colour(mode: DecisionMode) -> &'static str {
    ["#2a2", "#27d", "#e80", "#d22", "#000"][mode_index(mode)]
}

/// The longest run of samples `a..=b` in which the object stays within [`STALL_RADIUS`] of
/// its place at `a`.
fn longest_stall(samples: &[Sample]) -> (usize, usize) {
    let mut best = (0, 0);
    let mut a = 0;
    for b in 0..samples.len() {
        if (samples[b].object - samples[a].object).length() > STALL_RADIUS {
            a = b;
        }
        if b - a > best.1 - best.0 {
            best = (a, b);
        }
    }
    best
}

fn picture(scene: &swarm_core::game::Scene, samples: &[Sample], robots: &[Vec2], at: &Sample, title: &str) -> String {
    let mut s = String::from(
        "<svg xmlns='http://www.w3.org/2000/svg' width='420' height='450' viewBox='0 -1.5 20 21.5' font-family='sans-serif'>",
    );
    let _ = write!(s, "<text x='0.2' y='-0.6' font-size='0.6'>{title}</text>");
    s += "<rect width='20' height='20' fill='#f6f6f6'/>";
    let (g, h) = (journal_maze::GOAL_CENTER, journal_maze::GOAL_HALF);
    let _ = write!(
        s,
        "<rect x='{}' y='{}' width='{}' height='{}' fill='#cfc'/>",
        g.x - h,
        g.y - h,
        2.0 * h,
        2.0 * h
    );
    for w in &scene.walls {
        let _ = write!(
            s,
            "<rect x='{:.2}' y='{:.2}' width='{:.2}' height='{:.2}' fill='#555'/>",
            w.center.x - w.half.x,
            w.center.y - w.half.y,
            2.0 * w.half.x,
            2.0 * w.half.y
        );
    }
    // At most about 400 points per path keeps a 1000 s trial's picture small.
    let every = samples.len().div_ceil(400).max(1);
    let samples: Vec<&Sample> = samples.iter().step_by(every).collect();
    // The mean's path, one polyline per run of equal mode.
    let mut i = 0;
    while i + 1 < samples.len() {
        let mode = samples[i].mode;
        let mut pts = format!("{:.2},{:.2}", samples[i].mean.x, samples[i].mean.y);
        let mut j = i + 1;
        while j < samples.len() {
            let _ = write!(pts, " {:.2},{:.2}", samples[j].mean.x, samples[j].mean.y);
            if samples[j].mode != mode {
                break;
            }
            j += 1;
        }
        let _ = write!(
            s,
            "<polyline points='{pts}' fill='none' stroke='{}' stroke-width='0.08' stroke-opacity='0.6'/>",
            colour(mode)
        );
        i = j;
    }
    let obj: Vec<String> = samples
        .iter()
        .map(|p| format!("{:.2},{:.2}", p.object.x, p.object.y))
        .collect();
    let _ = write!(
        s,
        "<polyline points='{}' fill='none' stroke='#000' stroke-width='0.12'/>",
        obj.join(" ")
    );
    for r in robots {
        let _ = write!(s, "<circle cx='{:.2}' cy='{:.2}' r='0.15' fill='#55f'/>", r.x, r.y);
    }
    let hex: Vec<String> = (0..6)
        .map(|k| {
            let t = at.angle + k as f32 * std::f32::consts::FRAC_PI_3;
            format!("{:.2},{:.2}", at.object.x + 1.5 * t.cos(), at.object.y + 1.5 * t.sin())
        })
        .collect();
    let _ = write!(
        s,
        "<polygon points='{}' fill='#a63' fill-opacity='0.7' stroke='#000' stroke-width='0.05'/>",
        hex.join(" ")
    );
    let _ = write!(
        s,
        "<circle cx='{:.2}' cy='{:.2}' r='0.3' fill='{}' stroke='#fff' stroke-width='0.06'/>",
        at.mean.x,
        at.mean.y,
        colour(at.mode)
    );
    s += "<g font-size='0.55'><text x='0.3' y='19.7'><tspan fill='#2a2'>push</tspan> <tspan fill='#27d'>variance</tspan> <tspan fill='#e80'>re-gather</tspan> <tspan fill='#d22'>stuck</tspan> · black: object</text></g>";
    s += "</svg>\n";
    s
}
