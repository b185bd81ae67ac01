//! Experiments beyond the built-in six: the files of a folder (`--experiments DIR`), checked
//! all before any is served, and every definition's version kept in the store so that a
//! trial is verified under the definition it was assigned under (docs/experiments.md).

use std::path::Path;
use std::sync::Mutex;

use sqlx::{AnyPool, Row};
use swarm_core::game::GameDefinition;
use swarm_core::{experiment, games};

/// Reads and checks every `*.json` of `dir` (in name order); the first bad file stops it with
/// a message naming the file, the field and what is wrong, and nothing is returned.
pub fn load_dir(dir: &Path) -> Result<Vec<GameDefinition>, String> {
    let shown = |p: &Path| p.display().to_string();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("--experiments {}: {e}", shown(dir)))?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut out = Vec::with_capacity(files.len());
    for file in files {
        let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", shown(&file)))?;
        let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        let game = experiment::file::load_file(stem, &text).map_err(|e| format!("{}: {e}", shown(&file)))?;
        out.push(game);
    }
    Ok(out)
}

/// Loads `dir` and registers its experiments beside the built-in ones, all or none.
pub fn register_dir(dir: &Path) -> Result<Vec<&'static GameDefinition>, String> {
    let loaded = load_dir(dir)?;
    games::register(loaded).map_err(|e| format!("--experiments {}: {e}", dir.display()))
}

/// Keeps every data-defined game's current version in the store (once per version).
pub async fn store_versions(pool: &AnyPool) -> sqlx::Result<()> {
    let now = crate::timestamp::now();
    for game in games::all()
        .into_iter()
        .chain(games::controller_worlds().iter().copied())
    {
        let (Some(version), Some(source)) = (game.version, game.source) else {
            continue;
        };
        sqlx::query(
            "INSERT INTO experiment_definitions (version, game, source, first_served_at) VALUES ($1, $2, $3, $4) \
             ON CONFLICT (version) DO NOTHING",
        )
        .bind(version)
        .bind(game.name)
        .bind(source)
        .bind(&now)
        .execute(pool)
        .await?;
    }
    Ok(())
}

/// Definitions of earlier versions, loaded from the store once each.
static EARLIER: Mutex<Vec<(String, &'static GameDefinition)>> = Mutex::new(Vec::new());

/// The definition a trial was assigned under: the registered one when the version is its (or
/// unknown: a trial from before versions), else the stored source of that version.
pub async fn definition_for(
    pool: &AnyPool,
    game: &str,
    version: Option<&str>,
) -> Result<&'static GameDefinition, String> {
    let current = games::find(game);
    let Some(version) = version else {
        return current.ok_or_else(|| format!("there is no game {game:?}"));
    };
    if let Some(g) = current.filter(|g| g.version == Some(version)) {
        return Ok(g);
    }
    if let Some((_, g)) = EARLIER
        .lock()
        .expect("never poisoned")
        .iter()
        .find(|(v, _)| v == version)
    {
        return Ok(g);
    }
    let row = sqlx::query("SELECT source FROM experiment_definitions WHERE version = $1")
        .bind(version)
        .fetch_optional(pool)
        .await
        .map_err(|e| e.to_string())?
        .ok_or_else(|| format!("definition version {version} of {game:?} is not stored"))?;
    let source: String = row.try_get("source").map_err(|e| e.to_string())?;
    let loaded = experiment::load(&source).map_err(|e| format!("stored version {version} of {game:?}: {e}"))?;
    // Two verifications may have loaded it at once: the first one kept serves both.
    let mut earlier = EARLIER.lock().expect("never poisoned");
    if let Some((_, g)) = earlier.iter().find(|(v, _)| v == version) {
        return Ok(g);
    }
    let loaded: &'static GameDefinition = Box::leak(Box::new(loaded));
    earlier.push((version.to_owned(), loaded));
    Ok(loaded)
}
