"""The journal paper's automatic controller for a Python environment: the core's autopilot
(the one ``/watch`` and the sweeps run), reading the world after each tick and giving the
next tick's control vector."""

import numpy as np

from . import _core


class Controller:
    """``preset`` (``controller_presets()``: the paper's ``vi``, ``vi-pf``, ``vi-or``,
    ``bfs-pf-or``, ``vi-pf-or``, and ``ours``) in ``experiment``'s worlds. Call
    ``action(env)`` once per tick; a new trial (``env.reset``) gets a fresh controller."""

    def __init__(self, experiment, preset="vi-pf-or"):
        if preset not in _core.preset_names():
            raise ValueError("unknown controller %r; the presets are %s" % (preset, ", ".join(_core.preset_names())))
        self.experiment = experiment
        self.preset = preset
        self._for = None
        self._pilot = None

    def action(self, env):
        """The action for ``env``'s next tick: ``{"force": array([ux, uy])}``, which
        ``env.step`` takes in every game."""
        trial = env.trial
        if self._for is not trial:
            self._pilot = _core.Controller(trial, self.preset)
            self._for = trial
        ux, uy = self._pilot.act(trial)
        return {"force": np.array([ux, uy], dtype=np.float64)}

    @property
    def mode(self):
        """The last decision's mode: push, variance, regather, stuck or failed."""
        return None if self._pilot is None else self._pilot.mode
