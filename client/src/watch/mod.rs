//! "Watch the AI play" (`/watch`): the paper's automatic controller steers the swarm live.
//!
//! * [`world`]: the viewer's settings → the scene, the controller and the record it is
//!   stored under (or why not);
//! * [`session`]: the run's state machine (pause, step, speeds, a human taking over);
//! * [`overlay`]: what the overlays draw, as geometry;
//! * [`text`]: the strings;
//! * [`app`]: the browser wiring (frames, listeners, the test hook, saving);
//! * [`lab`] and [`lab_app`]: a run of the control-law lab (`world=lab-…`) instead of the
//!   controller, on the same buttons and overlays.
//!
//! All but `app` and `lab_app` is pure and tested natively.

pub mod app;
mod buttons;
pub mod lab;
pub mod lab_app;
pub mod overlay;
pub mod session;
pub mod speed_url;
pub mod text;
pub mod world;
