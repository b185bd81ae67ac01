"""SwarmControl's core for Python: the deterministic swarm simulation the site runs, its
replay verifier, a Gymnasium environment and the journal paper's automatic controller.

Every rule, replay and decision is the Rust core's own code (``swarm-core``), the code the
server verifies trials with and the browser plays them with, so a replay here is the
server's answer bit for bit.
"""

from ._experiment import Experiment, load, replay_many
from ._trials import read_trials

__all__ = ["Experiment", "load", "replay_many", "read_trials", "builtin_games", "controller_presets"]


def builtin_games():
    """The names ``load`` knows without a file: the six experiments and the journal maze."""
    from . import _core

    return list(_core.builtin_names())


def controller_presets():
    """The automatic controller's presets: the paper's five rows and ``ours``."""
    from . import _core

    return list(_core.preset_names())
