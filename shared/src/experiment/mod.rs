//! Experiments as data: a file in the format of [`format`] becomes a [`GameDefinition`] the
//! whole platform runs (assignment, replay verification, results), with no Rust per game.
//! The built-in games are such files too (`shared/experiments/`, compiled in).
//!
//! [`load`] parses, lays out every variant at sampled levels and checks the bounds of
//! [`validate`]; a file that fails anywhere gives one [`ExperimentError`] naming the field,
//! and nothing of it is kept.

pub mod build;
pub mod expr;
pub mod file;
pub mod format;
pub mod patch;
pub mod quantity;
pub mod validate;

use std::fmt;

use crate::game::{GameDefinition, GameError, ParameterDomain, ParameterValue, Scene};
use crate::hash::StateHasher;
use crate::rng::SimRng;
use crate::time::TICK_HZ;

use format::{Domain, Experiment, Role, Setup};

/// The one variant of an experiment that names none.
pub const DEFAULT_VARIANT: &str = "original";

/// What is wrong with an experiment file: the field (a path such as `setup.robots.count`)
/// and what is wrong with it, in words for the file's author.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExperimentError {
    pub field: String,
    pub message: String,
}

impl ExperimentError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for ExperimentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for ExperimentError {}

/// A loaded experiment: the file as parsed and its setup for every variant and named level,
/// patches applied.
pub struct Compiled {
    /// The experiment's name, leaked once (a definition lives as long as the process).
    name: &'static str,
    pub experiment: Experiment,
    /// `setups[variant][choice]` (one entry per variant for an integer domain).
    setups: Vec<Vec<Setup>>,
}

impl std::fmt::Debug for Compiled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Compiled({})", self.experiment.name)
    }
}

impl crate::game::DataGame for Compiled {
    fn scene(&self, value: &ParameterValue, variant: &str, layout: &mut SimRng) -> Result<Scene, GameError> {
        Compiled::scene(self, value, variant, layout)
    }

    fn input_kind(&self) -> crate::game::InputModel {
        Compiled::input_kind(self)
    }

    fn fixed_robot_count(&self) -> Option<u32> {
        Compiled::fixed_robot_count(self)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

impl Compiled {
    fn new(experiment: Experiment, setups: Vec<Vec<Setup>>) -> Self {
        Self {
            name: leak(experiment.name.clone()),
            experiment,
            setups,
        }
    }

    /// The scene of `value` (known to be in the domain) under `variant` (known to exist).
    pub fn scene(&self, value: &ParameterValue, variant: &str, layout: &mut SimRng) -> Result<Scene, GameError> {
        let (setup, level) = self.setup_at(value, variant);
        build::scene(setup, level, layout).map_err(|e| GameError::Layout {
            game: self.name,
            message: format!("setup.{}: {}", e.field, e.message),
        })
    }

    /// The setup `value` (known to be in the domain) under `variant` (known to exist) lays
    /// out from, and the level as the setup names it (`None` for named levels).
    pub(crate) fn setup_at(&self, value: &ParameterValue, variant: &str) -> (&Setup, Option<u32>) {
        let v = self
            .variant_names()
            .position(|n| n == variant)
            .expect("the variant check admits only known variants");
        let (choice, level) = match (&self.experiment.parameter.domain, value) {
            (Domain::Integers { .. }, ParameterValue::Integer(level)) => (0, Some(*level)),
            (Domain::Choices(choices), ParameterValue::Choice(name)) => (
                choices
                    .iter()
                    .position(|c| &c.name == name)
                    .expect("the domain check admits only known levels"),
                None,
            ),
            _ => unreachable!("the domain check admits only values of the domain's kind"),
        };
        (&self.setups[v][choice], level)
    }

    /// The kind of input of every setup (checked to be one kind at load).
    pub fn input_kind(&self) -> crate::game::InputModel {
        match &self.first_setup().input {
            format::Input::Keys { ramp_ticks } => crate::game::InputModel::Keyboard {
                ramp_ticks: *ramp_ticks,
            },
            format::Input::Pointer { .. } => crate::game::InputModel::Mouse {
                controller: crate::mouse::MouseController::Global,
            },
        }
    }

    /// The robot count when the file fixes it (a number, the same in every variant and level).
    pub fn fixed_robot_count(&self) -> Option<u32> {
        let counts: Vec<Option<f32>> = self
            .setups
            .iter()
            .flatten()
            .map(|s| match s.robots.count {
                quantity::Quantity::Number(n) => Some(n),
                _ => None,
            })
            .collect();
        match counts.first() {
            Some(Some(n)) if counts.iter().all(|c| *c == Some(*n)) => Some(*n as u32),
            _ => None,
        }
    }

    /// A variant's setup at the first named level (the only one for integer levels).
    pub fn setup_of(&self, variant: &str) -> Option<&Setup> {
        let v = self.variant_names().position(|n| n == variant)?;
        Some(&self.setups[v][0])
    }

    pub fn variant_names(&self) -> impl Iterator<Item = &str> {
        let names: Vec<&str> = if self.experiment.variants.is_empty() {
            vec![DEFAULT_VARIANT]
        } else {
            self.experiment.variants.iter().map(|v| v.name.as_str()).collect()
        };
        names.into_iter()
    }

    /// The setup of the default variant at the first level: what the experiment's
    /// capabilities (its input, …) are read from; [`validate`] checks that no variant or
    /// level changes them.
    pub fn first_setup(&self) -> &Setup {
        &self.setups[0][0]
    }
}

/// The file's canonical JSON: keys sorted, no spaces. Its hash is the definition's version.
pub fn canonical_json(experiment: &Experiment) -> String {
    let value = serde_json::to_value(experiment).expect("an experiment serialises");
    let mut out = String::new();
    write_canonical(&value, &mut out);
    out
}

fn write_canonical(value: &serde_json::Value, out: &mut String) {
    match value {
        serde_json::Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&serde_json::to_string(k).expect("a key serialises"));
                out.push(':');
                write_canonical(&map[k], out);
            }
            out.push('}');
        }
        serde_json::Value::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(item, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

/// A definition's version: FNV-1a 64 of its canonical JSON, 16 hex digits.
pub fn version_of(canonical: &str) -> String {
    let mut h = StateHasher::default();
    h.bytes(canonical.as_bytes());
    format!("{:016x}", h.finish())
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

fn parse(text: &str) -> Result<Experiment, ExperimentError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        let message = e.inner().to_string();
        ExperimentError::new(if field == "." { String::new() } else { field }, message)
    })
}

