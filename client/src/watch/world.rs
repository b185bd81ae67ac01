//! What the viewer of `/watch` picked (world, preset, robots, noise, shape, view, seed) and
//! the world that makes: the scene the autopilot drives, its controller configuration, and
//! whether the run is a stored kind of trial or a "custom world".
//!
//! A run is stored only if its scene is exactly the one its game record (game, variant,
//! parameter, seed) rebuilds, because a stored trial must replay from its record alone.
//! The view is drawing only, so it never makes a world custom (except where it is the
//! level, as in "Varying visualization"). Which setting is a world's level, and whether its
//! variants are the object shapes, are its definition's (`automatic_controller`), so a file
//! experiment the controller can drive is a world here with no code of its own. On the
//! journal maze the record's world is the VI+PF+OR one whatever the preset (its file's own
//! materials): the preset changes the controller, not the physics; the sweeps run each
//! row's own world.

use swarm_core::controller::config::{ControllerConfig, ObjectShape, Preset};
use swarm_core::controller::world::scene_for;
use swarm_core::game::{ControllerLimits, GameDefinition, ParameterValue, Scene, WatchLevel};
use swarm_core::games::{self, journal_maze};
use swarm_core::visualization::Visualization;

/// A world the autopilot can drive: a definition with `automatic_controller` (an S-maze with
/// one object and one goal, which its load checks).
#[derive(Clone, Copy, Debug)]
pub struct World {
    game: &'static GameDefinition,
    limits: ControllerLimits,
}

impl PartialEq for World {
    fn eq(&self, other: &Self) -> bool {
        self.game.name == other.game.name
    }
}

impl World {
    /// The world of the game named `name` (URL names are the games'), if the controller
    /// drives it.
    pub fn from_name(name: &str) -> Option<Self> {
        let game = games::find(name)?;
        Some(Self {
            game,
            limits: game.automatic_controller?,
        })
    }

    /// The journal maze: `/watch`'s default world.
    pub fn journal_maze() -> Self {
        Self::from_name(journal_maze::GAME.name).expect("the journal maze is the controller's world")
    }

    pub fn game(self) -> &'static GameDefinition {
        self.game
    }

    /// Which setting is the level.
    pub fn level(self) -> Option<WatchLevel> {
        self.limits.level
    }

    /// Most robots the page offers in it.
    pub fn max_robots(self) -> u32 {
        self.limits.max_robots
    }
}

/// The viewer's choices; `None` means "the world's own".
#[derive(Clone, Debug, PartialEq)]
pub struct WatchSettings {
    pub world: World,
    pub preset: Preset,
    pub robots: Option<u32>,
    pub noise: Option<u32>,
    pub shape: ObjectShape,
    pub view: Option<Visualization>,
    pub seed: u64,
}

impl Default for WatchSettings {
    fn default() -> Self {
        Self {
            world: World::journal_maze(),
            preset: Preset::ViPfOr,
            robots: None,
            noise: None,
            shape: ObjectShape::Hexagon,
            view: None,
            seed: 1,
        }
    }
}

/// The game record a run would be stored under.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordKey {
    pub game: &'static str,
    pub variant: &'static str,
    pub parameter: ParameterValue,
    pub seed: u64,
}

/// Everything a watched run needs.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The preset's name (stored as the trial's controller).
    pub preset: &'static str,
    pub scene: Scene,
    pub config: ControllerConfig,
    pub key: RecordKey,
    /// The scene differs from the one `key` rebuilds: such a run is not stored.
    pub custom: bool,
    /// The controller's timeout, no longer than the game's limit (so the record validates).
    pub timeout_ticks: u32,
}

