"""The Gymnasium environment: it passes Gymnasium's own checker for a keys game and a
pointer game, a won fixture's inputs win through it on the fixture's last tick with the
verifier's final state, and the paper's controller delivers in the journal maze on the
Rust tests' seed with their ticks and hash (tests/tests/controller.rs)."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import swarmcontrol as sc
from conftest import fixture


@pytest.mark.parametrize("game,level", [("varying-number", 30), ("varying-control", "attractive")])
def test_check_env_passes(game, level):
    env = sc.load(game).env(level, seed=1)
    check_env(env, skip_render_check=True)


def test_the_observation_is_the_scene():
    env = sc.load("varying-number").env(30, seed=1)
    obs, info = env.reset(seed=1)
    assert obs["robots"].shape == (30, 2) and obs["robots"].dtype == np.float32
    assert obs["pieces"].shape == (1, 3) and obs["goals"].shape == (1, 2)
    assert np.allclose(obs["goals"][0], [17, 3.35])
    assert np.allclose(info["mean"], obs["robots"].mean(axis=0), atol=1e-4)
    assert np.allclose(info["covariance"], np.cov(obs["robots"].T, bias=True), atol=1e-3)
    assert info["hull"].shape[1] == 2 and 3 <= len(info["hull"]) <= 30


def test_a_won_fixture_wins_through_env_on_its_last_tick():
    record = fixture("won-varying-number-n30.json")
    e = sc.load("varying-number")
    env = e.env(record["parameter"], seed=record["seed"])
    env.reset()
    ticks, ret, ends = 0, 0.0, []
    for run in record["input"]:
        for _ in range(run["n"]):
            _, reward, terminated, truncated, info = env.step(run["k"])
            ticks += 1
            ret += reward
            ends.append(terminated or truncated)
    assert ends.index(True) == len(ends) - 1 == record["completion_ticks"] - 1
    assert terminated and not truncated and info["state"] == "won"
    assert ret == -record["completion_ticks"]
    assert info["result"] == pytest.approx(record["completion_ticks"] / 60)
    played = env.record()
    assert played == record
    v = e.replay(played)
    assert v["verdict"] == "verified" and v["final_hash"] == env.final_hash()


def test_the_time_limit_truncates_and_the_record_says_so():
    e = sc.load("robot-positioning")
    env = e.env(1, seed=5)
    env.reset()
    steps, truncated = 0, False
    while not truncated:
        _, _, terminated, truncated, _ = env.step(0)
        assert not terminated
        steps += 1
    assert steps == e.max_ticks
    record = env.record()
    assert (record["outcome"], record["end_reason"]) == ("abandoned", "time-limit")
    # A program may idle; a person's page would have paused it: not a person's trial.
    assert e.replay(record)["verdict"] == "rejected"


def test_the_pointer_is_pressed_only_at_half_or_more():
    e = sc.load("varying-control")
    env = e.env("attractive", seed=2)
    env.reset()
    env.step(np.array([5, 5, 0.4], dtype=np.float32))
    env.step(np.array([5, 5, 1.0], dtype=np.float32))
    runs = env.record()["input"]
    assert [r.get("p") for r in runs] == [None, [500, 500]]


def test_the_paper_controller_delivers_in_the_journal_maze_as_the_rust_tests_say():
    e = sc.load("journal-maze")
    env = e.env(5, seed=1, variant="hexagon")
    env.reset()
    ctl = e.controller("vi-pf-or")
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(ctl.action(env))
    # tests/fixtures/ai-vi-pf-or.json, seed 1: delivered after 3111 ticks.
    assert terminated and info["tick"] == 3111
    assert env.final_hash() == "ccec49f77056bbfc"
    assert ctl.mode in ("push", "variance", "regather", "stuck")


def test_the_controller_refuses_a_world_it_cannot_drive():
    e = sc.load("robot-positioning")
    env = e.env(3, seed=1)
    with pytest.raises(ValueError, match="S-maze"):
        e.controller("vi-pf-or").action(env)
    with pytest.raises(ValueError, match="unknown controller"):
        e.controller("hal")
