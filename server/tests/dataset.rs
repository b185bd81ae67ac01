//! `/results/<game>/dataset.zip` against the real binary: the zip opens and holds the
//! Psych-DS files (a `dataset_description.json` that passes the checks the Psych-DS spec
//! states, the trials under `data/` in a keyword-value named `_data.csv`, the input logs,
//! every definition version played, a README); the results' filters apply; a withdrawn
//! participant's trials are gone from it; recruiter ids only with the researcher key, and
//! then never cached. Runs on SQLite and, with SWARM_TEST_POSTGRES_URL, on PostgreSQL.

mod common;

use std::collections::{BTreeSet, HashMap};
use std::io::{Cursor, Read};

use common::{csv_rows, fresh_seed, recruited, Browser, Server};
use reqwest::header::{CACHE_CONTROL, CONTENT_TYPE};
use reqwest::StatusCode;
use serde_json::Value;

const LEVEL: &str = "varying-number-n30";
const GAME: &str = "varying-number";
const KEY: &str = "researcher-key-for-tests-0123456789";
const DATA: &str = "data/study-varyingnumber_data.csv";
const LOGS: &str = "logs/study-varyingnumber_trials.jsonl";

/// A dataset's files by name.
struct Dataset {
    files: HashMap<String, Vec<u8>>,
    cache_control: Option<String>,
}

impl Dataset {
    fn text(&self, name: &str) -> String {
        let bytes = self
            .files
            .get(name)
            .unwrap_or_else(|| panic!("no {name} in {:?}", self.names()));
        String::from_utf8(bytes.clone()).unwrap()
    }

    fn names(&self) -> BTreeSet<&str> {
        self.files.keys().map(String::as_str).collect()
    }

    fn description(&self) -> Value {
        serde_json::from_str(&self.text("dataset_description.json")).unwrap()
    }

    /// The data file's rows as maps from column name to value.
    fn rows(&self) -> Vec<HashMap<String, String>> {
        csv_rows(&self.text(DATA))
    }

    fn trial_ids(&self) -> BTreeSet<String> {
        self.rows().iter().map(|r| r["trial_id"].clone()).collect()
    }

    fn header(&self) -> Vec<String> {
        let text = self.text(DATA);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        reader.headers().unwrap().iter().map(str::to_owned).collect()
    }
}

async fn dataset(server: &Server, query: &str, key: Option<&str>) -> Dataset {
    let mut request = reqwest::Client::new().get(server.url(&format!("/results/{GAME}/dataset.zip{query}")));
    if let Some(key) = key {
        request = request.bearer_auth(key);
    }
    let response = request.send().await.unwrap();
    assert_eq!(response.status(), StatusCode::OK);
    assert_eq!(response.headers()[CONTENT_TYPE], "application/zip");
    let cache_control = response
        .headers()
        .get(CACHE_CONTROL)
        .map(|v| v.to_str().unwrap().to_owned());
    let bytes = response.bytes().await.unwrap();
    let mut archive = zip::ZipArchive::new(Cursor::new(bytes.to_vec())).expect("the zip opens");
    let mut files = HashMap::new();
    for i in 0..archive.len() {
        let mut file = archive.by_index(i).unwrap();
        let mut content = Vec::new();
        file.read_to_end(&mut content).unwrap();
        files.insert(file.name().unwrap().into_owned(), content);
    }
    Dataset { files, cache_control }
}

