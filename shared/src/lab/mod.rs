//! The control-law lab: the paper's §VI simulations (mean PD, the variance law, the hybrid
//! of Alg. 1) in the open box, seeded and tick by tick, with the figures the notes
//! measured the original's logs by (docs/notes/sandbox-control-laws.md, docs/controller.md
//! "The control-law lab"). Pure: no I/O, no threads, no clock, so a page can step a
//! [`LabRun`] one tick per frame and a headless run is the same steps in a loop.

pub mod metrics;
mod run;
pub mod scenes;
mod setup;
pub mod world;

pub use run::{AxisFlags, LabRun, LabSample};
pub use setup::{
    HybridFlag, LabSetup, Law, MEAN_HALF_PERIOD_INTENDED, MEAN_HALF_PERIOD_RECORDED, VARIANCE_HALF_PERIOD_INTENDED,
    VARIANCE_HALF_PERIOD_RECORDED,
};
pub use world::Layout;