impl WatchSettings {
    /// Builds the world; the error is a sentence for the page.
    pub fn prepare(&self) -> Result<Prepared, String> {
        let world = self.world;
        let game = world.game();
        let base = self.preset.config();
        // The shape is the variant where the variants are shapes (the journal maze's).
        let variant = if world.limits.shape_variants {
            game.variant(Some(self.shape.name())).map_err(|e| e.to_string())?
        } else {
            game.default_variant()
        };
        let parameter = match world.level() {
            Some(WatchLevel::Noise) => ParameterValue::Integer(self.noise.unwrap_or(base.noise_w as u32)),
            Some(WatchLevel::Robots) => ParameterValue::Integer(self.robots.unwrap_or(base.robot_count)),
            Some(WatchLevel::View) => {
                ParameterValue::Choice(self.view.unwrap_or(Visualization::FullState).name().to_owned())
            }
            None => game.domain.levels()[0].clone(),
        };
        let key = RecordKey {
            game: game.name,
            variant,
            parameter,
            seed: self.seed,
        };
        let record_scene = game
            .scene(&key.parameter, Some(variant), self.seed)
            .map_err(|e| e.to_string())?;
        let mut scene = record_scene.clone();
        if world.limits.shape_variants {
            // The controller's own world: another count is its start grid for that many.
            if let Some(n) = self.robots.filter(|n| *n as usize != scene.robots.len()) {
                check_robots(n, world.max_robots())?;
                let noise_w = scene.noise_max_force;
                scene = scene_for(&ControllerConfig {
                    robot_count: n,
                    noise_w,
                    object: self.shape,
                    ..Preset::ViPfOr.config()
                });
            }
        } else {
            if let Some(noise) = self.noise.filter(|_| world.level() != Some(WatchLevel::Noise)) {
                scene.noise_max_force = noise as f32;
            }
            if self.shape != ObjectShape::Hexagon {
                scene.workpieces[0].shape = self.shape.shape();
            }
            if let Some(n) = self.robots.filter(|_| world.level() != Some(WatchLevel::Robots)) {
                if n == 0 || n as usize > scene.robots.len() {
                    return Err(format!(
                        "{} has {} robots; choose at most that many",
                        game.title,
                        scene.robots.len()
                    ));
                }
                scene.robots.truncate(n as usize);
            }
        }
        // The view is drawing only: compare the worlds in the record's view.
        scene.visualization = record_scene.visualization;
        let custom = scene != record_scene;
        if let Some(view) = self.view {
            scene.visualization = view;
        }
        let timeout_ticks = base.timeout_ticks.min(game.max_ticks);
        Ok(Prepared {
            preset: self.preset.name(),
            scene,
            config: base,
            key,
            custom,
            timeout_ticks,
        })
    }
}

impl WatchSettings {
    /// The settings from the watch canvas's attributes (set by the server from the URL):
    /// `data-world`, `data-preset`, `data-robots`, `data-noise`, `data-shape`, `data-view`,
    /// `data-seed`; absent or empty means the default.
    pub fn from_attributes(get: impl Fn(&str) -> Option<String>) -> Result<Self, String> {
        let get = |name: &str| get(name).filter(|v| !v.trim().is_empty());
        let mut s = Self::default();
        if let Some(w) = get("data-world") {
            s.world = World::from_name(&w).ok_or_else(|| format!("there is no world {w:?} to watch"))?;
        }
        if let Some(p) = get("data-preset") {
            s.preset = Preset::from_name(&p).ok_or_else(|| format!("there is no preset {p:?}"))?;
        }
        let number = |name: &str, what: &str| -> Result<Option<u64>, String> {
            get(name)
                .map(|v| {
                    v.trim()
                        .parse::<u64>()
                        .map_err(|_| format!("the {what} {v:?} is not a whole number"))
                })
                .transpose()
        };
        let small = |v: Option<u64>| v.map(|v| u32::try_from(v).unwrap_or(u32::MAX));
        s.robots = small(number("data-robots", "number of robots")?);
        s.noise = small(number("data-noise", "noise")?);
        if let Some(seed) = number("data-seed", "seed")? {
            s.seed = seed;
        }
        if let Some(shape) = get("data-shape") {
            s.shape = ObjectShape::from_name(&shape).ok_or_else(|| format!("there is no object shape {shape:?}"))?;
        }
        if let Some(view) = get("data-view") {
            s.view = Some(Visualization::from_name(&view).ok_or_else(|| format!("there is no view {view:?}"))?);
        }
        Ok(s)
    }
}

fn check_robots(n: u32, max: u32) -> Result<(), String> {
    if (1..=max).contains(&n) {
        Ok(())
    } else {
        Err(format!("the number of robots must be 1 to {max}, not {n}"))
    }
}

