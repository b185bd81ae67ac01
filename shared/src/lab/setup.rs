//! What a lab run is: a world, a noise W, a law with its schedule, and a length. The
//! constructors are the paper's §VI simulations as the notes found them coded
//! (docs/notes/sandbox-control-laws.md); the fields stay public for variations.

use crate::controller::hysteresis::ThresholdRule;
use crate::controller::pd::PdGains;
use crate::Vec2;

use super::world::Layout;

/// The goal half-period of the mean demo as the code meant it (10 s at 60 Hz).
pub const MEAN_HALF_PERIOD_INTENDED: u32 = 600;
/// The same 10 s as the browser ran them: about 200 frames (notes §6 #1).
pub const MEAN_HALF_PERIOD_RECORDED: u32 = 200;
/// The variance demo's reference half-period as meant (20 s) and as recorded (about 350).
pub const VARIANCE_HALF_PERIOD_INTENDED: u32 = 1200;
pub const VARIANCE_HALF_PERIOD_RECORDED: u32 = 350;

/// How the hybrid decides that the swarm is too spread out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HybridFlag {
    /// The code behind the paper's hybrid figure: one flag on σx² only; in variance mode
    /// x's goal is the wall goal's x, y stays on its target (notes §5.1).
    CodedX,
    /// One flag for both axes, set when σx² or σy² exceeds σ²max and cleared when both are
    /// below σ²min; in variance mode the goal is the wall corner (the maze code, notes §5.3).
    Combined,
    /// Alg. 1: a flag per axis, each axis' goal the wall goal while its flag is set.
    PerAxis,
}

/// The control law and its schedule. Every goal alternates between two values each
/// half-period of the run's [`LabSetup::half_period`], starting with the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// u = Kp·(goal − x̄) − Kd·v̄ toward the scheduled goal (the mean demo, paper eq.
    /// PDcontrolPosition).
    Mean { gains: PdGains, goals: [Vec2; 2] },
    /// The variance demo as coded: σ²ref alternates between `references`; x's goal is one of
    /// the four coded values picked by the sign of σx² − σ²ref; u_x adds
    /// `k_var`·(σ²ref − σx²), the term the code calls "Ki" though it is proportional; y is
    /// held at `y_goal`.
    Variance {
        gains: PdGains,
        k_var: f32,
        references: [f32; 2],
        y_goal: f32,
    },
    /// Mean control toward the scheduled target, switched to the wall goal while the flag is
    /// set; the thresholds follow `rule` for the run's n, r and W.
    Hybrid {
        gains: PdGains,
        flag: HybridFlag,
        rule: ThresholdRule,
        targets: [Vec2; 2],
        wall_goal: Vec2,
    },
}

/// One lab run's configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabSetup {
    pub layout: Layout,
    /// Brownian noise W: per robot per tick a force of magnitude U[0, W) (a tenth's grain).
    pub noise_w: f32,
    pub law: Law,
    /// Ticks per schedule half-period.
    pub half_period: u32,
    /// Ticks the run lasts.
    pub ticks: u32,
}

impl LabSetup {
    /// The mean demo: n 100, r 0.2, W 1, goal (5, 5) and (10, 10) alternating; the run
    /// covers the start segment and `steps` complete steps.
    pub fn mean(gains: PdGains, half_period: u32, steps: u32) -> Self {
        Self {
            layout: Layout::MeanDemo,
            noise_w: 1.0,
            law: Law::Mean {
                gains,
                goals: [Vec2::new(5.0, 5.0), Vec2::new(10.0, 10.0)],
            },
            half_period,
            ticks: half_period * (steps + 1),
        }
    }

    /// The variance demo: Kp, "Ki", Kd = 4, 1, 1, σ²ref 0.5 then 1.5, y held at 10, under
    /// noise `w`, for `cycles` reference cycles.
    pub fn variance(w: f32, half_period: u32, cycles: u32) -> Self {
        Self {
            layout: Layout::VarianceDemo,
            noise_w: w,
            law: Law::Variance {
                gains: PdGains::MEAN_DEMO,
                k_var: 1.0,
                references: [0.5, 1.5],
                y_goal: 10.0,
            },
            half_period,
            ticks: 2 * half_period * cycles,
        }
    }

    /// (a) The hybrid as the figure's code ran it: n 100, r 0.2, W 1, x target 7.5 and
    /// 12.5, y 10, one flag on σx² (on above 4, off below 2), variance-mode goal x = 0.
    pub fn hybrid_coded(half_period: u32, ticks: u32) -> Self {
        Self::hybrid(
            Layout::VarianceDemo,
            HybridFlag::CodedX,
            ThresholdRule::Fixed { max: 4.0, min: 2.0 },
            Vec2::new(0.0, 10.0),
            half_period,
            ticks,
        )
    }

    /// (b) The demos' thresholds 1.91 / 0.663 where they switch modes (the maze code's one
    /// flag for both axes, the corner as goal), with the demos' 200 robots of radius 0.1.
    pub fn hybrid_demo(half_period: u32, ticks: u32) -> Self {
        Self::hybrid(
            Layout::Dense,
            HybridFlag::Combined,
            ThresholdRule::Fixed { max: 1.91, min: 0.663 },
            Vec2::splat(0.2 + 0.1),
            half_period,
            ticks,
        )
    }

    /// (c) Alg. 1 per axis with the paper's thresholds (eq. sigMaxMin, 5.2 / 2.7 for n 100,
    /// r 0.2), the wall goal one radius off the left and top walls' faces.
    pub fn hybrid_paper(half_period: u32, ticks: u32) -> Self {
        Self::hybrid(
            Layout::VarianceDemo,
            HybridFlag::PerAxis,
            ThresholdRule::Paper { with_noise: false },
            Vec2::splat(0.2 + 0.2),
            half_period,
            ticks,
        )
    }

    fn hybrid(
        layout: Layout,
        flag: HybridFlag,
        rule: ThresholdRule,
        wall_goal: Vec2,
        half_period: u32,
        ticks: u32,
    ) -> Self {
        Self {
            layout,
            noise_w: 1.0,
            law: Law::Hybrid {
                gains: PdGains::MEAN_DEMO,
                flag,
                rule,
                targets: [Vec2::new(7.5, 10.0), Vec2::new(12.5, 10.0)],
                wall_goal,
            },
            half_period,
            ticks,
        }
    }

    pub fn with_noise(self, w: f32) -> Self {
        Self { noise_w: w, ..self }
    }

    /// Which of the two scheduled values is in force at controller tick `k` (0 on the
    /// first tick: the original's clock starts after the first step).
    pub fn phase(&self, k: u32) -> usize {
        ((k / self.half_period.max(1)) % 2) as usize
    }
}
