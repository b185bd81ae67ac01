"""A trial played in Python is a trial the real server verifies: an experiment file of our
own (tests/experiments/maze-of-thirty.json, which the project does not ship) served by the
built server, a trial started through the API, played through ``env`` with a won fixture's
inputs, submitted as ``env.record()`` and verified; then the download of it, read with
``read_trials``, replays in Python to the hash the server stored."""

import csv
import subprocess

import swarmcontrol as sc
from conftest import HERE, fixture
from server import Browser


def play(env, record):
    env.reset()
    for run in record["input"]:
        for _ in range(run["n"]):
            _, _, terminated, truncated, _ = env.step(run["k"])
    return terminated, truncated


def test_a_python_trial_of_our_own_experiment_verifies_on_the_server(server, tmp_path):
    e = sc.load(HERE / "experiments" / "maze-of-thirty.json")
    browser = Browser(server)
    browser.consent()
    status, started = browser.post_json("/api/trials/start", {"game": e.name})
    assert status == 201, started
    assert started["parameter"] == 30

    env = e.env(started["parameter"], seed=started["seed"])
    terminated, truncated = play(env, fixture("won-varying-number-n30.json"))
    assert terminated and not truncated
    record = env.record()
    assert record["outcome"] == "won" and record["completion_ticks"] == 3103
    mine = e.replay(record)
    assert mine["verdict"] == "verified"

    status, receipt = browser.post_json("/api/trials", {"trial_id": started["trial_id"], "record": record})
    assert status == 201, receipt
    verdict = browser.await_verdict(receipt["id"])
    assert verdict["status"] == "verified", verdict

    # The download with input logs, read back and replayed here: the server's hash.
    status, text = browser.request("GET", "/results/%s/trials.jsonl?input_logs=true" % e.name)
    assert status == 200, text
    download = tmp_path / "trials.jsonl"
    download.write_text(text)
    df = sc.read_trials(download)
    row = df[df["trial_id"] == receipt["id"]].iloc[0]
    assert row["parameter"] == 30 and row["input_log"] == record["input"]
    assert row["final_hash"] == mine["final_hash"]
    assert sc.replay_many([row.to_dict()])[0] == mine

    status, text = browser.request("GET", "/results/%s/trials.csv?input_logs=true" % e.name)
    assert status == 200
    as_csv = tmp_path / "trials.csv"
    as_csv.write_text(text)
    row = sc.read_trials(as_csv).iloc[0]
    assert row["parameter"] == 30 and row["input_log"] == record["input"]
    assert e.replay(row.to_dict())["final_hash"] == mine["final_hash"]

    # The Psych-DS dataset of the experiment: its logs carry every column.
    req = browser.opener.open(server.base + "/results/%s/dataset.zip" % e.name)
    dataset = tmp_path / "dataset.zip"
    dataset.write_bytes(req.read())
    rows = sc.read_trials(dataset)
    assert list(rows["trial_id"]) == [receipt["id"]]
    assert sc.replay_many(rows.to_dict("records"))[0]["final_hash"] == mine["final_hash"]

    # The derived measures from Python are swarmcontrol replay --measures' own.
    out = tmp_path / "measures.csv"
    cli = subprocess.run(
        [server.binary, "replay", str(download), "--experiments", str(HERE / "experiments"), "--measures", str(out)],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stderr
    theirs = next(csv.DictReader(out.open()))
    ours = e.replay(record, measures=True)["measures"]
    assert len(ours) == 10
    for name, value in ours.items():
        assert theirs[name] == ("" if value is None else repr(value)) or float(theirs[name]) == value, name


def test_a_forged_python_record_is_rejected_by_the_server(server):
    e = sc.load(HERE / "experiments" / "maze-of-thirty.json")
    browser = Browser(server)
    browser.consent()
    _, started = browser.post_json("/api/trials/start", {"game": e.name})
    env = e.env(started["parameter"], seed=started["seed"])
    play(env, fixture("won-varying-number-n30.json"))
    record = env.record()
    record["completion_ticks"] = 3000
    assert e.replay(record)["verdict"] == "rejected"
    status, receipt = browser.post_json("/api/trials", {"trial_id": started["trial_id"], "record": record})
    assert status == 201, receipt
    assert browser.await_verdict(receipt["id"])["status"] == "rejected"
