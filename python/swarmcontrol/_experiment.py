"""Experiments: a built-in game or an experiment file, and replays by the verifier."""

import json
import os

from . import _core

# Experiments loaded from files, by name: replay_many finds a record's game here when it is
# not a built-in one.
_loaded = {}


def _verdict(t):
    verdict, reason, outcome, ticks, end_reason, score, final_hash, measures = t
    out = {
        "verdict": verdict,
        "reason": reason,
        "outcome": outcome,
        "completion_ticks": ticks,
        "end_reason": end_reason,
        "score": score,
        "final_hash": final_hash,
    }
    if measures is not None:
        out["measures"] = dict(measures)
    return out


def _plain(v):
    """numpy's scalars (a DataFrame row's numbers) as the Python numbers JSON takes."""
    if hasattr(v, "item"):
        return v.item()
    raise TypeError("%r is not JSON" % (v,))


# The keys of a record as the API takes it (TrialRecord); a download row has others.
_RECORD_KEYS = ("game", "variant", "parameter", "seed", "input", "outcome", "completion_ticks", "end_reason")


def _as_record(record):
    """A record as the API and ``env.record()`` give it, or a download row (JSON Lines or
    a parsed CSV row, with ``input_log``): the record JSON and who played it."""
    if "input_log" in record:
        log = record["input_log"]
        if isinstance(log, str):
            log = json.loads(log)
        if log is None or record.get("seed") is None:
            raise ValueError(
                "trial %s has no seed or input log: download with input logs "
                "(/results/trials.jsonl?input_logs=true)" % record.get("trial_id")
            )
        rec = {k: record.get(k) for k in _RECORD_KEYS if k not in ("input",)}
        rec["input"] = log
        rec["seed"] = int(rec["seed"])
        rec["completion_ticks"] = int(rec["completion_ticks"])
        rec = {k: v for k, v in rec.items() if v is not None and v == v}  # drop None and NaN
        controller = record.get("controller")
        if controller is not None and controller != controller:  # NaN from pandas
            controller = None
        return json.dumps(rec, default=_plain), controller or None
    return json.dumps(record, default=_plain), None


class Experiment:
    """A game: built in (``load("varying-number")``) or an experiment file checked as the
    server checks it (``load("experiments/my-game.json")``)."""

    def __init__(self, game):
        self._game = game

    @property
    def name(self):
        return self._game.name

    @property
    def title(self):
        return self._game.title

    @property
    def version(self):
        """The definition's content hash (the version trials are assigned under)."""
        return self._game.version

    @property
    def levels(self):
        """Every level of the parameter (numbers or names)."""
        return [json.loads(v) for v in self._game.levels_json]

    @property
    def variants(self):
        return list(self._game.variants)

    @property
    def input_kind(self):
        """``"keys"`` or ``"pointer"``."""
        return self._game.input_kind

    @property
    def measure(self):
        """``"completion-time"`` or ``"percent-saved"``."""
        return self._game.measure

    @property
    def max_ticks(self):
        return self._game.max_ticks

    def replay(self, record, measures=False):
        """The verifier's answer on a record (a dict as the API, the downloads or
        ``env.record()`` give it): ``verdict`` (``"verified"`` or ``"rejected"``, with
        ``reason``), ``outcome``, ``completion_ticks``, ``end_reason``, ``score`` (the share
        saved, where that is the measure) and ``final_hash``; with ``measures=True`` also
        ``measures``, the derived measures of ``swarmcontrol replay --measures``
        (docs/data-dictionary.md, "Derived measures") computed on the same replay, for a
        verified record. A malformed record raises ``ValueError`` with the server's
        message."""
        text, controller = _as_record(record)
        return _verdict(self._game.verify(text, controller, measures))

    def replay_log(self, record):
        """The bare replay of a record's log, under no rule but the win test (input after a
        win is ignored): ``outcome``, ``ticks`` and ``final_hash``, what the determinism
        fixtures (tests/fixtures/replays.json) record. ``replay`` is the verifier's."""
        text, _ = _as_record(record)
        outcome, ticks, final_hash = self._game.replay_log(text)
        return {"outcome": outcome, "ticks": ticks, "final_hash": final_hash}

    def env(self, level, seed, variant=None):
        """A Gymnasium environment of one level (needs the ``gymnasium`` extra)."""
        try:
            from .env import SwarmEnv
        except ImportError as e:
            if e.name != "gymnasium":
                raise
            raise ImportError("Experiment.env needs gymnasium: pip install './python[gymnasium]'") from None

        return SwarmEnv(self, level, seed, variant)

    def trial(self, level, seed, variant=None):
        """A bare trial of one level and seed, stepped by hand (no Gymnasium needed)."""
        return _core.Trial(self._game, json.dumps(level), int(seed), variant)

    def controller(self, preset="vi-pf-or"):
        """The automatic controller ``preset`` (``controller_presets()``) for this game's
        environments: ``ctl.action(env)`` gives the next tick's action."""
        from .controller import Controller

        return Controller(self, preset)

    def __repr__(self):
        return "Experiment(%r, version=%r)" % (self.name, self.version)


def load(name_or_path):
    """A built-in game by name, or an experiment file by path, checked as the server checks
    it: a bad file raises ``ValueError`` with the server's message (the path first)."""
    path = os.fspath(name_or_path)
    if path in _core.builtin_names():
        return Experiment(_core.Game.builtin(path))
    if not os.path.exists(path):
        raise ValueError(
            "%r is neither a built-in game (%s) nor an experiment file" % (path, ", ".join(_core.builtin_names()))
        )
    with open(path, encoding="utf-8") as f:
        text = f.read()
    stem = os.path.splitext(os.path.basename(path))[0]
    try:
        game = _core.Game.from_file(stem, text)
    except ValueError as e:
        raise ValueError("%s: %s" % (path, e)) from None
    _loaded[game.name] = game
    return Experiment(game)


def _game_of(name):
    if name in _loaded:
        return _loaded[name]
    return _core.Game.builtin(name)


def replay_many(records, threads=None, measures=False):
    """``Experiment.replay`` of many records (of any built-in game, or of one loaded from a
    file), on ``threads`` threads (default: every core), the GIL released. Returns the
    answers in order; a record that cannot be replayed (malformed, of a game not loaded, an
    imported row without a log) has verdict ``"invalid"`` and its reason."""
    answers = [None] * len(records)
    texts, controllers, games, at = [], [], [], []
    for i, r in enumerate(records):
        try:
            if r.get("origin") == "imported":
                raise ValueError("an imported trial has no input log to replay")
            text, controller = _as_record(r)
            game = _game_of(r["game"])
        except ValueError as e:
            answers[i] = {"verdict": "invalid", "reason": str(e)}
            continue
        texts.append(text)
        controllers.append(controller)
        games.append(game)
        at.append(i)
    n = threads or os.cpu_count() or 1
    for i, (ok, err) in zip(at, _core.verify_many(games, texts, controllers, int(n), bool(measures))):
        answers[i] = _verdict(ok) if ok is not None else {"verdict": "invalid", "reason": err}
    return answers
