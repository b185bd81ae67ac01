//! A linear axis with "nice" ticks (1, 2 or 5 × 10^k apart), where they fall and how they
//! are labelled: numbers only, no markup.

/// A "nice" tick step (1, 2 or 5 × 10^k) giving about `target` ticks over `span`.
fn nice_step(span: f64, target: f64) -> f64 {
    if span <= 0.0 || !span.is_finite() {
        return 1.0;
    }
    let raw = span / target;
    let magnitude = 10f64.powf(raw.log10().floor());
    let fraction = raw / magnitude;
    let nice = if fraction <= 1.0 {
        1.0
    } else if fraction <= 2.0 {
        2.0
    } else if fraction <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// A linear axis from `lo` to `hi`, ticked every `step` from `first`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    step: f64,
    first: f64,
}

impl Axis {
    /// From a nice value at or below `lo` to one at or above `hi` (at least one unit
    /// above `lo`), with about `target` ticks: an axis of measured values.
    pub fn nice(lo: f64, hi: f64, target: f64) -> Self {
        let hi = if hi > lo { hi } else { lo + 1.0 };
        let step = nice_step(hi - lo, target);
        let lo = (lo / step).floor() * step;
        Self {
            lo,
            hi: (hi / step).ceil() * step,
            step,
            first: lo,
        }
    }

    /// Exactly `lo` to `hi`, a domain of whole numbers (a parameter's), with about `target`
    /// ticks at the multiples of a nice whole step within it.
    pub fn whole_numbers(lo: f64, hi: f64, target: f64) -> Self {
        let step = nice_step(hi - lo, target).max(1.0);
        Self {
            lo,
            hi,
            step,
            first: (lo / step).ceil() * step,
        }
    }

    /// The ticks' values, lowest first. Each is `first` plus a whole number of steps, so
    /// no rounding error accumulates along the axis.
    pub fn ticks(&self) -> impl Iterator<Item = f64> + '_ {
        let steps = ((self.hi - self.first) / self.step + 1e-9).floor();
        let count = if steps >= 0.0 { steps as usize + 1 } else { 0 };
        (0..count).map(move |i| self.first + i as f64 * self.step)
    }

    /// Where `v` lies between `lo` (0) and `hi` (1); the middle for an axis of no extent.
    pub fn frac(&self, v: f64) -> f64 {
        if self.hi > self.lo {
            (v - self.lo) / (self.hi - self.lo)
        } else {
            0.5
        }
    }

    /// A tick's label: as many decimals as the step needs, none for whole values ("100",
    /// "2.5", "0.2", never "3.0").
    pub fn label(&self, v: f64) -> String {
        let decimals = (-self.step.log10().floor()).max(0.0) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(100.0, 5.0), 20.0);
        assert_eq!(nice_step(499.0, 5.0), 100.0);
        assert_eq!(nice_step(7.0, 5.0), 2.0);
        assert_eq!(nice_step(0.0, 5.0), 1.0);
    }

    #[test]
    fn a_nice_axis_reaches_past_its_values() {
        let axis = Axis::nice(0.0, 93.0, 6.0);
        assert_eq!((axis.lo, axis.hi), (0.0, 100.0));
        let ticks: Vec<f64> = axis.ticks().collect();
        assert_eq!(ticks, [0.0, 20.0, 40.0, 60.0, 80.0, 100.0]);
        assert_eq!(axis.frac(50.0), 0.5);
        // No extent: one unit up.
        assert_eq!(Axis::nice(0.0, 0.0, 5.0).hi, 1.0);
    }

    #[test]
    fn a_domain_keeps_its_ends_and_ticks_whole_numbers_inside() {
        let axis = Axis::whole_numbers(1.0, 500.0, 5.0);
        assert_eq!((axis.lo, axis.hi), (1.0, 500.0));
        let ticks: Vec<f64> = axis.ticks().collect();
        assert_eq!(ticks, [100.0, 200.0, 300.0, 400.0, 500.0]);
        let small: Vec<f64> = Axis::whole_numbers(0.0, 2.0, 5.0).ticks().collect();
        assert_eq!(small, [0.0, 1.0, 2.0], "no half steps in whole numbers");
        assert_eq!(Axis::whole_numbers(3.0, 3.0, 5.0).frac(3.0), 0.5);
    }

    #[test]
    fn labels_have_the_decimals_of_the_step() {
        let tenths = Axis::nice(0.0, 1.0, 5.0);
        let labels: Vec<String> = tenths.ticks().map(|t| tenths.label(t)).collect();
        assert_eq!(labels, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        let hundreds = Axis::whole_numbers(1.0, 500.0, 5.0);
        assert_eq!(hundreds.label(300.0), "300");
        assert_eq!(Axis::nice(0.0, 0.1, 5.0).label(0.04), "0.04");
    }
}
