//! What the page asks for, read from the game canvas's data attributes (written by the
//! server, named in `swarm_core::trial_protocol::page::attribute`): the game always; on the
//! sandbox page also the sandbox mark, the parameter (the value as JSON), the view (a
//! visualisation name, or empty for the game's own) and the seed. Parsing is pure and
//! tested natively.

use swarm_core::game::ParameterValue;
use swarm_core::trial_protocol::page::attribute;
use swarm_core::trial_protocol::Started;
use swarm_core::visualization::Visualization;

/// How the page runs its trial.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// A recorded trial: the server assigns parameter and seed.
    Experiment { game: String },
    /// Free play: parameter, seed and view chosen on the page, nothing recorded.
    Sandbox {
        start: Started,
        view: Option<Visualization>,
    },
}

/// The mode from the canvas attributes (`get` returns an attribute's value if present).
pub fn mode(get: impl Fn(&str) -> Option<String>) -> Result<Mode, String> {
    let game = get(attribute::GAME)
        .filter(|g| !g.is_empty())
        .ok_or_else(|| format!("the game canvas has no {} attribute", attribute::GAME))?;
    if get(attribute::SANDBOX).is_none() {
        return Ok(Mode::Experiment { game });
    }
    let parameter_text =
        get(attribute::PARAMETER).ok_or_else(|| format!("the sandbox canvas has no {}", attribute::PARAMETER))?;
    let parameter: ParameterValue = serde_json::from_str(&parameter_text)
        .map_err(|e| format!("the sandbox parameter {parameter_text:?} is not a value ({e})"))?;
    let seed = get(attribute::SEED)
        .unwrap_or_else(|| "1".to_owned())
        .parse::<u64>()
        .map_err(|e| format!("the sandbox seed is not a whole number ({e})"))?;
    let view = match get(attribute::VIEW).filter(|v| !v.is_empty()) {
        None => None,
        Some(name) => Some(Visualization::from_name(&name).ok_or_else(|| format!("unknown view {name:?}"))?),
    };
    Ok(Mode::Sandbox {
        start: Started {
            trial_id: "sandbox".to_owned(),
            game,
            variant: None,
            parameter,
            seed,
            controller: None,
        },
        view,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn attrs(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let map: HashMap<String, String> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |k| map.get(k).cloned()
    }

    #[test]
    fn a_plain_canvas_is_an_experiment() {
        assert_eq!(
            mode(attrs(&[("data-game", "foraging")])).unwrap(),
            Mode::Experiment {
                game: "foraging".into()
            }
        );
        assert!(mode(attrs(&[])).is_err());
    }

    #[test]
    fn a_sandbox_canvas_carries_parameter_seed_and_view() {
        let m = mode(attrs(&[
            ("data-game", "varying-number"),
            ("data-sandbox", ""),
            ("data-parameter", "137"),
            ("data-seed", "42"),
            ("data-view", "convex-hull"),
        ]))
        .unwrap();
        let Mode::Sandbox { start, view } = m else {
            panic!("not a sandbox")
        };
        assert_eq!(start.parameter, ParameterValue::Integer(137));
        assert_eq!(start.seed, 42);
        assert_eq!(view, Some(Visualization::ConvexHull));
        let m = mode(attrs(&[
            ("data-game", "varying-control"),
            ("data-sandbox", ""),
            ("data-parameter", "\"global\""),
            ("data-view", ""),
        ]))
        .unwrap();
        assert!(matches!(m, Mode::Sandbox { view: None, .. }));
        assert!(mode(attrs(&[
            ("data-game", "x"),
            ("data-sandbox", ""),
            ("data-parameter", "nope")
        ]))
        .is_err());
    }
}
