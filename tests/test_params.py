"""Parameter sets: loading, SI conversion, provenance, validation and overrides."""

from __future__ import annotations

import dataclasses
import json
import math
import re

import pytest

import uph.params
from uph.errors import ParameterError
from uph.params import NAMED_SETS, SCHEMA, all_keys, load
from uph.params.schema import CHOICES

NUMERIC_KEYS = [f"{s}.{k}" for s, d in SCHEMA.items() for k in d]

# Keys the paper does not give, completed in the shipped set with a documented reason
# (paper-notes 2.K); their source must say "completion".
COMPLETION_KEYS = (
    "hull.x_g",
    "hull.z_g",
    "resistance.u_blend",
    "rudder.t_d",
    "rudder.delta_max",
    "rudder.x_delta",
    "thrust.min",
    "thrust.max",
    "controller.zeta_max",
    "controller.P_min",
    "controller.eps0",
    "controller.rate_hz",
    "limits.tilt_max",
    *(f"added_mass.A_{i}{i}" for i in range(1, 7)),
    *(f"damping.D_{i}{i}" for i in range(1, 7)),
    *(f"restoring.K_{i}{i}" for i in (3, 4, 5)),
)

# Values the paper prints; their source must not be a completion.
PAPER_KEYS = ("hull.m", "hull.I_x", "hull.I_y", "hull.I_z", "planing.rho", "planing.A_w",
              "planing.tau", "planing.C_f", "rudder.rate_max", "controller.c_u1",
              "controller.kappa_r", "controller.rho_0")


# --------------------------------------------------------------------------- loading


@pytest.mark.parametrize("name", NAMED_SETS)
def test_named_sets_load(name):
    p = load(name)
    assert isinstance(p, uph.params.Params)
    assert p.name == name
    assert set(p.entries) == set(all_keys())


def test_values_are_si(paper_params):
    p = paper_params
    assert p.rudder.rate_max == pytest.approx(math.radians(10.0), rel=1e-15)
    assert p.rudder.delta_max == pytest.approx(math.radians(30.0), rel=1e-15)
    assert p.planing.tau == pytest.approx(math.radians(3.0), rel=1e-15)
    assert p.planing.epsilon == pytest.approx(math.radians(4.0), rel=1e-15)
    assert p.planing.beta == pytest.approx(math.radians(10.0), rel=1e-15)
    assert p.controller.kappa_r == pytest.approx(math.radians(50.0), rel=1e-15)
    assert p.controller.rho_0 == pytest.approx(math.radians(30.0), rel=1e-15)
    assert p.controller.rho_ss == pytest.approx(math.radians(10.0), rel=1e-15)
    assert p.hull.m == 20.8
    assert p.rudder.t_d == 0.9
    # the entries keep the file's unit and value, the dataclasses hold SI
    assert p.entries["rudder.rate_max"].unit == "deg/s"
    assert p.entries["rudder.rate_max"].value == 10.0
    assert p.get("rudder.rate_max") == p.rudder.rate_max


def test_table4_corrected_readings(paper_params):
    g = paper_params.controller
    assert g.alpha_2 == pytest.approx(9 / 16)
    assert g.alpha_1 == pytest.approx(9 / 23)
    assert g.alpha_1 == pytest.approx(g.alpha_2 / (2 - g.alpha_2), rel=1e-12)  # eq (48)
    assert 0 < g.kappa_r < math.pi / 2


def test_paper_and_physical_differ_only_where_documented(paper_params, physical_params):
    a, b = paper_params.to_dict(), physical_params.to_dict()
    diff = {
        f"{s}.{k}" for s in a for k in a[s] if a[s][k] != b[s][k]
    }
    assert diff == {"planing.C_f", "disturbance.heading_coupling",
                    "hull.I_x", "hull.I_y", "hull.I_z", "planing.lcg",
                    "planing.hydrodynamics"}  # issue 10
    assert physical_params.planing.C_f == 0.004
    assert paper_params.planing.C_f == 0.8


@pytest.mark.parametrize("name", NAMED_SETS)
def test_every_entry_has_source_and_unit(name):
    p = load(name)
    for key, entry in p.entries.items():
        assert entry.source.strip(), key
        section, _, field = key.partition(".")
        if field in CHOICES.get(section, {}):
            continue
        assert entry.unit.strip(), key
        assert SCHEMA[section][field].accepts_unit(entry.unit), key


