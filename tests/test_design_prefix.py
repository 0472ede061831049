"""The controller does not know the boat exactly: it is built from the nominal parameters;
boat keys change the simulated boat only, design.KEY what the controller believes, and
controller.* keys (gains) the controller."""

from __future__ import annotations

import json

import numpy as np
import pytest

import uph
from uph.errors import ParameterError
from uph.params import boat_and_design, split_overrides

P = uph.params.load("paper")
T = 30.0


def _psi(**kwargs):  # noqa: ANN003
    return uph.simulate("paper-step", controller="ptsmc-2nd", duration=T, **kwargs).psi.values


def test_rudder_lag_mismatch_changes_the_heading_response():
    nominal = _psi()
    mismatch = _psi(overrides={"rudder.t_d": 1.8})
    matched = _psi(overrides={"rudder.t_d": 1.8, "design.rudder.t_d": 1.8})
    # what every override did before the design. prefix: plant and controller both at 1.8
    both = _psi(model=P.replace({"rudder.t_d": 1.8}))
    np.testing.assert_array_equal(matched, both)
    # the boat's lag alone is now a model mismatch the heading response shows
    assert np.abs(mismatch - matched).max() > 1e-3
    # with the lag cancelled in the inversion, both matched runs settle alike
    assert np.abs(matched[-1] - nominal[-1]) < 1e-3


def test_the_dataset_records_both_sets():
    ds = uph.simulate("paper-step", controller="ptsmc-2nd", duration=0.1,
                      overrides={"rudder.t_d": 1.8})
    assert json.loads(ds.attrs["params"])["rudder"]["t_d"] == 1.8
    assert json.loads(ds.attrs["design_params"])["rudder"]["t_d"] == 0.9


def test_gains_change_the_controller_with_or_without_the_prefix():
    base = uph.simulate("paper-step", controller="pptsmc-2nd", duration=10.0).psi.values
    plain = uph.simulate("paper-step", controller="pptsmc-2nd", duration=10.0,
                         overrides={"controller.c_r4": 5.0}).psi.values
    prefixed = uph.simulate("paper-step", controller="pptsmc-2nd", duration=10.0,
                            overrides={"design.controller.c_r4": 5.0}).psi.values
    np.testing.assert_array_equal(plain, prefixed)
    assert np.abs(plain - base).max() > 1e-6


def test_split_rule():
    boat, design = split_overrides({"rudder.t_d": 1.8, "design.hull.I_z": 0.3,
                                    "controller.c_r4": 2.0})
    assert boat == {"rudder.t_d": 1.8}
    assert design == {"hull.I_z": 0.3, "controller.c_r4": 2.0}
    p_boat, p_design = boat_and_design(P, {"design.hull.I_z": 0.3, "controller.c_r4": 2.0})
    assert p_boat.hull.I_z == P.hull.I_z and p_design.hull.I_z == 0.3
    assert p_boat.controller.c_r4 == p_design.controller.c_r4 == 2.0


def test_unknown_design_key_suggests_the_closest():
    with pytest.raises(ParameterError, match="did you mean 'design.rudder.t_d'"):
        split_overrides({"design.rudder.td": 1.0})
    with pytest.raises(ParameterError, match="design key"):
        P.replace({"design.rudder.t_d": 1.0})


def test_design_values_are_validated():
    with pytest.raises(ParameterError, match="rudder.t_d = -1"):
        boat_and_design(P, {"design.rudder.t_d": -1.0})
