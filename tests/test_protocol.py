"""The controller protocol: validated measurement types, limited commands, the registry,
user controllers by import path, and compiled kernels."""

from __future__ import annotations

import sys
import types

import numba
import numpy as np
import pytest

import uph
from uph.control import (
    CONTROLLERS,
    ActuatorLimits,
    Command,
    CompiledController,
    Measurement,
    Reference,
    build,
    limit_command,
    make,
    register,
)
from uph.control.protocol import as_command, compile_kernel
from uph.errors import ParameterError

P = uph.params.load("paper")
M0 = Measurement(t=0.0, eta=[0] * 6, nu=[7.7, 0, 0, 0, 0, 0], delta=0.0)
R0 = Reference(u_d=7.7, psi_d=0.5)


@numba.njit(cache=True)
def _hold_kernel(c, s, m, r, cmd, ns, d):  # noqa: ANN001
    cmd[0] = c[0]
    cmd[1] = c[1] * (r[2] - m[6])
    ns[0] = s[0] + 1.0
    d[0] = r[2] - m[6]


def test_measurement_rejects_wrong_lengths_and_non_finite():
    with pytest.raises(ParameterError, match="Measurement.eta: expected 6 values, got 3"):
        Measurement(t=0.0, eta=[0] * 3, nu=[0] * 6, delta=0.0)
    with pytest.raises(ParameterError, match="Measurement.nu"):
        Measurement(t=0.0, eta=[0] * 6, nu=[0, 0, 0, 0, 0, float("nan")], delta=0.0)
    with pytest.raises(ParameterError, match="Reference.psi_d"):
        Reference(u_d=1.0, psi_d=float("inf"))


def test_arrays_round_trip():
    m = Measurement.from_array(M0.to_array())
    assert np.array_equal(m.to_array(), M0.to_array())
    assert Reference.from_array(R0.to_array()) == R0


def test_builtin_command_is_limited_to_the_actuator_range():
    ctrl = make("pptsmc-2nd", P)
    far = Measurement(t=0.0, eta=[0] * 6, nu=[0] * 6, delta=0.0)
    cmd, _, _ = ctrl.step(ctrl.initial_state(), far, Reference(u_d=100.0, psi_d=3.0))
    assert P.thrust.min <= cmd.thrust <= P.thrust.max
    assert cmd.thrust == P.thrust.max
    assert abs(cmd.rudder) <= P.rudder.delta_max


def test_limit_command_and_as_command():
    lim = ActuatorLimits(0.0, 100.0, 0.5)
    assert limit_command(Command(-5.0, -2.0), lim) == Command(0.0, -0.5)
    assert as_command((1, 2)) == Command(1.0, 2.0)
    with pytest.raises(ParameterError, match="expected uph.control.Command"):
        as_command(3.0)
    with pytest.raises(ParameterError, match="command.rudder"):
        as_command((1.0, float("nan")))


def test_compiled_controller_steps_from_python_and_compiles_to_a_cfunc():
    ctrl = CompiledController("hold", _hold_kernel, [200.0, 2.0], [0.0], ("e",))
    state = ctrl.initial_state()
    cmd, new, diag = ctrl.step(state, M0, R0)
    assert cmd == Command(200.0, 1.0)
    assert new[0] == 1.0 and state[0] == 0.0
    assert diag == {"e": 0.5}
    f = ctrl.compiled_kernel()
    assert f is ctrl.compiled_kernel() and f is compile_kernel(_hold_kernel)


def test_build_resolves_ids_objects_factories_and_import_paths():
    assert build("tsmc-2nd", P).id == "tsmc-2nd"
    obj = CompiledController("hold", _hold_kernel, [200.0, 2.0], [0.0], ("e",))
    assert build(obj, P) is obj
    mod = types.ModuleType("uph_test_user_ctrl")
    mod.factory = lambda p: CompiledController("f", _hold_kernel, [p.thrust.max, 1.0], [0.0])
    mod.obj = obj
    mod.nothing = 3
    sys.modules[mod.__name__] = mod
    try:
        assert build("uph_test_user_ctrl:obj", P) is obj
        assert build("uph_test_user_ctrl:factory", P).constants[0] == P.thrust.max
        with pytest.raises(ParameterError, match="has no initial_state"):
            build("uph_test_user_ctrl:nothing", P)
        with pytest.raises(ParameterError, match="has no attribute 'missing'"):
            build("uph_test_user_ctrl:missing", P)
    finally:
        del sys.modules[mod.__name__]
    with pytest.raises(ParameterError, match="cannot import 'no_such_module_xyz'"):
        build("no_such_module_xyz:ctrl", P)
    with pytest.raises(ParameterError, match="did you mean 'ptsmc-2nd'"):
        build("ptsmc-2n", P)


def test_register_rejects_taken_and_malformed_ids():
    with pytest.raises(ParameterError, match="already registered"):
        register("tsmc-2nd", lambda p: None)
    with pytest.raises(ParameterError, match="without ':'"):
        register("a:b", lambda p: None)
    assert all(e.builtin for e in CONTROLLERS.values() if e.id in uph.control.BUILTIN_SPECS)
