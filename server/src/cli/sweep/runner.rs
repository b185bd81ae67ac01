//! Runs a plan's trials on worker threads: each takes the next (group, trial) from a shared
//! counter, so a slow trial (a timeout is 60,000 ticks) does not hold up the others, and
//! the results are the same whatever the number of threads. [`parallel`] is that pool for
//! any list of jobs (the lab's runs use it too).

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
    /// The command and what it counts: ("sweep", "trials"), ("lab", "runs").
    label: (&'static str, &'static str),
    total: usize,
    terminal: bool,
    started: Instant,
    last_draw: Option<Instant>,
    last_decile: usize,
}

impl Progress {
    pub fn new(label: (&'static str, &'static str), total: usize, terminal: bool) -> Self {
        Self {
            label,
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
            "{}: {done}/{} {} ({:.0} %), {elapsed:.0} s elapsed, about {eta:.0} s to go",
            self.label.0,
            self.total,
            self.label.1,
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

/// `job(0)`, …, `job(total − 1)` on `threads` workers, in index order whatever finishes
/// first.
pub fn parallel<T: Send>(
    total: usize,
    threads: usize,
    mut progress: Progress,
    job: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<T>> = (0..total).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..threads.min(total) {
            let tx = tx.clone();
            let (next, job) = (&next, &job);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= total || tx.send((i, job(i))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (done, (i, result)) in rx.iter().enumerate() {
            slots[i] = Some(result);
            progress.update(done + 1);
        }
    });
    slots.into_iter().map(|s| s.expect("every job ran")).collect()
}

/// Every trial of the plan, `results[group][trial]`.
pub fn run(plan: &Plan, threads: usize, progress: Progress) -> Vec<Vec<TrialResult>> {
    let trials = plan.trials as usize;
    let flat = parallel(plan.total(), threads, progress, |job| {
        let group = &plan.groups[job / trials];
        let seed = plan.seed_of((job % trials) as u32);
        let t = run_journal(&group.config, &group.planner, seed);
        TrialResult {
            seed,
            outcome: t.outcome,
            ticks: t.ticks,
            seconds: t.seconds(),
            push_ticks: t.push_ticks,
            variance_ticks: t.variance_ticks,
            regather_ticks: t.regather_ticks,
            stuck_ticks: t.stuck_ticks,
        }
    });
    let mut flat = flat.into_iter();
    (0..plan.groups.len())
        .map(|_| flat.by_ref().take(trials).collect())
        .collect()
}
