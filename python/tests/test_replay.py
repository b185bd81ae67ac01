"""Replays from Python are the core's: the determinism fixtures to their native hashes, the
2017 games' won records (loaded from their experiment files) verified with theirs, the
predator's ended trial with its share saved, and many on two threads as on one."""

import copy

import pytest

import swarmcontrol as sc
from conftest import REPO, fixture

HASHES_2017 = {
    "peg-in-hole": ("won-peg-in-hole-n40.json", "bcee94d4d86e4365"),
    "assembly": ("won-assembly-noise-0.json", "8920fb2e4e1cd2ac"),
    "assembly-and-delivery": ("won-assembly-and-delivery-density-1000.json", "26ee9d0e6f8e238f"),
    "puzzle": ("won-puzzle-size-200.json", "de517eea19e5991c"),
}


def test_every_replay_fixture_replays_to_its_native_hash():
    fixtures = fixture("replays.json")
    assert len(fixtures) >= 3
    for f in fixtures:
        r = sc.load(f["record"]["game"]).replay_log(f["record"])
        assert (r["outcome"], r["ticks"], r["final_hash"]) == (
            f["expected_outcome"],
            f["expected_ticks"],
            f["expected_hash"],
        ), f["name"]


def test_the_hash_depends_on_the_input():
    f = fixture("replays.json")[0]
    changed = copy.deepcopy(f["record"])
    changed["seed"] += 1
    changed["parameter"] = 99
    assert sc.load("varying-number").replay_log(changed)["final_hash"] != f["expected_hash"]


@pytest.mark.parametrize("game", sorted(HASHES_2017))
def test_the_2017_fixtures_verify_with_their_native_hashes(game):
    file, expected = HASHES_2017[game]
    e = sc.load(REPO / "experiments" / ("%s.json" % game))
    record = fixture(file)
    v = e.replay(record)
    assert v["verdict"] == "verified", v["reason"]
    assert (v["outcome"], v["completion_ticks"], v["final_hash"]) == ("won", record["completion_ticks"], expected)
    # The same log cut 30 ticks short wins nothing: the claimed win is rejected.
    short = copy.deepcopy(record)
    short["input"][-1]["n"] -= 30
    if short["input"][-1]["n"] <= 0:
        short["input"].pop()
    assert e.replay(short)["verdict"] == "rejected"


def test_the_predator_trial_ends_with_its_share_saved():
    e = sc.load(REPO / "experiments" / "predator.json")
    assert e.measure == "percent-saved"
    v = e.replay(fixture("ended-predator-global.json"))
    assert v["verdict"] == "verified", v["reason"]
    assert v["score"] == pytest.approx(41.0)


def test_a_forged_time_is_rejected_with_the_verifiers_reason():
    record = fixture("won-varying-number-n30.json")
    record["completion_ticks"] -= 1
    v = sc.load("varying-number").replay(record)
    assert v["verdict"] == "rejected"
    assert "completion after 3102 ticks" in v["reason"]


def test_a_malformed_record_raises_the_servers_message():
    record = fixture("won-varying-number-n30.json")
    record["parameter"] = 501
    with pytest.raises(ValueError, match="outside the domain"):
        sc.load("varying-number").replay(record)


def test_replay_many_on_two_threads_equals_one():
    records = [fixture("won-varying-number-n30.json"), fixture("won-varying-noise-0.json")]
    records += [fixture("won-robot-positioning-n1.json"), fixture("won-varying-visualization-mean.json")]
    forged = copy.deepcopy(records[0])
    forged["outcome"] = "abandoned"
    records.append(forged)
    one = sc.replay_many(records, threads=1)
    two = sc.replay_many(records, threads=2)
    assert one == two
    assert [v["verdict"] for v in one] == ["verified"] * 4 + ["rejected"]
    assert one[0] == sc.load("varying-number").replay(records[0])


def test_a_record_with_numpy_numbers_replays_as_with_python_ones():
    import numpy as np

    record = fixture("won-varying-number-n30.json")
    plain = sc.load("varying-number").replay(record)
    record.update(parameter=np.int64(30), seed=np.uint32(1), completion_ticks=np.int32(3103))
    assert sc.load("varying-number").replay(record) == plain
