"""Your own controller: a PD heading law with a surge feed-forward, in Python and compiled.

Both follow the controller protocol (README "Your own controller"): ``initial_state()`` and
``step(state, measurement, reference) -> (command, new_state, diagnostics)``. Each is built
by a factory from the *nominal* parameters (what the controller believes about the boat):

    uph run paper-step --controller my_controller:make_pd            # from examples/
    uph run paper-step --controller my_controller:make_pd_compiled --set rudder.t_d=1.8

The law (SI): thrust = R_1 u_d - R_0 + k_u (u_d - u), the steady resistance of eq (64) plus
a proportional surge term; rudder = (K_p e + K_d (psi_d' - r)) / (x_delta T) with
e = wrap(psi_d - psi): a PD on the boat's first-order yaw model
I_z r' = -N r + x_delta T sin(delta) (``uph.model.nomoto.yaw_design_model``, eq (39)). Gains:
where the boat is damped less than the target (N <= 2 zeta w_n I_z), K_p = I_z w_n^2 and
K_d = 2 zeta w_n I_z - N, so the error closes like s^2 + 2 zeta w_n s + w_n^2; where it is
damped more (the shipped ``paper`` boat: N = 11.9 N m s against 2 zeta w_n I_z = 0.57),
K_d = 0 and K_p = N w_n - I_z w_n^2 puts the slower root of I_z s^2 + N s + K_p at -w_n.
The rudder lag is not compensated: keep w_n modest (below 1/t_d).
"""

from __future__ import annotations

import math

import numba
import numpy as np

import uph
import uph.analysis
from uph.control import Command, CompiledController, check_controller
from uph.model.nomoto import yaw_design_model


def pd_gains(I_z: float, N: float, w_n: float, zeta: float) -> tuple[float, float]:
    """(K_p [N m/rad], K_d [N m s/rad]) by the module docstring's rule."""
    if N <= 2.0 * zeta * w_n * I_z:
        return I_z * w_n**2, 2.0 * zeta * w_n * I_z - N
    return N * w_n - I_z * w_n**2, 0.0


class PDController:
    """The law of the module docstring as a Python object."""

    rate_hz = 100.0  # ticks per second (the built-ins run at controller.rate_hz, 1 kHz)

    def __init__(self, p: uph.params.Params, w_n: float = 1.0, zeta: float = 0.8):
        self.R_1, self.R_0 = p.resistance.R_1, p.resistance.R_0
        self.k_u = 2.0 * (p.hull.m + p.added_mass.A_11)  # 1/(0.5 s) surge time constant
        yaw = yaw_design_model(p)  # what the controller believes about the boat's yaw
        self.x_delta = yaw.x_delta
        self.K_p, self.K_d = pd_gains(yaw.I_z, yaw.N, w_n, zeta)

    def initial_state(self) -> None:
        return None  # a PD law remembers nothing

    def step(self, state, measurement, reference):  # noqa: ANN001, ANN201
        u, r = measurement.nu[0], measurement.nu[5]
        thrust = self.R_1 * reference.u_d - self.R_0 + self.k_u * (reference.u_d - u)
        b = self.x_delta * max(thrust, 50.0)  # yaw moment per radian of rudder [N m]
        e = (reference.psi_d - measurement.eta[5] + math.pi) % (2.0 * math.pi) - math.pi
        rudder = (self.K_p * e + self.K_d * (reference.psi_d_dot - r)) / b
        return Command(thrust, rudder), state, {"yaw_gain_b": b}


def make_pd(p: uph.params.Params) -> PDController:
    """Factory: ``--controller my_controller:make_pd`` builds it from the nominal Params."""
    return PDController(p)


@numba.njit(cache=True)
def pd_kernel(c, state, meas, ref, cmd, new_state, diag):  # noqa: ANN001, ANN201
    """The same law as a kernel of uph.control.KERNEL_SIGNATURE (float64 arrays).

    c = [R_1, R_0, k_u, x_delta, K_p, K_d]; meas = t, eta[6], nu[6], delta;
    ref = u_d, u_d', psi_d, psi_d', psi_d'', psi_d'''; cmd = thrust, rudder; no state.
    """
    R_1, R_0, k_u, x_delta, K_p, K_d = c[0], c[1], c[2], c[3], c[4], c[5]
    u, r = meas[7], meas[12]
    thrust = R_1 * ref[0] - R_0 + k_u * (ref[0] - u)
    b = x_delta * max(thrust, 50.0)
    e = (ref[2] - meas[6] + math.pi) % (2.0 * math.pi) - math.pi
    cmd[0] = thrust
    cmd[1] = (K_p * e + K_d * (ref[3] - r)) / b
    diag[0] = b


def make_pd_compiled(p: uph.params.Params) -> CompiledController:
    """Factory of the compiled variant: it runs inside the simulator's compiled loop."""
    pd = PDController(p)
    constants = [pd.R_1, pd.R_0, pd.k_u, pd.x_delta, pd.K_p, pd.K_d]
    return CompiledController("pd-compiled", pd_kernel, constants, initial=np.zeros(0),
                              diag_names=("yaw_gain_b",), rate_hz=PDController.rate_hz)


def main(duration: float = 60.0) -> dict[str, dict]:
    """Check both variants, run them on ``paper-step`` and print their heading metrics."""
    p = uph.params.load("paper")
    out = {}
    for name, factory in (("python", make_pd), ("compiled", make_pd_compiled)):
        ctrl = factory(p)
        check_controller(ctrl, p)  # raises a ParameterError naming every problem
        ds = uph.simulate("paper-step", controller=ctrl, duration=duration)
        m = uph.analysis.metrics(ds)
        out[name] = {"ds": ds, "metrics": m}
        h = m["heading"]
        print(f"{name:>8}: max |e| {h['max_abs_error_deg']:.3g} deg, settling "
              f"{h['settling_time_s']} s, ITAE {h['itae_deg_s']:.4g} s*deg")
    return out


if __name__ == "__main__":
    main()
