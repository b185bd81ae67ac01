//! The SwarmControl core: everything that must behave identically in the browser (wasm32)
//! and on the server (x86_64). No I/O, no clocks, no platform maths in simulated paths.
//!
//! * [`time`]: simulated time (ticks at 60 Hz).
//! * [`rng`]: the seeded random generator behind every random draw.
//! * [`input`]: the control input of one tick, the keyboard model with its ramp, the input log.
//! * [`mouse`]: the force laws of the mouse controllers (attractive, repulsive, global).
//! * [`game`]: the game-definition model; [`games`]: the registry of concrete games.
//! * [`sim`]: the rapier2d simulation of a scene.
//! * [`trial_run`]: one trial tick by tick under its rules (time limit, idle pause), for
//!   every player and the replay; [`record`]: trial records and their replay ([`outcome`]:
//!   how one ended); [`verify`]: a replay against its claims and the rules it was played by.
//! * [`swarm_stats`]: mean, covariance ellipse and convex hull of a swarm.
//! * [`stats`]: the analysis statistics (summaries, ANOVA, Welch, Kruskal–Wallis, trends,
//!   the chi-square test of independence).
//! * [`controller`]: the journal paper's automatic controller and its headless trials;
//!   [`watch_protocol`]: the words `/watch`'s page and the client share.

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
pub mod mouse;
pub mod outcome;
pub mod record;
pub mod rng;
pub mod s_maze;
pub mod sim;
pub mod stats;
pub mod swarm_stats;
pub mod time;
pub mod trial_run;
pub mod verify;
pub mod visualization;
pub mod watch_protocol;

/// 2-D vector type of the simulation (rapier's `Vector`, a glam `Vec2`), in world units.
pub use rapier2d::math::Vector as Vec2;
