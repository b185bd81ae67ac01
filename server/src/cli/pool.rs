//! The research tools' worker pool: jobs on every core (or `--threads`), each worker taking
//! the next job from a shared counter, results in job order whatever finishes first, so the
//! output does not depend on the thread count; and their progress on stderr.

use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The worker threads: `requested` (`--threads`), else one per core; at least one.
pub fn threads(requested: Option<usize>) -> usize {
    requested
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1)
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
