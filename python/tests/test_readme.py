"""The examples of python/README.md run as written, in a folder holding what they read: a
download of the real server with a verified trial in it, and a won record."""

import re
import shutil
import subprocess
import sys

import swarmcontrol as sc
from conftest import FIXTURES, HERE
from server import Browser

README = HERE.parent / "README.md"


def examples():
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_there_are_five_examples():
    assert len(examples()) == 5


def test_the_examples_run_as_written(server, tmp_path):
    # The download: a controller's trial of the journal maze, played here by the paper's
    # controller and verified by the server as the controller's (its timeout, no pause).
    maze = sc.load("journal-maze")
    browser = Browser(server)
    browser.consent()
    start = {"game": "journal-maze", "controller": "vi-pf-or", "variant": "hexagon", "parameter": 5, "seed": 1}
    status, started = browser.post_json("/api/trials/start", start)
    assert status == 201, started
    env = maze.env(5, seed=1, variant="hexagon")
    env.reset()
    controller = maze.controller("vi-pf-or")
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(controller.action(env))
    record = env.record()
    assert maze.replay(dict(input_log=record.pop("input"), controller="vi-pf-or", **record))["verdict"] == "verified"
    _, receipt = browser.post_json("/api/trials", {"trial_id": started["trial_id"], "record": env.record()})
    assert browser.await_verdict(receipt["id"])["status"] == "verified"
    status, text = browser.request("GET", "/results/trials.jsonl?input_logs=true&source=ai")
    assert status == 200 and text.count("\n") == 1, text
    (tmp_path / "trials.jsonl").write_text(text)
    shutil.copy(FIXTURES / "won-varying-number-n30.json", tmp_path)
    outputs = []
    for i, code in enumerate(examples(), 1):
        run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, "example %d failed:\n%s" % (i, run.stderr)
        outputs.append(run.stdout)
    assert outputs[0].strip() == "1 of 1 re-verified"
    assert outputs[1].startswith("won in 51.7 s; the hexagon travelled ")
    assert outputs[2] == "running after 3000 ticks; the record verifies: verified\n"
    assert outputs[3].strip() == "delivered after 51.9 s"
    assert outputs[4].count("generation") == 3
