"""The sea and the air around the boat, and what its sensors add (issue 12).

Model layer: plain functions and compiled kernels that import only ``uph.params``,
``uph.units``, ``uph.jit`` and ``uph.errors``. Directions are where the wave, current or wind
goes TO, compass angle clockwise from north (NED x); docs/model.md, "Environment".

- :mod:`~uph.environment.waves`: JONSWAP components, the field zeta(x, y, t), phasor kernels;
- :mod:`~uph.environment.current`: uniform current, water-relative velocity;
- :mod:`~uph.environment.wind`: relative wind, Blendermann loads, Harris gusts;
- :mod:`~uph.environment.sensors`: counter-based seeded noise, heading bias.
"""

from uph.environment.current import current_body, current_ned, ground_velocity, water_relative
from uph.environment.sensors import measure, noise, sensor_constants, standard_normal
from uph.environment.waves import (
    jonswap,
    make_table,
    phasor_reset,
    phasor_sample,
    phasor_step,
    wave_components,
    wave_elevation,
    wave_kinematics,
    wave_series,
    wave_sum,
)
from uph.environment.wind import (
    blendermann,
    gust_components,
    gust_series,
    gust_spectrum,
    relative_wind,
    wind_constants,
    wind_load,
)

__all__ = [
    "blendermann",
    "current_body",
    "current_ned",
    "ground_velocity",
    "gust_components",
    "gust_series",
    "gust_spectrum",
    "jonswap",
    "make_table",
    "measure",
    "noise",
    "phasor_reset",
    "phasor_sample",
    "phasor_step",
    "relative_wind",
    "sensor_constants",
    "standard_normal",
    "wave_components",
    "wave_elevation",
    "wave_kinematics",
    "wave_series",
    "wave_sum",
    "water_relative",
    "wind_constants",
    "wind_load",
]
