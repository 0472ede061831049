"""`uph reproduce`: every paper scenario x controller x model, metrics, claims, figures,
report. The project's main job.

Writes (the contract in shared/design/architecture.md)::

    DIR/report.html  DIR/figures/fig05-*.png ... fig11-*.png  DIR/metrics.json
    DIR/runs/SCENARIO__CONTROLLER__MODEL.nc

and, with the ``physical`` model, the porpoising experiment of issue 10: Table 5 on real
porpoising (scenario ``porpoising``, the four paper controllers; claims
``porpoising-table5-*``), the heading disturbance it causes against the same boat that does
not porpoise (``metrics.json`` key ``physical_porpoising``), the ``speed-ramp`` run, and
``figures/fig12-porpoising-trim-heading-physical.png``, ``fig13-speed-ramp-physical.png``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import xarray as xr

from uph._version import __version__
from uph.analysis.claims import (
    ABSTRACT_COMPARATORS,
    HYBRID,
    NOT_REPRODUCED,
    NOT_RUN,
    PARTIAL,
    PORPOISING_SCENARIO,
    REPRODUCED,
    RunKey,
    abstract_claims,
    evaluate_claims,
    heading_disturbance,
)
from uph.analysis.metrics import metrics as run_metrics
from uph.analysis.runmetrics import RunMetrics
from uph.control.registry import PAPER_CONTROLLERS
from uph.errors import ParameterError, SimulationDiverged
from uph.io import write_netcdf, write_text
from uph.params import Params
from uph.progress import Progress
from uph.scenarios.registry import PAPER_SCENARIOS, SEA_SCENARIOS, get_scenario
from uph.sim.simulate import resolve_params, simulate, step_counts

BASELINES = ("pid", "sta", "tsmc-2nd-dob", "adrc")
"""Conventional controllers run on the paper scenarios for "Beyond the paper" (those of them
that are registered: :func:`available_baselines`)."""

ACTUATOR_RUN = ("rudder-step", "open-loop")
"""The actuator test of Fig. 5 (scenario, controller), run for every model."""

PHYSICAL_MODEL = "physical"
"""The model the porpoising and speed-ramp experiments run on (the paper model cannot
porpoise: its heave and pitch sit on constant springs)."""

SPEED_RAMP_RUN = ("speed-ramp", "pptsmc-2nd")
"""The speed-ramp experiment (scenario, controller): trim, sinkage, resistance against speed."""

EXPERIMENT_SCENARIOS = (PORPOISING_SCENARIO, SPEED_RAMP_RUN[0])
"""Scenarios of the physical experiments (their runs are metrics-only by default)."""

DISTURBANCE_WINDOW_S = 20.0
"""The heading disturbance of porpoising is measured after this time [s] (the start-up
transient of the sine command and the growth of the limit cycle are over)."""

EMPTY_METRICS: dict[str, Any] = {
    k: v for k, v in RunMetrics().to_dict().items() if isinstance(v, dict)}
"""The metric keys of a run that diverged, all null (metrics.json keeps one shape)."""


ASSUMPTIONS: tuple[tuple[str, str], ...] = (
    ("Body origin at the CG; Table 3 inertias read as principal inertias about the CG "
     "(read literally, M_RB is indefinite).", "e-a3-mass-matrix"),
    ("C_RB in the skew-symmetric form; the printed eq (4) has three wrong entries.",
     "e-a2-coriolis"),
    ("Restoring, linear damping and added mass added (the paper has none; without them pitch "
     "flips in 0.3 s).", "e-b7-completions"),
    ("Surge resistance is eq (64) in m/s, blended linearly to zero below 2 m/s.",
     "e-b3-resistance"),
    ("Rudder: command limit 30 deg, first-order lag t_d = 0.9 s, slew 10 deg/s; eq (16) is "
     "inverted.", "e-c3-rudder"),
    ("paper model: D_q (C_f = 0.8) acts on heading through one fitted gain kappa_c; physical "
     "model: nothing is injected, heave and pitch follow Savitsky/Faltinsen planing forces at "
     "the instantaneous state and porpoising emerges (issue 10).", "paper-vs-physical"),
    ("paper model: sway and yaw damping D_22 = 88.6 N s/m, D_66 = 11.9 N m s from the "
     "planing sway-yaw model at 15 kn (LCG read as 1.47 ft; was 31.2 and 0.358, 1 s time "
     "constants); kappa_c refitted with it.", "paper-damping"),
    ("Heading law (51) with three signs corrected; (62) with +c_r4|Lambda| as its proof "
     "needs.", "e-f6-heading-law"),
    ("alpha_1 = 9/23 and alpha_2 = 9/16 (swapped in Table 4, eq 48); kappa_r = 50 deg.",
     "e-f4-exponents"),
    ("TSMC_1st is designed by us (the paper never prints it).", "e-f10-tsmc-1st"),
    ("Surge steps at 0/20/40/60 s from rest; controllers at 1 kHz, RK4 at dt = 1 ms.",
     "scenarios"),
    ("The heading acceleration is the backward difference of the Euler heading rate.",
     "measurements"),
)
"""One line per assumption the paper forced on us, with its anchor in docs/model.md."""

_READINGS: tuple[tuple[str, float | str], ...] = (
    ("controller.prescribed_sign", "printed"), ("controller.gamma_rule", "theory"),
)

SENSITIVITY: dict[str, tuple[tuple[str, float | str | Callable[[Params], float]], ...]] = {
    "paper": (
        ("rudder.t_d", 0.5), ("rudder.t_d", 1.8),
        ("disturbance.heading_coupling", lambda p: 0.5 * p.disturbance.heading_coupling),
        ("disturbance.heading_coupling", lambda p: 1.5 * p.disturbance.heading_coupling),
        ("damping.D_66", 0.358), ("damping.D_66", 7.95), ("damping.D_66", 19.9),
        *_READINGS,
    ),
    "physical": (
        ("rudder.t_d", 0.5), ("rudder.t_d", 1.8),
        ("fin.A_f", 0.003), ("fin.A_f", 0.012),
        ("planing.lcg", 0.38), ("planing.lcg", 0.42),
        *_READINGS,
    ),
}
"""The least certain completions at the ends of their plausible ranges, and the other
readings of the paper (values in the parameter files' units; docs/model.md#sensitivity).
``paper``: D_66 at the sway-yaw model's values for 10 and 25 kn (7.95, 19.9 N m s) and the
former 1 s time-constant completion (0.358) in place of the adopted 11.93 (kappa_c not
refitted). ``physical`` runs on :data:`SENSITIVITY_SCENARIO`
(real porpoising), where its yaw damping and pitch stiffness come from the hydrodynamics
(``damping.D_66``, ``restoring.K_55`` do not act): the fin area and the CG position instead."""

SENSITIVITY_SCENARIO = {"paper": "paper-porpoising", "physical": "porpoising"}
"""The scenario of each model's Table 5 in the sensitivity study."""


def summary_line(doc: dict[str, Any], out: Path) -> str:
    """The one line ``uph reproduce`` ends with: runs, claim counts per status, the report.

    Parameters
    ----------
    doc : dict
        The ``metrics.json`` document :func:`reproduce` returns.
    out : Path
        The output directory.

    Returns
    -------
    str
        E.g. ``reproduce: 26 runs (26 ok); claims: 14 reproduced, 2 partial, 6
        not-reproduced; report results/report.html``.
    """
    runs = doc.get("runs", [])
    statuses = [str(r.get("status", "ok")) for r in runs]
    run_counts = ", ".join(f"{statuses.count(s)} {s}" for s in dict.fromkeys(sorted(statuses)))
    claims = [str(c.get("status")) for c in doc.get("claims", [])]
    order = (REPRODUCED, PARTIAL, NOT_REPRODUCED, NOT_RUN)
    claim_counts = ", ".join(f"{claims.count(s)} {s}" for s in order if s in claims)
    return (f"reproduce: {len(runs)} runs ({run_counts or 'none'}); claims: "
            f"{claim_counts or 'none'}; report {out / 'report.html'}")


def prepare_output(out: Path) -> None:
    """Create DIR, DIR/figures and DIR/runs, or raise ParameterError saying why not.

    Parameters
    ----------
    out : Path
        The output directory.
    """
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out '{out}': exists and is not a directory")
    try:
        for d in (out, out / "figures", out / "runs"):
            d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"--out '{out}': cannot create ({exc.strerror})") from None
    if not os.access(out, os.W_OK):
        raise ParameterError(f"--out '{out}': directory is not writable")


