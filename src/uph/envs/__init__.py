"""Gymnasium environments (``pip install "uph[gym]"``).

Importing this package registers ``uph/HeadingControl-v0`` and ``uph/PlaningHull-v0``
with Gymnasium, so in a fresh interpreter either of these works::

    import gymnasium
    env = gymnasium.make("uph.envs:uph/HeadingControl-v0")   # imports uph.envs first

    import uph.envs
    env = gymnasium.make("uph/HeadingControl-v0")

uph also declares :func:`register_envs` under the ``gymnasium.envs`` entry point, the plugin
hook Gymnasium 0.26-0.29 read on import; Gymnasium 1.0 removed that hook, so with
Gymnasium >= 1.0 the module must be named or imported as above. The environments are
described in :mod:`uph.envs.planing_hull`.
"""

from __future__ import annotations

import gymnasium

from uph.envs.planing_hull import (
    DEFAULT_RANDOMIZATION,
    OBSERVATION,
    HeadingControlEnv,
    PlaningHullEnv,
)

ENVIRONMENTS = {
    HeadingControlEnv.env_id: "uph.envs.planing_hull:HeadingControlEnv",
    PlaningHullEnv.env_id: "uph.envs.planing_hull:PlaningHullEnv",
}
"""Environment id -> entry point."""


def register_envs() -> None:
    """Register the uph environments with Gymnasium (once; a second call does nothing)."""
    for env_id, entry_point in ENVIRONMENTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)


register_envs()

__all__ = ["DEFAULT_RANDOMIZATION", "ENVIRONMENTS", "OBSERVATION", "HeadingControlEnv",
           "PlaningHullEnv", "register_envs"]
