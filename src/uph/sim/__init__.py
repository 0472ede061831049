"""Fixed-step simulation: RK4, zero-order-hold controller ticks, compiled loop, logs."""

from uph.sim.integrators import integrate_plant, rk4_step
from uph.sim.loop import run_loop
from uph.sim.simulate import (
    DT_MAX,
    MODELS,
    nominal_params,
    resolve_controller,
    resolve_params,
    simulate,
    simulate_summary,
    to_dataset,
)

__all__ = ["DT_MAX", "MODELS", "integrate_plant", "nominal_params", "resolve_controller",
           "resolve_params", "rk4_step", "run_loop", "simulate", "simulate_summary",
           "to_dataset"]
