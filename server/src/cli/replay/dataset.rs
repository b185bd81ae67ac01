//! A dataset (`/results/<game>/dataset.zip`, `crate::analysis::dataset`) as `replay` reads
//! it, unzipped in memory: its input logs (`logs/*.jsonl`, the JSON Lines download with
//! input logs) and the definitions its trials were played under (`definitions/*.json`), so
//! a dataset re-verifies on its own, a file experiment's included, with no `--experiments`.

use std::io::Read;
use std::path::Path;

use swarm_core::experiment;
use swarm_core::game::GameDefinition;

/// What a dataset holds for a replay: its logs' text, file by file (name, text), and its
/// definitions.
pub struct Dataset {
    pub logs: Vec<(String, String)>,
    pub definitions: Vec<GameDefinition>,
}

/// Whether `path` names a dataset rather than a JSON Lines file.
pub fn is_dataset(path: &Path) -> bool {
    path.extension().is_some_and(|x| x.eq_ignore_ascii_case("zip"))
}

pub fn read(path: &Path) -> Result<Dataset, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| at(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| at(&e))?;
    let mut dataset = Dataset {
        logs: Vec::new(),
        definitions: Vec::new(),
    };
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| at(&e))?;
        let name = entry.name().map_err(|e| at(&e))?.into_owned();
        let wanted = (name.starts_with("logs/") && name.ends_with(".jsonl"))
            || (name.starts_with("definitions/") && name.ends_with(".json"));
        if !wanted {
            continue;
        }
        let mut text = String::new();
        entry
            .read_to_string(&mut text)
            .map_err(|e| at(&format!("{name}: {e}")))?;
        if name.starts_with("logs/") {
            dataset.logs.push((name, text));
        } else {
            let game = experiment::load(&text).map_err(|e| at(&format!("{name}: {e}")))?;
            dataset.definitions.push(game);
        }
    }
    if dataset.logs.is_empty() {
        return Err(at(&"no input logs (logs/*.jsonl): not a dataset of this site"));
    }
    Ok(dataset)
}