def _simulate(key: RunKey, dt: float, overrides: dict | None = None
              ) -> tuple[RunKey, xr.Dataset | None, str]:
    scenario, controller, model = key
    try:
        return key, simulate(scenario, controller=controller, model=model, dt=dt,
                             overrides=overrides), ""
    except SimulationDiverged as exc:
        return key, None, str(exc)


def run_all(keys: Iterable[RunKey], dt: float, progress: Progress | None = None,
            workers: int | None = None, overrides: dict | None = None
            ) -> dict[RunKey, tuple[xr.Dataset | None, str]]:
    """Simulate every key (threads: the compiled loop releases the GIL), in key order.

    Parameters
    ----------
    keys : iterable of (scenario, controller, model)
        The runs.
    dt : float
        RK4 step [s].
    progress : Progress, optional
        Advanced once per finished run.
    workers : int, optional
        Threads (default: every core).
    overrides : dict, optional
        Parameter overrides for every run.

    Returns
    -------
    dict
        key -> (Dataset or None if it diverged, the divergence message or "").
    """
    keys = list(keys)
    out: dict[RunKey, tuple[xr.Dataset | None, str]] = {}
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        for key, ds, err in pool.map(lambda k: _simulate(k, dt, overrides), keys):
            out[key] = (ds, err)
            if progress:
                progress.advance(label="/".join(key))
    return out


