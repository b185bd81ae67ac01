//! The beam search: every decision, each of the beam's trials tries every action for the
//! decision's ticks; the children that won end the search (the earliest win, ties in their
//! fixed order), the rest are ranked by progress, one per (progress, swarm cell) bucket so
//! the beam keeps swarms regrouping beside the greediest pushes, and the best go on.

use std::collections::HashSet;

use crate::game::{GameDefinition, GameError, ParameterValue};
use crate::sim::Simulation;
use crate::trial_run::{End, State, TrialRules, TrialRun};

use super::actions::{self, Action};
use super::progress::Progress;

/// How the search runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Trials kept from one decision to the next.
    pub beam: usize,
    /// Ticks an action is held.
    pub hold_ticks: u32,
    /// The budget: candidates simulated (one action held from one trial) at most.
    pub candidates: u64,
    /// Threads simulating a decision's candidates (the result does not depend on it).
    pub threads: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            beam: 4,
            hold_ticks: 60,
            candidates: 200_000,
            threads: 1,
        }
    }
}

/// What the search found: a trial ended by a win, or (budget spent, or no way found) the best
/// trial played on to the time limit.
#[derive(Clone)]
pub struct Found {
    pub run: TrialRun,
    /// Candidates simulated.
    pub candidates: u64,
    /// Ticks simulated in all.
    pub simulated_ticks: u64,
    /// Decisions taken.
    pub decisions: u32,
    /// The progress measure's distance still to go where the kept trial was chosen (before a
    /// lost one is played on): what the CLI prints, so a search that did not win says how
    /// close it came.
    pub left: f32,
}

impl Found {
    pub fn won(&self) -> bool {
        self.run.end() == Some(End::Won)
    }
}

#[derive(Clone)]
struct Node {
    run: TrialRun,
    cost: f32,
    last: Action,
}

/// The searches a plan tries, each with an equal share of the budget: the given beam and
/// hold, half the hold (finer steering: one robot onto its goal), and twice the beam at a
/// quarter of the hold (the pointer games' short presses). No one setting wins every game.
fn schedule(options: Options) -> [Options; 3] {
    let share = options.candidates / 3;
    [
        Options {
            candidates: share,
            ..options
        },
        Options {
            candidates: share,
            hold_ticks: (options.hold_ticks / 2).max(1),
            ..options
        },
        Options {
            candidates: share,
            beam: options.beam * 2,
            hold_ticks: (options.hold_ticks / 4).max(1),
            ..options
        },
    ]
}

/// Plans a trial of `game` at `parameter` (and `variant`) on `seed` under a person's rules:
/// the earliest win of the [`schedule`]'s searches (the first among equals), else the one
/// that came closest. `stop(part)` is asked between decisions: whether the share `part`
/// (0 to 1) of a wall-clock budget is spent, the searches running one after the other, each
/// to its part (`|_| false` for a budget in candidates alone, which is reproducible).
pub fn plan(
    game: &GameDefinition,
    parameter: &ParameterValue,
    variant: Option<&str>,
    seed: u64,
    options: Options,
    stop: &(dyn Fn(f64) -> bool + Sync),
) -> Result<Found, GameError> {
    let mut best: Option<(Found, Option<Action>)> = None;
    let (mut candidates, mut simulated, mut decisions) = (0, 0, 0);
    let searches = schedule(options);
    for (i, attempt) in searches.iter().enumerate() {
        // The i-th search may run until its share of a wall-clock budget is spent.
        let part = (i + 1) as f64 / searches.len() as f64;
        let (found, last) = search(game, parameter, variant, seed, *attempt, &|| stop(part))?;
        candidates += found.candidates;
        simulated += found.simulated_ticks;
        decisions += found.decisions;
        let better = match &best {
            None => true,
            Some((b, _)) => match (found.won(), b.won()) {
                (true, true) => found.run.tick() < b.run.tick(),
                (true, false) => true,
                (false, true) => false,
                (false, false) => found.left < b.left,
            },
        };
        if better {
            best = Some((found, last));
        }
    }
    let (mut found, last) = best.expect("a schedule has searches");
    let before = found.simulated_ticks;
    if let Some(last) = last {
        play_on(&mut found, last);
    }
    simulated += found.simulated_ticks - before;
    (found.candidates, found.simulated_ticks, found.decisions) = (candidates, simulated, decisions);
    Ok(found)
}