/// Parses and checks an experiment file and makes it a game definition. Definitions live as
/// long as the process (a server loads a handful; the leak is deliberate and bounded).
pub fn load(text: &str) -> Result<GameDefinition, ExperimentError> {
    let experiment = parse(text)?;
    validate::experiment(&experiment)?;
    let setups = validate::setups(&experiment)?;
    let compiled = Compiled::new(experiment, setups);
    let domain = parameter_domain(&compiled.experiment.parameter.domain);
    validate::sampled_scenes(&compiled, &domain)?;
    Ok(definition(compiled, domain))
}

/// [`load`] without laying out the sampled scenes, for sources already checked: the
/// compiled-in built-in files (which the tests load in full) and a page's definitions (which
/// its server loaded in full). It keeps the browser from checking what the server did, and
/// the bundle from carrying the overlap tests.
pub fn load_checked_source(text: &str) -> Result<GameDefinition, ExperimentError> {
    // Plain serde_json from one `Value`, without the paths of the messages: one
    // instantiation of each type's deserializer in the browser's bundle, not three.
    let unchecked = |e: serde_json::Error| ExperimentError::new("", format!("a checked source does not parse: {e}"));
    let value: serde_json::Value = serde_json::from_str(text).map_err(unchecked)?;
    let experiment: Experiment = serde_json::from_value(value).map_err(unchecked)?;
    let setups = validate::patched_setups(&experiment)
        .into_iter()
        .map(|row| {
            row.into_iter()
                .map(serde_json::from_value)
                .collect::<Result<Vec<Setup>, _>>()
        })
        .collect::<Result<_, _>>()
        .map_err(unchecked)?;
    let compiled = Compiled::new(experiment, setups);
    let domain = parameter_domain(&compiled.experiment.parameter.domain);
    Ok(definition(compiled, domain))
}

fn strings(v: &[String]) -> &'static [&'static str] {
    Box::leak(v.iter().map(|s| leak(s.clone())).collect::<Vec<_>>().into_boxed_slice())
}

/// The file's parameter domain as the game model's.
pub fn parameter_domain(domain: &Domain) -> ParameterDomain {
    match domain {
        Domain::Integers { min, max, step } => ParameterDomain::Integer {
            min: *min,
            max: *max,
            step: *step,
        },
        Domain::Choices(choices) => {
            ParameterDomain::Choice(strings(&choices.iter().map(|c| c.name.clone()).collect::<Vec<_>>()))
        }
    }
}

fn definition(compiled: Compiled, domain: ParameterDomain) -> GameDefinition {
    let e = &compiled.experiment;
    let canonical = canonical_json(e);
    let version = version_of(&canonical);
    GameDefinition {
        name: compiled.name,
        title: leak(e.title.clone()),
        parameter_label: leak(e.parameter.label.clone()),
        how_to_play: strings(&e.how_to_play),
        science: strings(&e.science),
        domain,
        variants: strings(&compiled.variant_names().map(str::to_owned).collect::<Vec<_>>()),
        max_ticks: e.time_limit_s * TICK_HZ,
        listed: e.role == Role::Experiment,
        landing_stars: e.landing_stars.unwrap_or(3),
        measure: e.measure.unwrap_or_default(),
        automatic_controller: e.automatic_controller.as_ref().map(|c| crate::game::ControllerLimits {
            max_robots: c.max_robots,
            level: c.level,
            shape_variants: c.shape_variants,
        }),
        source: Some(leak(canonical)),
        version: Some(leak(version)),
        build: Box::leak(Box::new(compiled)),
    }
}
