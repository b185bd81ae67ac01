"""A level of a game as a Gymnasium environment, under the page's rules for a program: one
``step`` is one simulated tick (1/60 s) with the page's input model (the key ramp is the
core's), there is no idle pause, and the game's time limit truncates.

Actions: keys games take ``Discrete(16)``, the held-key bit mask (left 1, right 2, up 4,
down 8); pointer games take ``Box([0, 0, 0], [20, 20, 1])``: the pointer's x and y in world
units and whether it is pressed (>= 0.5). Either also takes ``{"force": (ux, uy)}``, a
control vector in full-force units, which is what the automatic controller gives.

Observations: a dict of float32 arrays: ``robots`` (n, 2) positions, ``pieces`` (m, 3) the
pushed pieces' x, y and angle, and ``goals`` (g, 2) the goals' centres (the keys a game has
none of are left out). ``info`` has ``tick``, the swarm's ``mean`` (2,), ``covariance``
(2, 2, population) and ``hull`` (k, 2), the ``state`` and, once the trial has one, its
``result`` under the game's measure.

Reward: -1 per tick; in a game measured by the share saved, the percentage saved (0..100)
is added on the last tick. ``terminated`` is the game's own end (its win test, which in the
predator game is every robot saved or caught), ``truncated`` the time limit.
"""

import json

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core


def _array(raw, cols):
    return np.frombuffer(raw, dtype="<f4").reshape(-1, cols).astype(np.float32)


class SwarmEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, experiment, level, seed, variant=None):
        super().__init__()
        self.experiment = experiment
        self.level = level
        self.variant = variant
        self._seed = int(seed)
        self._trial = experiment.trial(level, self._seed, variant)
        self._keys = experiment.input_kind == "keys"
        if self._keys:
            self.action_space = spaces.Discrete(16)
        else:
            self.action_space = spaces.Box(
                low=np.array([0, 0, 0], dtype=np.float32),
                high=np.array([20, 20, 1], dtype=np.float32),
                dtype=np.float32,
            )
        # The field is 20 x 20 world units inside its walls; angles are atan2's.
        pi = np.float32(np.pi)
        bounds = {
            "robots": (self._trial.robot_count, [0, 0], [20, 20]),
            "pieces": (self._trial.piece_count, [0, 0, -pi], [20, 20, pi]),
            "goals": (self._trial.goal_count, [0, 0], [20, 20]),
        }
        self.observation_space = spaces.Dict(
            {
                k: spaces.Box(
                    low=np.tile(np.array(lo, dtype=np.float32), (n, 1)),
                    high=np.tile(np.array(hi, dtype=np.float32), (n, 1)),
                    dtype=np.float32,
                )
                for k, (n, lo, hi) in bounds.items()
                if n > 0
            }
        )

    @property
    def trial(self):
        """The core's trial under this environment (for the controller and the record)."""
        return self._trial

    @property
    def seed_used(self):
        return self._seed

    def _obs(self):
        t = self._trial
        obs = {"robots": _array(t.robots(), 2), "pieces": _array(t.pieces(), 3), "goals": _array(t.goals(), 2)}
        return {k: v for k, v in obs.items() if k in self.observation_space.spaces}

    def _info(self):
        t = self._trial
        info = {"tick": t.tick, "state": t.state, "result": t.result()}
        m = t.moments()
        if m is not None:
            mx, my, vx, vy, cxy = m
            info["mean"] = np.array([mx, my], dtype=np.float32)
            info["covariance"] = np.array([[vx, cxy], [cxy, vy]], dtype=np.float32)
            info["hull"] = _array(t.hull(), 2)
        return info

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed = int(seed)
        self._trial = self.experiment.trial(self.level, self._seed, self.variant)
        return self._obs(), self._info()

    def step(self, action):
        t = self._trial
        if isinstance(action, dict):
            u = action["force"]
            state = t.step(force=(float(u[0]), float(u[1])))
        elif self._keys:
            state = t.step(keys=int(action))
        else:
            a = np.asarray(action, dtype=np.float64)
            pointer = (float(a[0]), float(a[1])) if a[2] >= 0.5 else None
            state = t.step(pointer=pointer)
        reward = -1.0
        ended = state in ("won", "time-limit", "ended")
        if ended and self.experiment.measure == "percent-saved":
            reward += t.percent_saved()
        terminated = state in ("won", "ended")
        truncated = state == "time-limit"
        return self._obs(), reward, terminated, truncated, self._info()

    def record(self):
        """The trial so far as a record (a dict), what the page would submit: it verifies
        by ``Experiment.replay`` and on the server. Won or ended at the time limit; while it
        still runs, abandoned because its player left. A person's rules pause a trial after
        600 ticks without input: a record with such a stretch is rejected as a person's."""
        return json.loads(self._trial.record_json())

    def final_hash(self):
        """The core's state hash now (what a verified record's ``final_hash`` is at its end)."""
        return self._trial.state_hash()
