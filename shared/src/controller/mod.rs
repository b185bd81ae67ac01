//! The automatic controller of the journal paper (docs/original.md C3): the
//! occupancy grid it plans on and the two planners that give the object's desired direction
//! D(b) per cell, MDP value iteration and the BFS distance gradient.

pub mod ai_trial;
pub mod autopilot;
pub mod bfs;
pub mod config;
pub mod grid;
pub mod hybrid;
pub mod hysteresis;
pub mod keyboard;
pub mod layout;
pub mod lookahead;
pub mod pd;
pub mod potential_field;
pub mod regather_limit;
pub mod regions;
pub mod stats;
pub mod stuck;
pub mod value_iteration;
pub mod world;