def _table5_ratios(results: dict[RunKey, tuple[xr.Dataset | None, str]], model: str,
                   scenario: str = "paper-porpoising") -> tuple[float | None, float | None]:
    pt = results.get((scenario, "ptsmc-2nd", model), (None, ""))[0]
    pp = results.get((scenario, "pptsmc-2nd", model), (None, ""))[0]
    if pt is None or pp is None:
        return None, None
    a, b = run_metrics(pt)["heading"], run_metrics(pp)["heading"]
    return (round(b["itae_deg_s"] / a["itae_deg_s"], 4),
            round(b["max_abs_error_deg"] / a["max_abs_error_deg"], 4))


def sensitivity(models: tuple[str, ...], dt: float, progress: Progress | None = None
                ) -> list[dict[str, Any]]:
    """How the two Table 5 ratios move when each uncertain completion is varied.

    Parameters
    ----------
    models : tuple of str
        Model ids (their rows of :data:`SENSITIVITY`).
    dt : float
        RK4 step [s].
    progress : Progress, optional
        Advanced once per row.

    Returns
    -------
    list of dict
        Rows ``{"model", "scenario", "parameter", "value", "nominal", "itae_ratio",
        "max_error_ratio"}``.
    """
    rows: list[dict[str, Any]] = []
    for model in models:
        scenario = SENSITIVITY_SCENARIO.get(model, "paper-porpoising")
        p = get_scenario(scenario).params(resolve_params(model))
        for key, value_or_rule in SENSITIVITY.get(model, ()):
            value = value_or_rule(p) if callable(value_or_rule) else value_or_rule
            keys = [(scenario, c, model) for c in ("ptsmc-2nd", "pptsmc-2nd")]
            res = run_all(keys, dt, None, overrides={key: value})
            itae, emax = _table5_ratios(res, model, scenario)
            rows.append({"model": model, "scenario": scenario, "parameter": key,
                         "value": _with_unit(p, key, value),
                         "nominal": _with_unit(p, key, p.entries[key].value),
                         "itae_ratio": itae, "max_error_ratio": emax})
            if progress:
                progress.advance(label=f"sensitivity {model} {key}={value}")
    return rows


def _with_unit(p: Params, key: str, value: float | str) -> str:
    unit = p.entries[key].unit
    text = f"{value:.4g}" if isinstance(value, float) else str(value)
    return f"{text} {unit}" if unit not in ("", "1") else text


def _docs_href(out: Path) -> str:
    """Relative link from the report to docs/model.md when run from a source checkout."""
    docs = Path.cwd() / "docs" / "model.md"
    if docs.exists():
        return os.path.relpath(docs, out.resolve())
    return "docs/model.md"


