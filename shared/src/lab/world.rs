//! The lab's world: the open box of `shared/experiments/lab-box.json` (a `scene` definition
//! like the journal maze), in one of its three start layouts, with the noise W in tenths as
//! its level.

use std::sync::LazyLock;

use crate::game::{GameDefinition, ParameterValue, Scene};

/// The open box as a definition (not registered for players or /watch's controller).
pub static BOX: LazyLock<GameDefinition> =
    LazyLock::new(|| crate::games::builtin(include_str!("../../experiments/lab-box.json")));

/// Which robots start where: the file's variants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// 100 discs of radius 0.2, grid rows from y = 6.5 down: the mean demo.
    MeanDemo,
    /// The same discs from y = 19.5 down: the variance and hybrid demos.
    VarianceDemo,
    /// 200 discs of radius 0.1 from y = 19.5 down.
    Dense,
}

impl Layout {
    pub fn variant(self) -> &'static str {
        match self {
            Self::MeanDemo => "mean-demo",
            Self::VarianceDemo => "variance-demo",
            Self::Dense => "dense",
        }
    }
}

/// The noise level of the file for a W: tenths, rounded (W = 0.5 is level 5), 0 to 100.
pub fn noise_level(w: f32) -> u32 {
    libm::roundf(w.clamp(0.0, 100.0) * 10.0) as u32
}

/// The scene of `layout` under noise `w` (rounded to a tenth). The grid has no randomness,
/// so the seed only feeds the noise, in the simulation.
pub fn scene(layout: Layout, w: f32) -> Scene {
    BOX.scene(&ParameterValue::Integer(noise_level(w)), Some(layout.variant()), 0)
        .expect("the lab box lays out every variant and level")
}
