//! Runs a plan's trials on worker threads: each takes the next (group, trial) from a shared
//! counter, so a slow trial (a timeout is 60,000 ticks) does not hold up the others, and
//! the results are the same whatever the number of threads.

use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use swarm_core::controller::ai_trial::{run_journal, AiOutcome};

use super::plan::Plan;

/// What the CSV and the summary need of one trial (not its input log).
#[derive(Clone, Debug, PartialEq)]
pub struct TrialResult {
    pub seed: u64,
    pub outcome: AiOutcome,
    pub ticks: u32,
    pub seconds: f64,
    pub push_ticks: u32,
    pub variance_ticks: u32,
    pub regather_ticks: u32,
    pub stuck_ticks: u32,
}

/// Progress on stderr: a line redrawn in place on a terminal, else a line per 10 %.
pub struct Progress {
    total: usize,
    terminal: bool,
    started: Instant,
    last_draw: Option<Instant>,
    last_decile: usize,
}

impl Progress {
    pub fn new(total: usize, terminal: bool) -> Self {
        Self {
            total,
            terminal,
            started: Instant::now(),
            last_draw: None,
            last_decile: 0,
        }
    }

    fn update(&mut self, done: usize) {
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = elapsed / done.max(1) as f64 * (self.total - done) as f64;
        let line = format!(
            "sweep: {done}/{} trials ({:.0} %), {elapsed:.0} s elapsed, about {eta:.0} s to go",
            self.total,
            100.0 * done as f64 / self.total as f64
        );
        let mut err = std::io::stderr().lock();
        if self.terminal {
            let due = self.last_draw.is_none_or(|t| t.elapsed() > Duration::from_millis(200));
            if due || done == self.total {
                let _ = write!(err, "\r{line}\x1b[K");
                if done == self.total {
                    let _ = writeln!(err);
                }
                self.last_draw = Some(Instant::now());
            }
        } else {
            let decile = done * 10 / self.total;
            if decile > self.last_decile {
                self.last_decile = decile;
                let _ = writeln!(err, "{line}");
            }
        }
    }
}

/// Every trial of the plan, `results[group][trial]`.
pub fn run(plan: &Plan, threads: usize, mut progress: Progress) -> Vec<Vec<TrialResult>> {
    let next = AtomicUsize::new(0);
    let total = plan.total();
    let trials = plan.trials as usize;
    let mut slots: Vec<Option<TrialResult>> = vec![None; total];
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..threads.min(total) {
            let tx = tx.clone();
            let next = &next;
            scope.spawn(move || loop {
                let job = next.fetch_add(1, Ordering::Relaxed);
                if job >= total {
                    break;
                }
                let group = &plan.groups[job / trials];
                let seed = plan.seed_of((job % trials) as u32);
                let t = run_journal(&group.config, &group.planner, seed);
                let result = TrialResult {
                    seed,
                    outcome: t.outcome,
                    ticks: t.ticks,
                    seconds: t.seconds(),
                    push_ticks: t.push_ticks,
                    variance_ticks: t.variance_ticks,
                    regather_ticks: t.regather_ticks,
                    stuck_ticks: t.stuck_ticks,
                };
                if tx.send((job, result)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (done, (job, result)) in rx.iter().enumerate() {
            slots[job] = Some(result);
            progress.update(done + 1);
        }
    });
    let mut flat = slots.into_iter().map(|s| s.expect("every job ran"));
    (0..plan.groups.len())
        .map(|_| flat.by_ref().take(trials).collect())
        .collect()
}
