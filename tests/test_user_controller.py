"""A user's controller, defined here, run everywhere a built-in id runs: the API (as a Python
object and as a CompiledController), `uph run --controller test_user_controller:attr`, and a
check of it first (uph.control.check_controller); every bad input of the issue."""

from __future__ import annotations

import math
from pathlib import Path

import numba
import numpy as np
import pytest

import uph
import uph.analysis
from uph import cli
from uph.control import Command, CompiledController, check_controller, make
from uph.errors import ControllerError, ParameterError

P = uph.params.load("paper")
KP, KD, THRUST = 1.5, 1.2, 300.0


class PD:
    """A PD heading law in Python: rudder = KP e - KD r, constant thrust."""

    def __init__(self, rate_hz: float | None = None):
        if rate_hz is not None:
            self.rate_hz = rate_hz

    def initial_state(self) -> int:
        return 0

    def step(self, state, measurement, reference):  # noqa: ANN001
        e = reference.psi_d - measurement.eta[5]
        rudder = KP * e - KD * measurement.nu[5]
        return Command(THRUST, rudder), state + 1, {"e_pd": e, "ticks": float(state)}


@numba.njit(cache=True)
def pd_kernel(c, s, m, r, cmd, ns, d):  # noqa: ANN001
    e = r[2] - m[6]
    cmd[0] = c[2]
    cmd[1] = c[0] * e - c[1] * m[12]
    ns[0] = s[0] + 1.0
    d[0] = e
    d[1] = s[0]


def compiled_pd(p):  # noqa: ANN001, ARG001 - a factory taking the nominal Params
    return CompiledController("pd-compiled", pd_kernel, [KP, KD, THRUST], [0.0],
                              ("e_pd", "ticks"))


pd = PD()


