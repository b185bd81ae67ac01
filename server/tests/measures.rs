//! A game whose result is not a time (an experiment file with `"measure": "percent-saved"`,
//! as the predator game): the share saved is found by the server's replay and stored, and
//! everything downstream reads it (the results' statistics and their JSON, with no cutoff;
//! the end screen's headline and comparison, "saved more robots than"; the download's
//! `score` column). A trial that ran to its time limit has a result, one left on the way
//! has none.

mod common;

use std::path::Path;

use common::{submit_record, Browser, Server};
use serde_json::{json, Value};
use swarm_core::game::ParameterValue;
use swarm_core::input::{ControlInput, InputLog};
use swarm_core::outcome::{EndReason, Outcome};
use swarm_core::record::TrialRecord;
use swarm_core::sim::Simulation;
use swarm_core::Vec2;

/// Three robots in a column and a pursuer beside the middle one, which it sees (reach 3);
/// home to their right. Holding the pointer to the right (global law) brings the outer two
/// home; the middle one is caught.
fn shepherd() -> String {
    json!({
        "format": 1,
        "name": "shepherd",
        "title": "Shepherd",
        "how_to_play": ["Hold the pointer to the right."],
        "science": ["A test experiment."],
        "parameter": {"label": "Number of robots", "integers": {"min": 3, "max": 3, "step": 1}},
        "time_limit_s": 5,
        "measure": "percent-saved",
        "setup": {
            "walls": [{"box": {"center": [10, 19.8], "half": [10, 0.2]}}, {"box": {"center": [10, 0.2], "half": [10, 0.2]}},
                      {"box": {"center": [0.2, 10], "half": [0.2, 10]}}, {"box": {"center": [19.8, 10], "half": [0.2, 10]}}],
            "robots": {"count": "level", "radius": 0.3, "force": 0,
                       "spawn": {"grid": {"per_row": 1, "x": "10", "y": "4 + 4 * row"}}},
            "pieces": [{"shape": {"box": {"half": [0.3, 0.3]}}, "at": {"point": [10, 8.7]}, "density": 5}],
            "goals": [{"shape": {"circle": {"radius": 5}}, "at": [17, 8]}],
            "input": {"pointer": {"law": "global"}},
            "win": {"kind": "every-robot-saved-or-caught"},
            "predation": {"pursuer": 0, "force": 100, "reach": 3, "home": [17, 8], "home_radius": 5}
        }
    })
    .to_string()
}

/// The record of assignment `a`: the pointer held at `at` (or released) for up to `ticks`,
/// ended as the page ends it; and the share saved that its native replay found.
fn record(text: &str, a: &Value, at: Option<Vec2>, ticks: u32) -> (TrialRecord, f64) {
    let game = swarm_core::experiment::load(text).unwrap();
    let parameter: ParameterValue = serde_json::from_value(a["parameter"].clone()).unwrap();
    let seed = a["seed"].as_u64().unwrap();
    let mut sim = Simulation::new(game.scene(&parameter, None, seed).unwrap(), seed);
    let mut log = InputLog::new();
    let input = at.map_or_else(ControlInput::default, ControlInput::pointer);
    let mut won = false;
    while !won && sim.tick() < ticks {
        log.push(input);
        won = sim.step(input);
    }
    let (outcome, end_reason) = match (won, sim.tick() == game.max_ticks) {
        (true, _) => (Outcome::Won, None),
        (false, true) => (Outcome::Abandoned, Some(EndReason::TimeLimit)),
        (false, false) => (Outcome::Abandoned, Some(EndReason::Left)),
    };
    let record = TrialRecord {
        game: game.name.to_owned(),
        variant: None,
        parameter,
        seed,
        completion_ticks: sim.tick(),
        input: log,
        outcome,
        end_reason,
    };
    (record, sim.percent_saved())
}

async fn stored_score(server: &Server, id: &str) -> Option<f64> {
    let pool = server.db().await;
    let (score,): (Option<f64>,) = sqlx::query_as("SELECT score FROM trials WHERE id = $1")
        .bind(id)
        .fetch_one(&pool)
        .await
        .unwrap();
    pool.close().await;
    score
}