@pytest.mark.parametrize("name", NAMED_SETS)
def test_completions_are_marked(name):
    entries = load(name).entries
    for key in COMPLETION_KEYS:
        assert entries[key].source.startswith("completion"), key
    for key in PAPER_KEYS:
        if name == "physical" and key == "planing.C_f":
            continue
        assert not entries[key].source.startswith("completion"), key
    assert entries["planing.C_f"].source.startswith(
        "completion" if name == "physical" else "Table 3"
    )


def test_hull_carries_the_same_planing_object(paper_params):
    assert paper_params.hull.planing is paper_params.planing


def test_every_schema_key_maps_to_a_field(paper_params):
    for key in NUMERIC_KEYS:
        assert isinstance(paper_params.get(key), float), key


def test_parameter_error_is_value_error():
    assert issubclass(ParameterError, ValueError)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("overrides", "pattern"),
    [
        ({"hull.m": -3.0}, r"hull\.m = -3: allowed range \(0, inf\) kg"),
        ({"hull.m": 0.0}, r"hull\.m = 0: allowed range \(0, inf\)"),
        ({"controller.kappa_r": 90.0}, r"controller\.kappa_r = 90: allowed range \(0, 90\) deg"),
        ({"controller.kappa_r": 120.0}, r"controller\.kappa_r .*\(0, 90\) deg"),
        ({"controller.p_u": 0.0}, r"controller\.p_u = 0: allowed range \(0, 1\]"),
        ({"controller.p_u": 1.5}, r"controller\.p_u = 1\.5: allowed range \(0, 1\]"),
        ({"controller.gamma_u": 0.0}, r"controller\.gamma_u = 0: allowed range \(0, 1\)"),
        ({"controller.gamma_u": 1.0}, r"controller\.gamma_u = 1: allowed range \(0, 1\)"),
        ({"controller.rho_ss": 30.0},
         r"controller\.rho_ss = 30 deg: must be below controller\.rho_0"),
        ({"controller.rho_ss": 45.0}, r"controller\.rho_ss .*controller\.rho_0"),
        ({"controller.alpha_1": 0.5625}, r"controller\.alpha_1 = 0\.5625: eq \(48\) requires"),
        ({"controller.alpha_2": 0.5, "controller.alpha_1": 0.5},
         r"controller\.alpha_1 .*eq \(48\).*0\.333333"),
        ({"controller.c_u1": 0.0}, r"controller\.c_u1 = 0: allowed range \(0, inf\)"),
        ({"controller.k_r2": -1.0}, r"controller\.k_r2 = -1: allowed range \(0, inf\)"),
        ({"controller.c_r3": -2.0}, r"controller\.c_r3 = -2: allowed range \(0, inf\)"),
        ({"controller.T_cu": 0.0}, r"controller\.T_cu = 0: allowed range \(0, inf\) s"),
        ({"rudder.t_d": 0.0}, r"rudder\.t_d = 0: allowed range \(0, 60\] s"),
        ({"rudder.t_d": -0.1}, r"rudder\.t_d = -0\.1: allowed range \(0, 60\] s"),
        ({"rudder.delta_max": 90.0}, r"rudder\.delta_max = 90: allowed range \(0, 90\) deg"),
        ({"hull.I_xz": 1.0}, r"hull\.I_\*: the inertia tensor about the CG must be positive "),
        ({"hull.I_y": 1.0}, r"hull\.I_\*: principal inertias violate the triangle inequality"),
        ({"controller.gamma_rule": "maybe"}, r"controller\.gamma_rule = 'maybe': allowed values"),
        ({"thrust.min": 2000.0}, r"thrust\.min = 2000 N: must be below thrust\.max"),
        ({"planing.C_f": "abc"}, r"planing\.C_f = 'abc': expected a number"),
        ({"planing.C_f": True}, r"planing\.C_f = True: expected a number"),
        ({"rudder.foo": 1.0}, r"unknown parameter key 'rudder\.foo'"),
        ({"nosuch": 1.0}, r"unknown parameter key 'nosuch'"),
    ],
)
def test_invalid_overrides_raise(paper_params, overrides, pattern):
    with pytest.raises(ParameterError, match=pattern):
        paper_params.replace(overrides)
    with pytest.raises(ValueError):
        load("paper", overrides=overrides)