def _porpoising_boats(stable_lcg: float) -> dict[str, Params]:
    """The boats of the physical experiments: porpoising, stable and speed-ramp."""
    porp = get_scenario(PORPOISING_SCENARIO).params(resolve_params(PHYSICAL_MODEL))
    return {"porpoising": porp, "stable": porp.replace({"planing.lcg": stable_lcg}),
            "speed-ramp": get_scenario(SPEED_RAMP_RUN[0]).params(
                resolve_params(PHYSICAL_MODEL))}


def porpoising_summary(runs: dict[RunKey, xr.Dataset], stable: dict[str, xr.Dataset],
                       stable_lcg: float) -> dict[str, Any]:
    """How large a heading disturbance real porpoising produces (issue 10, item 6).

    Parameters
    ----------
    runs : dict
        The reproduction's runs; those of ``(porpoising, c, physical)`` are used.
    stable : dict
        Controller id -> the same run on the boat with ``planing.lcg`` = ``stable_lcg``.
    stable_lcg : float
        The LCG [m] of the boat that does not porpoise (the physical set's own).

    Returns
    -------
    dict
        ``scenario``, ``model``, ``window_s`` (measurement window), ``lcg_m`` and
        ``margin_per_s`` / ``frequency_hz`` at 10 kn for ``porpoising`` and ``stable``, and
        ``rows``: per controller the :func:`~uph.analysis.claims.heading_disturbance` of
        both boats (None where a run diverged).
    """
    from uph.model import porpoising_margin

    boats = _porpoising_boats(stable_lcg)
    u0 = get_scenario(PORPOISING_SCENARIO).u0
    info: dict[str, Any] = {"scenario": PORPOISING_SCENARIO, "model": PHYSICAL_MODEL,
                            "window_s": [DISTURBANCE_WINDOW_S, None], "lcg_m": {},
                            "margin_per_s": {}, "frequency_hz": {}}
    for name in ("porpoising", "stable"):
        growth, freq = porpoising_margin(boats[name], u0)
        info["lcg_m"][name] = boats[name].planing.lcg
        info["margin_per_s"][name] = float(f"{growth:.4g}")
        info["frequency_hz"][name] = float(f"{freq:.4g}")
    rows = []
    for c in PAPER_CONTROLLERS:
        ds_p = runs.get((PORPOISING_SCENARIO, c, PHYSICAL_MODEL))
        ds_s = stable.get(c)
        rows.append({"controller": c,
                     "porpoising": None if ds_p is None
                     else heading_disturbance(ds_p, DISTURBANCE_WINDOW_S),
                     "stable": None if ds_s is None
                     else heading_disturbance(ds_s, DISTURBANCE_WINDOW_S)})
    info["rows"] = rows
    return info


def physical_experiment(stable: dict[str, xr.Dataset], stable_lcg: float) -> Any:
    """The :class:`~uph.report.figures.PhysicalExperiment` Figures 12 and 13 draw.

    Parameters
    ----------
    stable : dict
        Controller id -> porpoising-scenario run of the boat that does not porpoise.
    stable_lcg : float
        Its LCG [m].

    Returns
    -------
    PhysicalExperiment
        Reference attitudes of the three boats, the stable runs, the equilibrium curves of
        the speed-ramp and porpoising boats from 5 to 25 kn and the two LCGs.
    """
    import numpy as np

    from uph.model import equilibrium_curve, plant_constants
    from uph.report.figures import PhysicalExperiment
    from uph.units import KNOT

    boats = _porpoising_boats(stable_lcg)
    attitude = {}
    for name, p in boats.items():
        pc = plant_constants(p)  # the plant measures pitch and heave from this attitude
        attitude[name] = (pc.tau_ref, pc.z_ref)
    speeds = np.linspace(5.0, 25.0, 81) * KNOT
    return PhysicalExperiment(attitude=attitude, stable=stable,
                              curve=equilibrium_curve(boats["speed-ramp"], speeds),
                              lcg=(boats["porpoising"].planing.lcg, stable_lcg),
                              curve_porpoising=equilibrium_curve(boats["porpoising"], speeds))


def available_baselines(ids: Sequence[str] = BASELINES) -> tuple[str, ...]:
    """The ids of ``ids`` that are registered controllers (``uph.control.CONTROLLERS``).

    Parameters
    ----------
    ids : sequence of str
        Candidate ids (default :data:`BASELINES`).

    Returns
    -------
    tuple of str
        Those registered, in the order given.
    """
    from uph.control import CONTROLLERS

    return tuple(i for i in ids if i in CONTROLLERS)


