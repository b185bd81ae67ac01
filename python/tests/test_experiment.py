"""Loading: the built-in games by name, a file experiment by path, and a bad file with the
server's own message (the path first, then the field and what is wrong)."""

import json

import pytest

import swarmcontrol as sc
from conftest import HERE, REPO


def test_a_built_in_game_describes_itself():
    e = sc.load("varying-number")
    assert (e.name, e.input_kind, e.measure) == ("varying-number", "keys", "completion-time")
    assert e.levels[0] == 1 and e.levels[-1] == 500 and len(e.levels) == 500
    assert e.variants == ["constant-total-force", "diameter-force"]
    assert len(e.version) == 16
    assert sc.load("varying-visualization").levels == ["full-state", "convex-hull", "mean-variance", "mean"]
    assert sc.load("foraging").input_kind == "pointer"
    assert "journal-maze" in sc.builtin_games()


def test_a_file_experiment_loads_with_the_servers_version():
    e = sc.load(HERE / "experiments" / "maze-of-thirty.json")
    assert (e.name, e.levels, e.variants, e.max_ticks) == ("maze-of-thirty", [30], ["original"], 7200)
    assert e.version == "c7f49f0f09cbba16"  # what `swarmcontrol check-experiment` prints


def test_a_bad_file_raises_the_servers_message(tmp_path):
    text = json.loads((REPO / "experiments" / "puzzle.json").read_text())
    text["time_limit_s"] = -5
    bad = tmp_path / "puzzle.json"
    bad.write_text(json.dumps(text))
    with pytest.raises(ValueError) as e:
        sc.load(bad)
    assert str(e.value).startswith("%s: time_limit_s: " % bad)

    misnamed = tmp_path / "not-puzzle.json"
    misnamed.write_text((REPO / "experiments" / "puzzle.json").read_text())
    with pytest.raises(ValueError) as e:
        sc.load(misnamed)
    assert str(e.value) == '%s: name: the file of experiment "puzzle" must be called puzzle.json' % misnamed


def test_an_unknown_name_is_neither_game_nor_file():
    with pytest.raises(ValueError, match="neither a built-in game"):
        sc.load("chess")