def test_theory_gamma_rule_needs_p_below_half(paper_params):
    with pytest.raises(ParameterError, match=r"controller\.gamma_u .*theory.*\(0, 1\)"):
        paper_params.replace({"controller.gamma_rule": "theory", "controller.p_u": 0.6})
    q = paper_params.replace({"controller.gamma_rule": "theory"})
    assert q.controller.gamma_u_eff == pytest.approx(0.6)
    assert q.controller.gamma_r_eff == pytest.approx(0.9)
    assert paper_params.controller.gamma_u_eff == 0.5


def test_range_edges_that_are_allowed(paper_params):
    """Closed ends of the ranges are accepted: p_u = 1, c_r4 = 0 (switches eq (62) off)."""
    assert paper_params.replace({"controller.p_u": 1.0}).controller.p_u == 1.0
    assert paper_params.replace({"controller.c_r4": 0.0}).controller.c_r4 == 0.0
    kappa = paper_params.replace({"controller.kappa_r": 89.9}).controller.kappa_r
    assert kappa == pytest.approx(math.radians(89.9))


def test_unknown_named_set():
    with pytest.raises(ParameterError, match="nonexistent"):
        load("nonexistent")


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="cannot be read"):
        load(tmp_path / "absent.toml")


def test_malformed_toml(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('base = "paper"\n[hull\nm = \n', encoding="utf-8")
    with pytest.raises(ParameterError, match=r"bad.toml: malformed TOML"):
        load(path)


def test_file_with_base_overriding_negative_mass(tmp_path):
    path = tmp_path / "heavy.toml"
    path.write_text('base = "paper"\n\n[hull]\nm = -3\n', encoding="utf-8")
    with pytest.raises(ParameterError, match=r"hull\.m = -3: allowed range \(0, inf\) kg"):
        load(path)


def test_file_with_base_overrides_values_and_keeps_units(tmp_path):
    path = tmp_path / "variant.toml"
    path.write_text(
        'base = "paper"\n\n[hull]\nm = 25.0\n\n[rudder]\n'
        'rate_max = { value = 20.0, unit = "deg/s", source = "test" }\n',
        encoding="utf-8",
    )
    p = load(path)
    assert p.hull.m == 25.0
    assert p.rudder.rate_max == pytest.approx(math.radians(20.0))
    assert p.entries["rudder.rate_max"].source == "test"
    assert p.entries["hull.m"].unit == "kg"
    assert p.entries["hull.I_x"].source == load("paper").entries["hull.I_x"].source
    assert p.name == "variant"


def test_file_with_relative_base(tmp_path):
    (tmp_path / "first.toml").write_text('base = "physical"\n[hull]\nm = 22.0\n',
                                         encoding="utf-8")
    (tmp_path / "second.toml").write_text('base = "first.toml"\n[rudder]\nt_d = 0.5\n',
                                          encoding="utf-8")
    p = load(tmp_path / "second.toml")
    assert (p.hull.m, p.rudder.t_d, p.planing.C_f) == (22.0, 0.5, 0.004)


def test_file_unknown_key_and_section(tmp_path):
    path = tmp_path / "typo.toml"
    path.write_text('base = "paper"\n[rudder]\nt_dd = 0.5\n', encoding="utf-8")
    with pytest.raises(ParameterError, match=r"unknown parameter key 'rudder\.t_dd'"):
        load(path)
    path.write_text('base = "paper"\n[ruder]\nt_d = 0.5\n', encoding="utf-8")
    with pytest.raises(ParameterError, match=r"unknown section \[ruder\]"):
        load(path)


def test_file_wrong_unit(tmp_path):
    path = tmp_path / "units.toml"
    path.write_text('base = "paper"\n[rudder]\nt_d = { value = 1.0, unit = "min" }\n',
                    encoding="utf-8")
    with pytest.raises(ParameterError, match=r"rudder\.t_d: unit 'min' not allowed \(use 's'\)"):
        load(path)


def test_file_without_base_must_be_complete(tmp_path):
    path = tmp_path / "partial.toml"
    path.write_text("[hull]\nm = 20.0\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="missing parameter"):
        load(path)


def test_file_non_toml_suffix(tmp_path):
    with pytest.raises(ParameterError, match=r"expected one of paper, physical"):
        load(str(tmp_path / "set.yaml"))


def test_error_messages_are_one_line(paper_params):
    with pytest.raises(ParameterError) as info:
        paper_params.replace({"hull.m": -1.0})
    assert "\n" not in str(info.value)
    assert re.search(r"hull\.m", str(info.value))


# --------------------------------------------------------------------------- overrides


def test_replace_gives_new_object_and_leaves_original(paper_params):
    q = paper_params.replace({"rudder.t_d": 0.5})
    assert q is not paper_params
    assert q.rudder.t_d == 0.5
    assert paper_params.rudder.t_d == 0.9
    assert paper_params.entries["rudder.t_d"].value == 0.9
    assert q.entries["rudder.t_d"].source == "override"
    assert q.entries["rudder.t_d"].unit == "s"
    assert q.hull == paper_params.hull
    assert q.hull.planing is q.planing


def test_override_is_in_the_files_unit(paper_params):
    q = paper_params.replace({"rudder.rate_max": 20})
    assert q.rudder.rate_max == pytest.approx(math.radians(20.0))
    assert load("paper", overrides={"rudder.rate_max": "20"}).rudder.rate_max == pytest.approx(
        math.radians(20.0)
    )


def test_params_are_frozen(paper_params):
    with pytest.raises(dataclasses.FrozenInstanceError):
        paper_params.rudder.t_d = 0.5  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        paper_params.hull.m = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        paper_params.name = "x"  # type: ignore[misc]
    assert paper_params.rudder.t_d == 0.9


def test_to_dict_is_flat_si_and_complete(paper_params):
    """Each section maps keys to plain SI values (no nested copy of [planing] in [hull])."""
    d = paper_params.to_dict()
    assert d["rudder"]["rate_max"] == paper_params.rudder.rate_max
    assert {f"{s}.{k}" for s in d for k in d[s]} == set(all_keys())
    for section in d.values():
        assert all(isinstance(v, (float, str)) for v in section.values())
    assert uph.params.Hull(**d["hull"]) == paper_params.hull
    assert json.loads(json.dumps(d)) == d


# ---------------------------------------------------------- plausible ranges, defaults


def test_implausible_value_runs_with_one_warning_line(paper_params, capsys):
    # 0.5236 deg: a rudder limit given in radians where the set's unit is degrees (a value
    # no other test uses: the warning comes once per key and value in a process)
    p = paper_params.replace({"rudder.delta_max": 0.5236})
    assert p.rudder.delta_max == pytest.approx(0.5236 * math.pi / 180)
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "rudder.delta_max = 0.5236 deg" in err and "plausible range [5, 45] deg" in err
    paper_params.replace({"rudder.delta_max": 0.5236})  # once per key and value
    assert capsys.readouterr().err == ""


def test_shipped_sets_are_plausible(capsys):
    for name in NAMED_SETS:
        p = load(name)
        for section, specs in SCHEMA.items():
            for key, spec in specs.items():
                assert spec.is_plausible(float(p.get(f"{section}.{key}"))), (name, key)
        assert spec.plausible is None or spec.contains(spec.plausible[0])
    assert capsys.readouterr().err == ""


def test_plausible_ranges_lie_inside_the_allowed_ones():
    for specs in SCHEMA.values():
        for spec in specs.values():
            if spec.plausible is not None:
                lo, hi = spec.plausible
                assert lo <= hi and spec.contains(lo) and spec.contains(hi)


def test_unknown_key_suggests_the_closest(paper_params, tmp_path):
    with pytest.raises(ParameterError, match="did you mean 'rudder.t_d'"):
        paper_params.replace({"rudder.t_dd": 1.0})
    f = tmp_path / "b.toml"
    f.write_text('base = "paper"\n[rudder]\ndelta_mx = 20.0\n')
    with pytest.raises(ParameterError, match="did you mean 'rudder.delta_max'"):
        load(f)


def test_a_key_with_a_default_may_be_omitted(tmp_path):
    # a complete file written before rudder.dead_time existed still loads (default 0)
    text = (uph.params.loader.resources.files("uph.params") / "data" / "paper.toml"
            ).read_text("utf-8")
    text = "\n".join(line for line in text.splitlines() if not line.startswith("dead_time"))
    f = tmp_path / "old.toml"
    f.write_text(text)
    p = load(f)
    assert p.rudder.dead_time == 0.0 and p.entries["rudder.dead_time"].source == "default"


def test_no_import_circle_between_loader_and_sets():
    import ast
    import inspect

    import uph.params.sets as sets

    tree = ast.parse(inspect.getsource(sets))
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert "uph.params.loader" not in imported