SEA_MODEL = "physical"
"""The model of the sea scenarios in the report (waves act through its planing forces)."""


def sea_run_keys(models: Sequence[str], baselines: Sequence[str]) -> list[RunKey]:
    """The runs of "Beyond the paper: the sea": every sea scenario with every paper
    controller and baseline, on :data:`SEA_MODEL` if it is among ``models``.

    Parameters
    ----------
    models : sequence of str
        The reproduction's models.
    baselines : sequence of str
        The baseline controllers that run.
    """
    if SEA_MODEL not in models:
        return []
    return [(s, c, SEA_MODEL) for s in SEA_SCENARIOS for c in (*PAPER_CONTROLLERS, *baselines)]


def sea_summary(keys: Sequence[RunKey], results: dict[RunKey, tuple[xr.Dataset | None, str]]
                ) -> dict[str, Any]:
    """``beyond_the_paper.sea`` of metrics.json: per sea run what the environment did.

    Parameters
    ----------
    keys : sequence of (scenario, controller, model)
        The sea runs (:func:`sea_run_keys`).
    results : dict
        :func:`run_all`'s results.

    Returns
    -------
    dict
        ``model``, ``scenarios`` and ``runs``: scenario, controller, status, the
        ``environment`` attribute, ``planing_regime``, RMS heading error [deg] and the Hs
        the plant kept [m] (``None`` without waves).
    """
    import numpy as np

    rows = []
    for key in keys:
        ds, err = results.get(key, (None, "not run"))
        row: dict[str, Any] = {"scenario": key[0], "controller": key[1], "model": key[2]}
        if ds is None:
            rows.append({**row, "status": "diverged", "error": err})
            continue
        e = np.asarray(ds["heading_error"].values)
        rows.append({**row, "status": "ok", "environment": ds.attrs.get("environment", "calm"),
                     "planing_regime": ds.attrs.get("planing_regime", "n/a"),
                     "heading_rms_deg": float(np.degrees(np.sqrt(np.mean(e * e)))),
                     "wave_Hs_kept_m": ds.attrs.get("wave_Hs_kept_m")})
    return {"model": SEA_MODEL, "scenarios": list(SEA_SCENARIOS), "runs": rows}