/// One beam search; the found trial (its progress cost where it ended in `left`) and, if it
/// is still running, the action it last held.
fn search(
    game: &GameDefinition,
    parameter: &ParameterValue,
    variant: Option<&str>,
    seed: u64,
    options: Options,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<(Found, Option<Action>), GameError> {
    let sim = Simulation::for_trial(game, parameter, variant, seed)?;
    let progress = Progress::of(sim.scene());
    let all = actions::all(sim.scene().input);
    let start = TrialRun::new(sim, TrialRules::for_people(game));
    let cost = progress.cost(start.sim());
    let mut beam = vec![Node {
        run: start,
        cost,
        last: all[0],
    }];
    let (mut candidates, mut simulated, mut decisions) = (0u64, 0u64, 0u32);
    // The closest trial ever seen, running or ended (the first among equals): the beam keeps
    // only children, so without it a search given more candidates could end worse.
    let mut closest: Option<Node> = None;
    loop {
        let jobs: Vec<(usize, Action)> = (0..beam.len()).flat_map(|n| all.iter().map(move |&a| (n, a))).collect();
        if beam.is_empty() || candidates + jobs.len() as u64 > options.candidates || stop() {
            break;
        }
        candidates += jobs.len() as u64;
        decisions += 1;
        let children = simulate(&beam, &jobs, &progress, options);
        simulated += children.iter().map(|c| u64::from(c.run.tick())).sum::<u64>()
            - jobs.iter().map(|&(n, _)| u64::from(beam[n].run.tick())).sum::<u64>();
        // The earliest win, in the children's fixed order among equals.
        if let Some(won) = children
            .iter()
            .filter(|c| c.run.end() == Some(End::Won))
            .min_by_key(|c| c.run.tick())
        {
            return Ok((
                Found {
                    run: won.run.clone(),
                    candidates,
                    simulated_ticks: simulated,
                    decisions,
                    left: f32::NEG_INFINITY,
                },
                None,
            ));
        }
        // The first child closer than any trial before it, cloned once.
        let mut nearer = None;
        let mut nearest = closest.as_ref().map_or(f32::INFINITY, |b| b.cost);
        for (i, child) in children.iter().enumerate() {
            if child.cost < nearest || (closest.is_none() && nearer.is_none()) {
                (nearest, nearer) = (child.cost, Some(i));
            }
        }
        if let Some(i) = nearer {
            closest = Some(children[i].clone());
        }
        let mut ranked: Vec<(usize, Node)> = Vec::new();
        for (i, child) in children.into_iter().enumerate() {
            if child.run.state() == State::Running {
                ranked.push((i, child));
            }
        }
        ranked.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost).then(a.0.cmp(&b.0)));
        let mut seen = HashSet::new();
        beam = ranked
            .into_iter()
            .filter(|(_, c)| seen.insert(bucket(c)))
            .take(options.beam)
            .map(|(_, c)| c)
            .collect();
    }
    // No win: the closest trial seen (played on by `plan` if it is the one kept and still
    // running), else the start.
    let best = closest.unwrap_or_else(|| beam.swap_remove(0));
    let last = (best.run.state() == State::Running).then_some(best.last);
    Ok((
        Found {
            run: best.run,
            candidates,
            simulated_ticks: simulated,
            decisions,
            left: best.cost,
        },
        last,
    ))
}

/// A person's trial ends only by a win, the time limit or the pause: a trial the budget
/// left running is played on with its last action to the limit.
fn play_on(found: &mut Found, last: Action) {
    while found.run.state() == State::Running {
        let input = actions::input(last, found.run.sim());
        found.run.step(input);
        found.simulated_ticks += 1;
    }
}

fn bucket(node: &Node) -> (i64, i32, i32) {
    let mean = node.run.sim().swarm_moments().map_or(crate::Vec2::ZERO, |m| m.mean);
    ((node.cost * 2.0).floor() as i64, mean.x as i32, mean.y as i32)
}

/// Each job's child, in the jobs' order, on `options.threads` threads.
fn simulate(beam: &[Node], jobs: &[(usize, Action)], progress: &Progress, options: Options) -> Vec<Node> {
    let one = |&(n, action): &(usize, Action)| {
        let mut run = beam[n].run.clone();
        // Keys are held, the pointer stays where it was pressed: one input for the decision.
        let input = actions::input(action, run.sim());
        for _ in 0..options.hold_ticks {
            if run.step(input) != State::Running {
                break;
            }
        }
        let cost = progress.cost(run.sim());
        Node {
            run,
            cost,
            last: action,
        }
    };
    let threads = options.threads.max(1).min(jobs.len().max(1));
    if threads == 1 {
        return jobs.iter().map(one).collect();
    }
    let chunk = jobs.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = jobs
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().map(one).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a planner thread does not panic"))
            .collect()
    })
}