#[tokio::test]
async fn a_share_saved_is_replayed_stored_analysed_compared_and_downloaded() {
    let text = shepherd();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("shepherd.json"), &text).unwrap();
    let server = Server::start_with_args(&["--experiments", dir.path().to_str().unwrap()]);
    // Three players, one trial each: the results count a participant's first trial at a
    // level, and each of these is compared with the others'.
    let browser = Browser::consented(&server).await;
    let second = Browser::consented(&server).await;
    let third = Browser::consented(&server).await;
    let start_by = |who: &'static str| {
        let player = match who {
            "first" => &browser,
            "second" => &second,
            _ => &third,
        };
        let server = &server;
        async move {
            player
                .post_json(server, "/api/trials/start", &json!({"game": "shepherd"}))
                .await
        }
    };

    // Run to its end: the outer two robots home, the middle one caught.
    let a = start_by("first").await;
    let (herded, herded_share) = record(&text, &a, Some(Vec2::new(20.0, 10.0)), 300);
    assert_eq!(herded.outcome, Outcome::Won, "no robot left before the time limit");
    assert!((herded_share - 200.0 / 3.0).abs() < 1e-9, "{herded_share}");
    let herded_id = submit_record(&browser, &server, &a, &serde_json::to_value(&herded).unwrap()).await;
    assert_eq!(browser.await_verdict(&server, &herded_id).await["status"], "verified");
    assert_eq!(stored_score(&server, &herded_id).await, Some(herded_share));

    // Nobody steers until the time limit: a result too, whatever the pursuer left.
    let b = start_by("second").await;
    let (idle, idle_share) = record(&text, &b, None, 300);
    assert_eq!(idle.end_reason, Some(EndReason::TimeLimit));
    assert!(idle_share < herded_share);
    let idle_id = submit_record(&second, &server, &b, &serde_json::to_value(&idle).unwrap()).await;
    assert_eq!(second.await_verdict(&server, &idle_id).await["status"], "verified");
    assert_eq!(stored_score(&server, &idle_id).await, Some(idle_share));

    // Left after a sixth of a second: no result.
    let c = start_by("third").await;
    let (left, _) = record(&text, &c, Some(Vec2::new(20.0, 10.0)), 10);
    assert_eq!(left.end_reason, Some(EndReason::Left));
    let left_id = submit_record(&third, &server, &c, &serde_json::to_value(&left).unwrap()).await;
    assert_eq!(third.await_verdict(&server, &left_id).await["status"], "verified");
    assert_eq!(stored_score(&server, &left_id).await, None);

    // The statistics are of the shares, with no cutoff.
    let results = browser.get_json(&server, "/api/results/shepherd").await;
    assert_eq!(results["measure"], "percent-saved", "{results}");
    assert_eq!(results["counts"]["analysed"], 2, "{results}");
    assert_eq!(results["counts"]["excluded"], 0);
    assert_eq!(results["counts"]["abandoned"], 1, "the trial left on the way");
    let level = &results["levels"][0];
    assert_eq!(level["n"], 2);
    let mean = level["mean"].as_f64().unwrap();
    let expected = (herded_share + idle_share) / 2.0;
    assert!((mean - expected).abs() < 1e-2, "{mean} against {expected}");
    // Its replays: the largest share, the lower median of two (the smaller, which is also
    // the smallest), and the abandoned trial of median length (of the idle one's 300 ticks
    // and the left one's 10, the lower: the left one).
    let exemplars: Vec<(Value, &str)> = level["exemplars"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| (e["kinds"].clone(), e["trial"].as_str().unwrap()))
        .collect();
    assert_eq!(
        exemplars,
        [
            (json!(["best"]), herded_id.as_str()),
            (json!(["median", "worst"]), idle_id.as_str()),
            (json!(["typical-abandoned"]), left_id.as_str()),
        ],
        "{results}"
    );
    let (_, page) = browser.get(&server, "/results/shepherd").await;
    assert!(
        page.contains("Robots saved (%) of the trials that ran to their end"),
        "the table's caption"
    );
    assert!(page.contains("Does the parameter change robots saved?"));
    assert!(!page.contains("name=\"cutoff\""), "no cutoff for a share");
    assert!(page.contains("robots saved (%)"), "the plots' axis");
    let link = format!(r#"<a href="/trials/{herded_id}/replay" aria-label="largest share saved, 66.7 %"#);
    assert!(page.contains(&link), "{page}");

    // The end screen: the share, and where it stands (the idle trial saved fewer).
    let (_, end) = browser.get(&server, &format!("/trials/{herded_id}/end")).await;
    assert!(end.contains("You saved 66.7 % of the robots in"), "{end}");
    assert!(
        end.contains("You saved more robots than 1 of the 1 other finished game"),
        "{end}"
    );
    let (_, end) = third.get(&server, &format!("/trials/{left_id}/end")).await;
    assert!(end.contains("ended unfinished"), "{end}");

    // The download's score column.
    let csv = browser.get(&server, "/results/shepherd/trials.csv").await.1;
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let score_at = header.iter().position(|h| *h == "score").unwrap();
    let scores: std::collections::HashMap<String, String> = lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            (fields[0].to_owned(), fields[score_at].to_owned())
        })
        .collect();
    assert_eq!(scores[&herded_id].parse::<f64>().unwrap(), herded_share);
    assert_eq!(scores[&idle_id].parse::<f64>().unwrap(), idle_share);
    assert_eq!(scores[&left_id], "");
}

#[tokio::test]
async fn the_predator_game_is_served_and_its_trials_have_shares() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let server = Server::start_with_args(&["--experiments", folder.to_str().unwrap()]);
    let browser = Browser::consented(&server).await;
    let a = browser
        .post_json(&server, "/api/trials/start", &json!({"game": "predator"}))
        .await;
    let text = std::fs::read_to_string(folder.join("predator.json")).unwrap();
    // A second of the pointer held toward home, then the page left: verified, no share. (A
    // second cannot end the game, whatever controller and seed were drawn: the robots start
    // spread over the field, and not all hundred can reach home or the pursuer in it.)
    let (left, _) = record(&text, &a, Some(Vec2::new(0.0, 20.0)), 60);
    assert_eq!(left.end_reason, Some(EndReason::Left), "still running after a second");
    let id = submit_record(&browser, &server, &a, &serde_json::to_value(&left).unwrap()).await;
    assert_eq!(browser.await_verdict(&server, &id).await["status"], "verified");
    assert_eq!(stored_score(&server, &id).await, None);
    let results = browser.get_json(&server, "/api/results/predator").await;
    assert_eq!(results["measure"], "percent-saved");
    assert_eq!(results["counts"]["abandoned"], 1, "{results}");
}