/// The checks the Psych-DS spec (1.x) states for a dataset's metadata and file names; the
/// failures, none when it passes.
fn psych_ds_failures(dataset: &Dataset) -> Vec<String> {
    let mut failures = Vec::new();
    let Some(text) = dataset.files.get("dataset_description.json") else {
        return vec!["MISSING_DATASET_DESCRIPTION".into()];
    };
    let Ok(description) = serde_json::from_slice::<Value>(text) else {
        return vec!["dataset_description.json is not JSON".into()];
    };
    let context = description["@context"].as_str().unwrap_or_default();
    if ![
        "https://schema.org",
        "http://schema.org",
        "https://schema.org/",
        "http://schema.org/",
    ]
    .contains(&context)
    {
        failures.push(format!("@context is not schema.org: {context:?}"));
    }
    match description.get("@type") {
        None => failures.push("MISSING_DATASET_TYPE".into()),
        Some(t) if t != "Dataset" => failures.push(format!("INCORRECT_DATASET_TYPE {t}")),
        Some(_) => {}
    }
    for key in ["name", "description"] {
        if description[key].as_str().is_none_or(str::is_empty) {
            failures.push(format!("{key} is not a non-empty text"));
        }
    }
    for key in ["license", "citation"] {
        if !description[key].is_string() {
            failures.push(format!("{key} (recommended, set here) is not a text"));
        }
    }
    let Some(variables) = description["variableMeasured"].as_array() else {
        failures.push("variableMeasured is not a list".into());
        return failures;
    };
    let mut measured = BTreeSet::new();
    for v in variables {
        let name = v["name"].as_str();
        if v["@type"] != "PropertyValue" || name.is_none() || !v["description"].is_string() {
            failures.push(format!(
                "variableMeasured entry is no named, described PropertyValue: {v}"
            ));
        }
        if v.get("unitText").is_some_and(|u| !u.is_string()) {
            failures.push(format!("unitText is not a text: {v}"));
        }
        measured.extend(name.map(str::to_owned));
    }
    let data: Vec<&str> = dataset.files.keys().filter_map(|n| n.strip_prefix("data/")).collect();
    if data.is_empty() {
        failures.push("MISSING_DATA_DIRECTORY".into());
    }
    for file in &data {
        if !file.ends_with(".csv") {
            continue;
        }
        let Some(stem) = file.rsplit('/').next().and_then(|f| f.strip_suffix("_data.csv")) else {
            failures.push(format!("data/{file} does not end in _data.csv"));
            continue;
        };
        let pairs_ok = stem.split('_').all(|pair| {
            pair.split_once('-').is_some_and(|(k, v)| {
                !k.is_empty()
                    && k.chars().all(|c| c.is_ascii_lowercase())
                    && !v.is_empty()
                    && v.chars().all(|c| c.is_ascii_alphanumeric())
            })
        });
        if !pairs_ok {
            failures.push(format!("data/{file} is not named by key-value pairs"));
        }
        let text = String::from_utf8_lossy(&dataset.files[&format!("data/{file}")]).into_owned();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let columns: BTreeSet<String> = reader.headers().unwrap().iter().map(str::to_owned).collect();
        for missing in columns.difference(&measured) {
            failures.push(format!("column {missing} is not in variableMeasured"));
        }
        for extra in measured.difference(&columns) {
            failures.push(format!("variableMeasured {extra} is no column"));
        }
    }
    failures
}

