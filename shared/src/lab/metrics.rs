//! The figures taken of a run, defined as the notes measured the original's logs (notes
//! §3.2), on rows: one row per tick, row i the state after step i + 1, and the schedule's
//! segment k the rows [k·H, (k + 1)·H). Segment 0 starts from the start grid, not from a
//! goal, so only segments 1, 2, … count as steps.

use super::run::LabSample;
use super::setup::{LabSetup, Law};

/// A mean step response in rows (= ticks = 1/60 s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResponse {
    /// 10 → 90 % rise, crossings interpolated linearly between rows.
    pub rise: Option<f64>,
    /// 100·(max f − 1) over the segment; negative when the goal was not reached.
    pub overshoot_pct: f64,
    /// From the step row to the row after the last one more than 2 % off; `None` when the
    /// segment's last row is still off.
    pub settling: Option<u32>,
}

/// The first row, interpolated, where `f` reaches `level` (from below).
fn crossing(f: &[f64], level: f64) -> Option<f64> {
    let i = f.iter().position(|&v| v >= level)?;
    if i == 0 {
        return Some(0.0);
    }
    let (a, b) = (f[i - 1], f[i]);
    Some((i - 1) as f64 + (level - a) / (b - a))
}

/// The response of `values` (a segment's rows) to a step from `from` to `to`.
pub fn step_response(values: &[f64], from: f64, to: f64) -> StepResponse {
    let f: Vec<f64> = values.iter().map(|v| (v - from) / (to - from)).collect();
    let rise = crossing(&f, 0.1).zip(crossing(&f, 0.9)).map(|(a, b)| b - a);
    let peak = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let last_off = f.iter().rposition(|v| (v - 1.0).abs() > 0.02);
    let settling = match last_off {
        None => Some(0),
        Some(i) if i + 1 == f.len() => None,
        Some(i) => Some(i as u32 + 1),
    };
    StepResponse {
        rise,
        overshoot_pct: 100.0 * (peak - 1.0),
        settling,
    }
}

/// A variance response: rows from the reference switch to the first row within `BAND`
/// of the new reference, and the mean of σx² over the segment's second half.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VarianceResponse {
    pub from: f64,
    pub to: f64,
    pub reach: Option<u32>,
    pub plateau: f64,
}

/// "Within 10 %" of the new reference: |σx² − σ²ref| ≤ 0.1·σ²ref.
pub const BAND: f64 = 0.1;

pub fn variance_response(values: &[f64], from: f64, to: f64) -> VarianceResponse {
    let reach = values
        .iter()
        .position(|v| (v - to).abs() <= BAND * to)
        .map(|i| i as u32);
    let half = &values[values.len() / 2..];
    VarianceResponse {
        from,
        to,
        reach,
        plateau: half.iter().sum::<f64>() / half.len().max(1) as f64,
    }
}

/// The complete segments 1, 2, … of a run's samples: (segment index, its rows).
pub fn segments<'a>(setup: &LabSetup, samples: &'a [LabSample]) -> impl Iterator<Item = (u32, &'a [LabSample])> {
    let h = setup.half_period.max(1) as usize;
    samples
        .chunks(h)
        .enumerate()
        .skip(1)
        .filter(move |(_, rows)| rows.len() == h)
        .map(|(k, rows)| (k as u32, rows))
}

/// The mean law's steps, x and y separately: (segment, axis 'x' or 'y', response).
pub fn mean_steps(setup: &LabSetup, samples: &[LabSample]) -> Vec<(u32, char, StepResponse)> {
    let Law::Mean { goals, .. } = setup.law else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (k, rows) in segments(setup, samples) {
        let (from, to) = (goals[(k as usize + 1) % 2], goals[k as usize % 2]);
        for axis in ['x', 'y'] {
            let pick = |v: crate::Vec2| f64::from(if axis == 'x' { v.x } else { v.y });
            let values: Vec<f64> = rows.iter().map(|s| pick(s.mean)).collect();
            out.push((k, axis, step_response(&values, pick(from), pick(to))));
        }
    }
    out
}

/// The variance law's reference steps: (segment, response).
pub fn variance_steps(setup: &LabSetup, samples: &[LabSample]) -> Vec<(u32, VarianceResponse)> {
    let Law::Variance { references, .. } = setup.law else {
        return Vec::new();
    };
    segments(setup, samples)
        .map(|(k, rows)| {
            let values: Vec<f64> = rows.iter().map(|s| f64::from(s.var_x)).collect();
            let (from, to) = (references[(k as usize + 1) % 2], references[k as usize % 2]);
            (k, variance_response(&values, f64::from(from), f64::from(to)))
        })
        .collect()
}

/// What a hybrid run did: how often and how long each axis was in variance mode, and the
/// range σx² and σy² covered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridSummary {
    pub entries_x: u32,
    pub entries_y: u32,
    pub ticks_x: u32,
    pub ticks_y: u32,
    pub max_var_x: f64,
    pub max_var_y: f64,
}

pub fn hybrid_summary(samples: &[LabSample]) -> HybridSummary {
    let entries = |on: &dyn Fn(&LabSample) -> bool| {
        let mut count = 0;
        let mut was = false;
        for s in samples {
            count += u32::from(on(s) && !was);
            was = on(s);
        }
        count
    };
    let max = |v: &dyn Fn(&LabSample) -> f32| samples.iter().map(|s| f64::from(v(s))).fold(0.0, f64::max);
    HybridSummary {
        entries_x: entries(&|s| s.flags.x),
        entries_y: entries(&|s| s.flags.y),
        ticks_x: samples.iter().filter(|s| s.flags.x).count() as u32,
        ticks_y: samples.iter().filter(|s| s.flags.y).count() as u32,
        max_var_x: max(&|s| s.var_x),
        max_var_y: max(&|s| s.var_y),
    }
}