def reproduce(out: Path, models: tuple[str, ...] = ("paper", "physical"), dt: float = 1e-3,
              progress: bool | None = None, workers: int | None = None,
              baselines: Sequence[str] | None = None,
              write_baseline_runs: bool = False,
              write_experiment_runs: bool = False) -> dict[str, Any]:
    """Run everything, write the contract's files into ``out``, return metrics.json's dict.

    Parameters
    ----------
    out : Path
        Output directory (created if needed).
    models : tuple of str
        Model ids.
    dt : float
        RK4 step [s].
    progress : bool or None
        Progress bar on stderr: None or True on a terminal only, False never.
    workers : int, optional
        Threads for the runs (default: every core).
    baselines : sequence of str, optional
        Controllers run on the three paper scenarios for the section "Beyond the paper"
        (default: the registered ones of :data:`BASELINES`).
    write_baseline_runs : bool
        Also write the baselines' runs to ``runs/`` (off by default: the paper's 26 runs
        keep the output within 40 MB; ``uph compare`` draws any baseline run).
    write_experiment_runs : bool
        Also write the runs of the physical porpoising and speed-ramp experiments to
        ``runs/`` (off by default, for the same budget: they add about 6 MB; Figures 12 and
        13 draw them, ``uph run porpoising --model physical`` remakes any of them).

    Returns
    -------
    dict
        The ``metrics.json`` document: ``uph_version``, ``runs`` (the paper's runs, then the
        baselines'), ``claims`` (the paper's, then the abstract's), ``sensitivity`` and
        ``beyond_the_paper`` (``baselines`` run, ``comparators`` of the abstract's claim).
    """
    from uph.report import build_report, make_figures
    from uph.report.figures import make_physical_figures

    step_counts(300.0, dt, 1000.0, 100.0)  # a bad dt is refused before anything is written
    base = available_baselines() if baselines is None else tuple(baselines)
    prepare_output(out)
    keys = [(s, c, m) for m in models for s in PAPER_SCENARIOS for c in PAPER_CONTROLLERS]
    keys += [(ACTUATOR_RUN[0], ACTUATOR_RUN[1], m) for m in models]
    physical = PHYSICAL_MODEL in models
    porp_keys = [(PORPOISING_SCENARIO, c, PHYSICAL_MODEL) for c in PAPER_CONTROLLERS]
    if physical:
        keys += [*porp_keys, (*SPEED_RAMP_RUN, PHYSICAL_MODEL)]
    keys += [k for k in ((s, b, m) for m in models for s in PAPER_SCENARIOS for b in base)
             if k not in keys]
    sea_keys = sea_run_keys(models, base)
    keys += [k for k in sea_keys if k not in keys]
    n_sens = sum(len(SENSITIVITY.get(m, ())) for m in models)
    n_stable = len(porp_keys) if physical else 0
    bar = Progress(len(keys) + n_stable + n_sens + 1, enabled=progress, unit="runs")
    simulate("paper-step", controller="pptsmc-2nd", duration=0.01)  # compile once, up front
    results = run_all(keys, dt, bar, workers)
    stable_lcg = resolve_params(PHYSICAL_MODEL).planing.lcg
    stable = (run_all(porp_keys, dt, bar, workers, overrides={"planing.lcg": stable_lcg})
              if physical else {})

    runs: dict[RunKey, xr.Dataset] = {}
    written: set[str] = set()
    per_run: dict[RunKey, dict | None] = {}
    doc_runs: list[dict[str, Any]] = []
    for key, (ds, err) in results.items():
        scenario, controller, model = key
        if ds is None:
            per_run[key] = None
            doc_runs.append({"scenario": scenario, "controller": controller, "model": model,
                             "dt_s": dt, "duration_s": None, **EMPTY_METRICS,
                             "status": "diverged", "error": err})
            continue
        runs[key] = ds
        if controller in base and controller not in PAPER_CONTROLLERS and (
                not write_baseline_runs):
            pass  # metrics only (see write_baseline_runs)
        elif scenario in EXPERIMENT_SCENARIOS and not write_experiment_runs:
            pass  # metrics only (see write_experiment_runs)
        elif scenario in SEA_SCENARIOS:
            pass  # metrics only (uph run draws any sea run)
        else:
            path = out / "runs" / f"{scenario}__{controller}__{model}.nc"
            write_netcdf(ds, path, single_precision=True)
            written.add(path.name)
        m = run_metrics(ds)
        m["status"] = "ok"
        per_run[key] = m
        doc_runs.append(m)
    claims = evaluate_claims(per_run, runs, models)
    claims += abstract_claims(per_run, models, ABSTRACT_COMPARATORS)
    sens = sensitivity(models, dt, bar)
    doc: dict[str, Any] = {"uph_version": __version__, "runs": doc_runs, "claims": claims,
                           "sensitivity": sens,
                           "beyond_the_paper": {"hybrid": HYBRID, "baselines": list(base),
                                                "comparators": list(ABSTRACT_COMPARATORS),
                                                "runs_written": bool(write_baseline_runs),
                                                "sea": sea_summary(sea_keys, results)}}
    figures: list[Path] = []
    for model in models:
        figures += make_figures(runs, out / "figures", model)
    if physical:
        stable_runs = {k[1]: ds for k, (ds, _) in stable.items() if ds is not None}
        doc["physical_porpoising"] = {**porpoising_summary(runs, stable_runs, stable_lcg),
                                      "runs_written": bool(write_experiment_runs)}
        figures += make_physical_figures(runs, out / "figures",
                                         physical_experiment(stable_runs, stable_lcg))
    # Files of an earlier invocation that this one did not write would disagree with
    # metrics.json (another --model, or a run that now diverges): remove them.
    for stale in (out / "runs").glob("*.nc"):
        if stale.name not in written:
            stale.unlink()
    for stale in (out / "figures").glob("fig*.png"):
        if stale not in figures:
            stale.unlink()
    build_report(runs, doc, figures, sens, list(ASSUMPTIONS), out / "report.html",
                 docs_href=_docs_href(out))
    write_text(out / "metrics.json", json.dumps(doc, indent=2) + "\n")
    bar.advance(label="report")
    bar.close()
    return doc
