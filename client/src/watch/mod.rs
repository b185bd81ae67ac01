//! "Watch the AI play" (`/watch`): the paper's automatic controller steers the swarm live.
//!
//! * [`world`]: the viewer's settings → the scene, the controller and the record it is
//!   stored under (or why not);
//! * [`session`]: the run's state machine (pause, step, speeds, a human taking over);
//! * [`overlay`]: what the overlays draw, as geometry;
//! * [`text`]: the strings;
//! * [`app`]: the browser wiring (frames, listeners, the test hook, saving).
//!
//! All but `app` is pure and tested natively.

pub mod app;
pub mod overlay;
pub mod session;
pub mod text;
pub mod world;
