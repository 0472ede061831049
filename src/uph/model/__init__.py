"""Pure planing-hull physics (plain functions, paper equation numbers in the docstrings)."""

from uph.model.hydrostatics import added_mass_matrix
from uph.model.kinematics import euler_rate_matrix, kinematics, rotation_matrix
from uph.model.manoeuvring import SwayYaw, sway_yaw_derivatives
from uph.model.planing import (
    friction_drag,
    mean_velocity_ratio,
    normal_force,
    normal_force_simple,
    pitching_moment,
    surge_resistance,
    thrust_required,
    total_moment,
    trim_moment,
)
from uph.model.planing_hull import (
    Equilibrium,
    equilibrium,
    equilibrium_curve,
    heave_pitch_matrices,
    porpoising_margin,
)
from uph.model.plant import derivative, planing_regime, plant_constants, total_mass_matrix
from uph.model.rigid_body import coriolis_matrix, inertia_about_origin, mass_matrix
from uph.model.rudder import rudder_rate, rudder_yaw_moment

__all__ = [
    "Equilibrium",
    "SwayYaw",
    "sway_yaw_derivatives",
    "planing_regime",
    "equilibrium",
    "equilibrium_curve",
    "heave_pitch_matrices",
    "porpoising_margin",
    "added_mass_matrix",
    "coriolis_matrix",
    "derivative",
    "euler_rate_matrix",
    "friction_drag",
    "inertia_about_origin",
    "kinematics",
    "mass_matrix",
    "mean_velocity_ratio",
    "normal_force",
    "normal_force_simple",
    "pitching_moment",
    "plant_constants",
    "rotation_matrix",
    "rudder_rate",
    "rudder_yaw_moment",
    "surge_resistance",
    "thrust_required",
    "total_mass_matrix",
    "total_moment",
    "trim_moment",
]