#[tokio::test]
async fn a_dataset_holds_the_filters_trials_as_psych_ds() {
    let server = Server::start_with_args(&[
        "--researcher-key",
        KEY,
        "--dataset-license",
        "CC0-1.0",
        "--dataset-citation",
        "A. Tester, The dataset of a test, 2026.",
    ]);
    let recruit = recruited(&server, "PIDDATA42").await;
    let recruited_win = server.genuine_win(&recruit, LEVEL, Some(fresh_seed())).await;
    let other = Browser::consented(&server).await;
    let old_win = server.genuine_win(&other, LEVEL, Some(fresh_seed())).await;
    let leaver = Browser::consented(&server).await;
    let withdrawn_win = server.genuine_win(&leaver, LEVEL, Some(fresh_seed())).await;
    // One trial from long ago, for the date filter.
    let writer = server.db_writer().await;
    sqlx::query("UPDATE trials SET created_at = '2020-01-02T00:00:00Z' WHERE id = $1")
        .bind(&old_win)
        .execute(&writer)
        .await
        .unwrap();
    writer.close().await;

    let all = dataset(&server, "", None).await;
    assert_eq!(psych_ds_failures(&all), Vec::<String>::new());
    let ids = [&recruited_win, &old_win, &withdrawn_win];
    assert_eq!(all.trial_ids(), ids.iter().map(|s| s.to_string()).collect());
    let description = all.description();
    assert_eq!(description["license"], "CC0-1.0");
    assert_eq!(description["citation"], "A. Tester, The dataset of a test, 2026.");
    let seconds = description["variableMeasured"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == "completion_seconds")
        .unwrap();
    assert_eq!(seconds["unitText"], "s", "{seconds}");
    assert!(
        !all.header().contains(&"input_log".to_owned()),
        "the logs are in their own file"
    );

    // The logs: every trial with its input log, as the JSON Lines download gives them.
    let logs: Vec<Value> = all
        .text(LOGS)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(logs.len(), 3);
    for line in &logs {
        assert!(line["input_log"].as_array().is_some_and(|l| !l.is_empty()), "{line}");
    }
    // Every version played has its definition, and nothing else is there.
    let versions: BTreeSet<String> = all.rows().iter().map(|r| r["definition_version"].clone()).collect();
    let definitions: BTreeSet<String> = all
        .names()
        .iter()
        .filter_map(|n| n.strip_prefix(&format!("definitions/{GAME}@")))
        .map(|n| n.trim_end_matches(".json").to_owned())
        .collect();
    assert_eq!(definitions, versions);
    for version in &versions {
        let definition: Value = serde_json::from_str(&all.text(&format!("definitions/{GAME}@{version}.json"))).unwrap();
        assert_eq!(definition["name"], GAME);
    }
    let readme = all.text("README.md");
    assert!(readme.contains("swarmcontrol replay"), "{readme}");
    assert!(readme.contains("A. Tester, The dataset of a test, 2026."), "{readme}");

    // Recruiter ids: withheld without the key, and then the zip may be cached.
    let row_of = |d: &Dataset, id: &str| d.rows().into_iter().find(|r| r["trial_id"] == id).unwrap();
    assert_eq!(row_of(&all, &recruited_win)["recruiter"], "prolific");
    assert_eq!(row_of(&all, &recruited_win)["recruiter_participant"], "");
    assert_eq!(all.cache_control, None);
    let keyed = dataset(&server, "", Some(KEY)).await;
    assert_eq!(
        row_of(&keyed, &recruited_win)["recruiter_participant"],
        "prolific:PIDDATA42"
    );
    assert_eq!(keyed.cache_control.as_deref(), Some("no-store"));
    assert!(keyed.text(LOGS).contains("prolific:PIDDATA42"));
    assert!(!all.text(LOGS).contains("PIDDATA42"));
    let wrong = reqwest::Client::new()
        .get(server.url(&format!("/results/{GAME}/dataset.zip")))
        .bearer_auth("not-the-researcher-key-0123456789")
        .send()
        .await
        .unwrap();
    assert_eq!(wrong.status(), StatusCode::FORBIDDEN);

    // The date filter leaves the old trial out of every file.
    let recent = dataset(&server, "?from=2024-01-01", None).await;
    assert_eq!(psych_ds_failures(&recent), Vec::<String>::new());
    assert_eq!(
        recent.trial_ids(),
        [&recruited_win, &withdrawn_win].iter().map(|s| s.to_string()).collect()
    );
    assert!(!recent.text(LOGS).contains(&old_win));
    // The results page links to the dataset of its own filter.
    let (_, page) = Browser::new(&server)
        .get(&server, &format!("/results/{GAME}?from=2024-01-01"))
        .await;
    let link = page
        .split("href=\"")
        .find_map(|s| s.split('"').next().filter(|h| h.contains("/dataset.zip")))
        .unwrap_or_else(|| panic!("no dataset link: {page}"));
    assert!(link.starts_with(&format!("/results/{GAME}/dataset.zip?")), "{link}");
    assert!(link.contains("from=2024-01-01"), "{link}");

    // A withdrawal takes the participant's trials out of it.
    let done = common::withdraw(&leaver, &server).await;
    assert_eq!(done.status(), StatusCode::OK);
    let after = dataset(&server, "?status=all", Some(KEY)).await;
    assert_eq!(
        after.trial_ids(),
        [&recruited_win, &old_win].iter().map(|s| s.to_string()).collect()
    );
    assert!(!after.text(LOGS).contains(&withdrawn_win));
}

#[tokio::test]
async fn an_unknown_game_has_no_dataset() {
    let server = Server::start();
    let (status, _) = Browser::new(&server)
        .get(&server, "/results/no-such-game/dataset.zip")
        .await;
    assert_eq!(status, StatusCode::NOT_FOUND);
}
