//! The SwarmControl core: everything that must behave identically in the browser (wasm32)
//! and on the server (x86_64). No I/O, no clocks, no platform maths in simulated paths.
//!
//! * [`time`]: simulated time (ticks at 60 Hz).
//! * [`rng`]: the seeded random generator behind every random draw.
//! * [`hash`]: the stable FNV-1a hash of final-state fingerprints and definition versions.
//! * [`input`]: the control input of one tick, the keyboard model with its ramp, the input log.
//! * [`mouse`]: the force laws of the mouse controllers (attractive, repulsive, global).
//! * [`game`]: the game-definition model; [`games`]: the registry of concrete games;
//!   [`experiment`]: experiments as files, the format that becomes a game definition.
//! * [`sim`]: the rapier2d simulation of a scene; [`dynamics`]: the original's Box2DWeb
//!   damping translated into rapier's; [`contact_margins`]: rapier's contact margins for
//!   swarms of small robots; [`matching`]: the bipartite matching of the win tests.
//! * [`trial_run`]: one trial tick by tick under its rules (time limit, idle pause), for
//!   every player and the replay; [`record`]: trial records and their replay ([`outcome`]:
//!   how one ended); [`verify`]: a replay against its claims and the rules it was played by.
//! * [`swarm_stats`]: mean, covariance ellipse and convex hull of a swarm;
//!   [`visualization`]: the four ways a swarm can be shown; [`look`]: the field's colours,
//!   line widths and labels, for the canvas and the server's still pictures alike.
//! * [`stats`]: the analysis statistics (summaries, ANOVA, Welch, Kruskal–Wallis, trends,
//!   the chi-square test of independence).
//! * [`controller`]: the journal paper's automatic controller and its headless trials (its
//!   world, the journal maze as the controller sees it, in `controller::world`); [`s_maze`]:
//!   the S-maze's frame, bars and openings read off a scene's walls, which the experiment
//!   format's checks and the controller's layout share; [`lab`]: the control-law lab, the paper's §VI simulations in the open box.
//! * [`watch_protocol`]: the words `/watch`'s page and the client share;
//!   [`trial_protocol`]: the trial API's messages, paths and page attributes, shared by
//!   client and server.

pub mod contact_margins;
pub mod controller;
pub mod dynamics;
pub mod experiment;
pub mod game;
pub mod games;
pub mod hash;
pub mod input;
pub mod lab;
pub mod look;
pub mod matching;
pub mod measures;
pub mod mouse;
pub mod outcome;
pub mod planner;
pub mod record;
pub mod replay_protocol;
pub mod rng;
pub mod s_maze;
pub mod sim;
pub mod stats;
pub mod swarm_stats;
pub mod time;
pub mod trial_protocol;
pub mod trial_run;
pub mod verify;
pub mod visualization;
pub mod watch_protocol;

/// 2-D vector type of the simulation (rapier's `Vector`, a glam `Vec2`), in world units.
pub use rapier2d::math::Vector as Vec2;