class Raises(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        if measurement.t >= 0.5:
            raise RuntimeError("sensor timeout")
        return super().step(state, measurement, reference)


raises_late = Raises()


class WrongShape(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        return Command(THRUST, 0.0)


wrong_shape = WrongShape()


class Greedy(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        return (1e9, 10.0), state, {}


class Clash(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        cmd, s, _ = super().step(state, measurement, reference)
        return cmd, s, {"u": 1.0, "rho": 0.2, "2x": 3.0}


class NonFiniteLater(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        cmd, s, d = super().step(state, measurement, reference)
        return (cmd.thrust, math.nan if measurement.t > 0.2 else cmd.rudder), s, d


class NonFinite(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        return (math.inf, 0.0), state, {}


class Mutates(PD):
    def initial_state(self) -> np.ndarray:
        return np.zeros(1)

    def step(self, state, measurement, reference):  # noqa: ANN001
        state[0] += 1.0
        return Command(THRUST, 0.0), state, {}


class Random(PD):
    def step(self, state, measurement, reference):  # noqa: ANN001
        return Command(THRUST, float(np.random.default_rng().normal())), state, {}


not_a_controller = 42


# ------------------------------------------------------------------------------- API


def test_python_and_compiled_forms_of_one_law_give_the_same_run():
    # the same law through the two paths (Python ticks and the compiled kernel) gives the
    # same trajectory, bit for bit: both see the same measurement, reference and limits
    a = uph.simulate("paper-step", controller=PD(), duration=10.0)
    b = uph.simulate("paper-step", controller=compiled_pd, duration=10.0)
    assert a.attrs["controller_kind"] == "python" and b.attrs["controller_kind"] == "compiled"
    np.testing.assert_array_equal(a.psi.values, b.psi.values)
    np.testing.assert_array_equal(a.e_pd.values, b.e_pd.values)
    np.testing.assert_array_equal(a.ticks.values, b.ticks.values)
    assert a.ticks.values[-1] == 10_000  # one tick per 1 ms step, the state carried through
    # and the metrics work on the Dataset of a non-built-in controller
    m = uph.analysis.metrics(a)
    assert m["heading"]["max_abs_error_deg"] > 0


def test_a_builtin_object_runs_like_its_id():
    a = uph.simulate("paper-step", controller="ptsmc-2nd", duration=5.0)
    b = uph.simulate("paper-step", controller=make("ptsmc-2nd", P), duration=5.0)
    np.testing.assert_array_equal(a.psi.values, b.psi.values)
    assert b.attrs["controller_kind"] == "builtin"


def test_rate_hz_sets_the_tick_rate():
    ds = uph.simulate("paper-step", controller=PD(rate_hz=50.0), duration=2.0,
                      log_rate_hz=1000.0)
    assert ds.attrs["control_rate_hz"] == pytest.approx(50.0)
    assert ds.ticks.values[-1] == 100  # ticks at 0, 20 ms, ..., 2 s
    ticks = ds.ticks.values  # diagnostics (and commands) are held between the ticks
    assert np.all(ticks[:20] == 0.0) and np.all(ticks[20:40] == 1.0) and ticks[40] == 2.0


def test_commands_are_limited_to_the_actuator_range():
    ds = uph.simulate("paper-step", controller=Greedy(), duration=1.0)
    assert ds.thrust.max() == P.thrust.max
    assert ds.delta_cmd.max() == pytest.approx(P.rudder.delta_max)
    assert ds.thrust_cmd.max() == 1e9  # the raw command is kept beside the applied one


def test_diagnostic_names_that_clash_are_prefixed():
    ds = uph.simulate("paper-step", controller=Clash(), duration=1.0)
    assert "diag_u" in ds and "diag_2x" in ds and "rho" in ds
    np.testing.assert_array_equal(ds.diag_u.values, 1.0)
    assert np.all(ds.u.values != 1.0)  # the boat's surge speed is untouched
    s = uph.sim.simulate_summary("paper-step", controller=Clash(), duration=1.0)
    e = np.abs(ds.heading_error.values).max()
    assert s["acc"]["max_abs_over_rho"] == pytest.approx(e / 0.2, rel=1e-6)


def test_a_controller_raising_mid_run_names_the_time():
    with pytest.raises(ControllerError, match=r"at t = 0\.500 s: raised RuntimeError: sensor"
                       ) as info:
        uph.simulate("paper-step", controller=raises_late, duration=2.0)
    assert info.value.time == pytest.approx(0.5)
    with pytest.raises(ControllerError, match=r"at t = 0\.201 s: returned a non-finite"):
        uph.simulate("paper-step", controller=NonFiniteLater(), duration=1.0)


@pytest.mark.parametrize("controller, needle", [
    ("test_user_controller:nope", "module 'test_user_controller' has no attribute 'nope'"),
    ("no_such_module_x:pd", "cannot import 'no_such_module_x'"),
    ("test_user_controller:not_a_controller", "int has no initial_state()"),
    ("test_user_controller:wrong_shape", "step returned"),
    ("ptsmc-2n", "did you mean 'ptsmc-2nd'"),
])
def test_bad_controllers_are_parameter_errors(controller, needle):
    with pytest.raises(ParameterError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        uph.simulate("paper-step", controller=controller, duration=0.1)


def test_a_bad_rate_is_named():
    with pytest.raises(ParameterError, match="rate_hz = -5.0: expected a positive number"):
        uph.simulate("paper-step", controller=PD(rate_hz=-5.0), duration=0.1)


# ---------------------------------------------------------------------- check_controller


@pytest.mark.parametrize("controller", [*uph.control.CONTROLLERS, "test_user_controller:pd",
                                        compiled_pd])
def test_check_is_silent_for_good_controllers(controller):
    assert check_controller(controller, P) == []


@pytest.mark.parametrize("obj, needle", [
    (WrongShape(), "expected (command, new_state, diagnostics)"),
    (Mutates(), "modified the state it was given in place"),
    (Random(), "not deterministic"),
    (NonFinite(), "command (inf, 0.0) is not finite"),
    (PD(rate_hz=0.0), "rate_hz = 0.0 is not a positive number"),
])
def test_check_names_each_problem(obj, needle):
    problems = check_controller(obj, P, raise_error=False)
    assert any(needle in p for p in problems), problems
    with pytest.raises(ParameterError, match="controller '"):
        check_controller(obj, P)


def test_check_reports_bad_diagnostics_and_commands():
    class Bad(PD):
        def step(self, state, measurement, reference):  # noqa: ANN001
            return "full ahead", state, {"x": "y"}

    problems = check_controller(Bad(), P, raise_error=False)
    assert len(problems) == 2
    assert "is not a uph.control.Command" in problems[0]
    assert "diagnostics['x'] = 'y' is not a float" in problems[1]


# ------------------------------------------------------------------------------- CLI


def test_cli_runs_a_user_controller(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "run.nc"
    rc = cli.main(["run", "paper-step", "--controller", "test_user_controller:compiled_pd",
                   "--out", str(out)])
    assert rc == 0, capsys.readouterr().err
    assert "paper-step / test_user_controller:compiled_pd / paper" in capsys.readouterr().out
    assert out.is_file()


@pytest.mark.parametrize("controller, needle", [
    ("test_user_controller:nope", "has no attribute 'nope'"),
    ("no_such_module_x:pd", "cannot import 'no_such_module_x'"),
    ("test_user_controller:not_a_controller", "has no initial_state()"),
    ("test_user_controller:wrong_shape", "step returned"),
])
def test_cli_bad_controller_exits_2_and_writes_nothing(controller, needle, tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "run.nc"
    rc = cli.main(["run", "paper-step", "--controller", controller, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and needle in err and controller in err, err
    assert not out.exists()


def test_cli_controller_raising_mid_run_exits_1(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]):
    out = tmp_path / "run.nc"
    rc = cli.main(["run", "paper-step", "--controller", "test_user_controller:raises_late",
                   "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1, err
    assert "t = 0.500 s" in err and "RuntimeError: sensor timeout" in err
    assert not out.exists()