/// Whether `game` is a world of `/watch` (for the end screen's "Watch the AI" button).
pub fn watchable(game: &str) -> bool {
    World::from_name(game).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_stored_journal_world() {
        let p = WatchSettings::default().prepare().unwrap();
        assert!(!p.custom);
        assert_eq!(p.key.game, "journal-maze");
        assert_eq!(p.key.variant, "hexagon");
        assert_eq!(p.key.parameter, ParameterValue::Integer(5));
        assert_eq!(p.scene.robots.len(), 100);
        assert_eq!(p.timeout_ticks, 60_000);
        let replayed = journal_maze::GAME.scene(&p.key.parameter, Some("hexagon"), 1).unwrap();
        assert_eq!(p.scene, replayed, "a stored run rebuilds from its record");
    }

    #[test]
    fn noise_defaults_to_the_presets_row_and_shape_is_the_variant() {
        let s = WatchSettings {
            preset: Preset::Vi,
            shape: ObjectShape::Square,
            ..WatchSettings::default()
        };
        let p = s.prepare().unwrap();
        assert_eq!(p.key.parameter, ParameterValue::Integer(25));
        assert_eq!(p.key.variant, "square");
        assert!(!p.custom);
    }

    #[test]
    fn robots_on_the_journal_maze_make_a_custom_world_but_the_view_does_not() {
        let s = WatchSettings {
            robots: Some(60),
            ..WatchSettings::default()
        };
        let p = s.prepare().unwrap();
        assert!(p.custom);
        assert_eq!(p.scene.robots.len(), 60);
        let s = WatchSettings {
            robots: Some(100),
            view: Some(Visualization::MeanVariance),
            ..WatchSettings::default()
        };
        let p = s.prepare().unwrap();
        assert!(!p.custom);
        assert_eq!(p.scene.visualization, Visualization::MeanVariance);
        assert!(WatchSettings {
            robots: Some(0),
            ..WatchSettings::default()
        }
        .prepare()
        .is_err());
    }

    #[test]
    fn the_game_mazes_store_their_parameter_and_customise_the_rest() {
        let s = WatchSettings {
            world: World::from_name("varying-number").unwrap(),
            robots: Some(40),
            ..WatchSettings::default()
        };
        let p = s.prepare().unwrap();
        assert_eq!(
            (p.key.game, p.key.parameter.clone()),
            ("varying-number", ParameterValue::Integer(40))
        );
        assert!(!p.custom);
        assert_eq!(p.timeout_ticks, games::find("varying-number").unwrap().max_ticks);
        let noisy = WatchSettings {
            noise: Some(3),
            ..s.clone()
        }
        .prepare()
        .unwrap();
        assert!(noisy.custom);
        let circle = WatchSettings {
            shape: ObjectShape::Circle,
            ..s
        }
        .prepare()
        .unwrap();
        assert!(circle.custom);

        let v = WatchSettings {
            world: World::from_name("varying-visualization").unwrap(),
            view: Some(Visualization::Mean),
            ..WatchSettings::default()
        }
        .prepare()
        .unwrap();
        assert_eq!(v.key.parameter, ParameterValue::Choice("mean".into()));
        assert_eq!(v.scene.visualization, Visualization::Mean);
        assert!(!v.custom);
    }

    #[test]
    fn settings_come_from_the_canvas_attributes() {
        let attrs = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| (*v).to_owned())
        };
        assert_eq!(
            WatchSettings::from_attributes(attrs(&[])).unwrap(),
            WatchSettings::default()
        );
        let s = WatchSettings::from_attributes(attrs(&[
            ("data-world", "varying-number"),
            ("data-preset", "bfs-pf-or"),
            ("data-robots", "40"),
            ("data-noise", ""),
            ("data-shape", "circle"),
            ("data-view", "mean-variance"),
            ("data-seed", "9"),
        ]))
        .unwrap();
        assert_eq!(
            s,
            WatchSettings {
                world: World::from_name("varying-number").unwrap(),
                preset: Preset::BfsPfOr,
                robots: Some(40),
                noise: None,
                shape: ObjectShape::Circle,
                view: Some(Visualization::MeanVariance),
                seed: 9,
            }
        );
        assert!(WatchSettings::from_attributes(attrs(&[("data-preset", "vi+pf")])).is_err());
        assert!(WatchSettings::from_attributes(attrs(&[("data-seed", "-1")])).is_err());
    }

    #[test]
    fn the_worlds_are_the_definitions_the_controller_drives() {
        for name in ["journal-maze", "varying-number", "varying-visualization"] {
            assert_eq!(World::from_name(name).unwrap().game().name, name);
            assert!(watchable(name));
        }
        assert!(!watchable("foraging"));
        assert!(!watchable("varying-noise"), "the pyramid is not an S-maze");
        assert_eq!(World::journal_maze().level(), Some(WatchLevel::Noise));
        assert_eq!(
            World::from_name("varying-number").unwrap().level(),
            Some(WatchLevel::Robots)
        );
        assert_eq!(World::from_name("varying-number").unwrap().max_robots(), 500);
    }
}
