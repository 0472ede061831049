"""The paper's claims, each measured from the runs and given a status by a stated rule.

Nothing here is hard-coded to pass: ``measured`` comes from the metrics of the runs, and
``status`` from comparing it with the paper's value under the tolerance in ``note``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from uph.analysis.metrics import settling_time
from uph.units import DEG

RunKey = tuple[str, str, str]
"""(scenario, controller, model)."""

REPRODUCED, PARTIAL, NOT_REPRODUCED, NOT_RUN = "reproduced", "partial", "not-reproduced", "not-run"


DEPENDS_ON: dict[str, str] = {
    "table5-itae-ratio": "how the pitching moment reaches heading (paper: one fitted gain "
    "kappa_c on D_q(u); physical: 6-DOF coupling only) and the corrected sign of (62); in the "
    "sliding phase (47) the error ignores c_r4, so u_rpr can only speed up reaching",
    "table5-max-error-ratio": "as table5-itae-ratio",
    "fig11d-within-5deg": "as table5-itae-ratio; PTSMC_2nd's 7.02 deg is the fitted number",
    "fig11b-tsmc2nd-unstable": "the injected disturbance's size (kappa_c): in paper TSMC_2nd's "
    "max error grows with it (25, 36, 64 deg at 1.5, 2, 3 times the fitted kappa_c)",
    "fig7-tsmc1st-oscillates": "our TSMC_1st design (E-F10: the paper never prints it), "
    "t_d = 0.9 s and the hull's yaw damping (paper: D_66 = 11.93 N m s damps it out, with "
    "the former 0.358 it oscillates)",
    "fig6-surge-ptsmc-faster": "Table 4 surge gains in SI units (E-E4)",
    "fig8-surge-ptsmc-faster": "the step times 0/20/40/60 s (E-G4)",
    "fig9-heading-4x-faster": "the settling criterion (not given); the predefined term only "
    "speeds up reaching sigma = 0, the sliding phase is the same for both laws (notes 2.H)",
    "fig5-rudder-4.5s": "the actuator structure and t_d, which were chosen from this claim",
    "predefined-time-heading": "gamma_r (Table 4's 0.5 bounds the term alone by 72 s, E-D5) "
    "and the yaw damping the laws do not model (paper: 0.49 s with D_66 = 0.358)",
    "predefined-time-surge": "the surge drag left in d_u exceeds c_u3, so sigma_u cannot reach "
    "0 (E-D7, E-E1)",
    "fig10-surge-unchanged": "where D_q acts: it never enters the surge channel in either model",
    "porpoising-table5-itae-ratio": "real porpoising (the porpoising scenario, physical model: "
    "LCG 0.40 m, 10 kn) moves the heading by about a degree through the modulated thrust "
    "vector and hull side force, not by the injected D_q of Sec. 4.3; the same sliding-phase "
    "argument as table5-itae-ratio",
    "porpoising-table5-max-error-ratio": "as porpoising-table5-itae-ratio",
    "abstract-superior": "each baseline's tuning rule from the nominal model (docs/model.md, "
    "baselines; none is tuned to win or lose), the disturbance's size (kappa_c) and the "
    "rudder effort each law spends (shown in the note; no iso-effort retuning)",
}
"""For each claim, the reading of the paper its outcome depends on (shown in the report)."""


def _claim(cid: str, paper: float | None, measured: float | None, model: str, status: str,
           note: str) -> dict[str, Any]:
    return {"id": cid, "paper": paper,
            "measured": None if measured is None or not math.isfinite(measured)
            else float(f"{measured:.6g}"),
            "model": model, "status": status, "note": note,
            "depends_on": DEPENDS_ON.get(cid, DEPENDS_ON["abstract-superior"]
                                         if cid.startswith(ABSTRACT_PREFIX) else "")}


ABSTRACT_PREFIX = "abstract-superior-to-"
"""Id prefix of the abstract's claim, one per conventional controller it is checked against."""

CLEARLY_BETTER = 0.95
"""A ratio at or below this shows the paper's direction (P&PTSMC_2nd better by >= 5 %)."""


RATIO_TOLERANCE = 0.2
"""A Table 5 ratio is reproduced within +-20 % of the paper's value."""


def _ratio_status(measured: float, paper: float, rel: float = RATIO_TOLERANCE) -> str:
    if abs(measured - paper) <= rel * paper:
        return REPRODUCED
    return PARTIAL if measured <= CLEARLY_BETTER else NOT_REPRODUCED


def reach_time(ds: xr.Dataset, var: str, fraction: float = 0.01) -> float | None:
    """Time after which |var| stays within ``fraction`` of its initial magnitude (an event
    tolerance, not exact zero: E-D8); None if it is outside at the end.

    Parameters
    ----------
    ds : xarray.Dataset
        A run.
    var : str
        Variable name (e.g. ``sigma_r``).
    fraction : float
        Band as a fraction of ``|var|`` at t = 0.

    Returns
    -------
    float or None
        Time [s].
    """
    y = np.abs(ds[var].values)
    if y[0] == 0.0:
        return 0.0
    return settling_time(ds.time.values, y, fraction * y[0])


def rise_time(ds: xr.Dataset, var: str, target: float, fraction: float = 0.98) -> float | None:
    """First time ``var`` reaches ``fraction`` of ``target`` (linear interpolation).

    Parameters
    ----------
    ds : xarray.Dataset
        A run.
    var : str
        Variable name (e.g. ``delta``).
    target : float
        Final value, in the variable's unit.
    fraction : float
        Fraction of ``target`` to reach.

    Returns
    -------
    float or None
        Time [s]; None if never reached.
    """
    t, y = ds.time.values, ds[var].values
    idx = np.nonzero(y >= fraction * target)[0]
    if not idx.size:
        return None
    i = int(idx[0])
    if i == 0:
        return float(t[0])
    y0, y1 = y[i - 1], y[i]
    return float(t[i - 1] + (fraction * target - y0) / (y1 - y0) * (t[i] - t[i - 1]))


SINE_BAND_DEG = 0.1
"""Band for the sine-tracking convergence of Fig. 9 (the notes' 0.1 deg)."""


def convergence_time(ds: xr.Dataset, band_deg: float, t_end: float) -> float | None:
    """Settling of the heading error into +-band_deg within [0, t_end) (python-control rule).

    Parameters
    ----------
    ds : xarray.Dataset
        A run with ``heading_error`` [rad].
    band_deg : float
        Half-width of the band [deg].
    t_end : float
        End of the window [s], exclusive.

    Returns
    -------
    float or None
        Settling time [s], rounded to 0.1 ms; None if not settled.
    """
    t, e = ds.time.values, ds.heading_error.values
    st = settling_time(t, e, band_deg * DEG, t0=0.0, t1=t_end)
    return None if st is None else round(st, 4)


def tail_max_abs_deg(ds: xr.Dataset, var: str, seconds: float) -> float:
    """max |var| [deg] over the last ``seconds`` of the run.

    Parameters
    ----------
    ds : xarray.Dataset
        A run.
    var : str
        An angle variable [rad].
    seconds : float
        Length of the tail [s].

    Returns
    -------
    float
        [deg].
    """
    t = ds.time.values
    return float(np.abs(ds[var].values[t >= t[-1] - seconds]).max() / DEG)


def evaluate_claims(metrics: Mapping[RunKey, dict | None], runs: Mapping[RunKey, xr.Dataset],
                    models: tuple[str, ...]) -> list[dict[str, Any]]:
    """Every claim, for every model, computed from per-run metrics and Datasets.

    Parameters
    ----------
    metrics : mapping
        (scenario, controller, model) -> metrics dict (None if the run diverged).
    runs : mapping
        (scenario, controller, model) -> Dataset (absent if the run diverged).
    models : tuple of str
        Model ids to evaluate.

    Returns
    -------
    list of dict
        One claim per id and model: ``id``, ``paper``, ``measured``, ``model``, ``status``,
        ``note``, ``depends_on``.
    """
    out: list[dict[str, Any]] = []
    for model in models:
        out.extend(_claims_for(model, metrics, runs))
    return out


def _get(metrics: Mapping[RunKey, dict | None], *key: str) -> dict | None:
    return metrics.get((key[0], key[1], key[2]))


def _claims_for(model: str, metrics: Mapping[RunKey, dict | None],
                runs: Mapping[RunKey, xr.Dataset]) -> list[dict[str, Any]]:
    c: list[dict[str, Any]] = []
    pt = _get(metrics, "paper-porpoising", "ptsmc-2nd", model)
    pp = _get(metrics, "paper-porpoising", "pptsmc-2nd", model)
    t2 = _get(metrics, "paper-porpoising", "tsmc-2nd", model)

    # Table 5
    if pt and pp:
        r = pp["heading"]["itae_deg_s"] / pt["heading"]["itae_deg_s"]
        c.append(_claim("table5-itae-ratio", 0.78, r, model, _ratio_status(r, 0.78),
                        "ITAE(P&PTSMC_2nd)/ITAE(PTSMC_2nd), paper-porpoising; reproduced within "
                        "+-20 %, partial if at most 0.95 (the paper's direction)"))
        r = pp["heading"]["max_abs_error_deg"] / pt["heading"]["max_abs_error_deg"]
        c.append(_claim("table5-max-error-ratio", 0.37, r, model, _ratio_status(r, 0.37),
                        "max|e| ratio P&PTSMC_2nd/PTSMC_2nd, paper-porpoising; reproduced within "
                        "+-20 %, partial if at most 0.95 (the paper's direction)"))
        e_pp, e_pt = pp["heading"]["max_abs_error_deg"], pt["heading"]["max_abs_error_deg"]
        both = (e_pp <= 5.0, e_pt > 5.0)
        c.append(_claim("fig11d-within-5deg", 5.0, e_pp, model,
                        REPRODUCED if all(both) else NOT_REPRODUCED,
                        f"P&PTSMC_2nd max|e| {e_pp:.3g} deg must be <= 5 and PTSMC_2nd's "
                        f"{e_pt:.3g} deg > 5 (both)"))
    else:
        for cid in ("table5-itae-ratio", "table5-max-error-ratio", "fig11d-within-5deg"):
            c.append(_claim(cid, None, None, model, NOT_RUN, "a paper-porpoising run diverged"))

    # Fig. 11b: TSMC_2nd unstable under the disturbance
    if pt is not None:
        e_pt = pt["heading"]["max_abs_error_deg"]
        if t2 is None:
            c.append(_claim("fig11b-tsmc2nd-unstable", None, math.inf, model, REPRODUCED,
                            "TSMC_2nd diverged under the disturbance while PTSMC_2nd did not"))
        else:
            e2 = t2["heading"]["max_abs_error_deg"]
            status = (REPRODUCED if e2 > 2.0 * e_pt else PARTIAL if e2 > 1.2 * e_pt
                      else NOT_REPRODUCED)
            c.append(_claim("fig11b-tsmc2nd-unstable", None, e2, model, status,
                            f"TSMC_2nd max|e| {e2:.3g} deg vs PTSMC_2nd {e_pt:.3g} deg; "
                            "reproduced if > 2x (or diverged), partial if > 1.2x"))

    # Fig. 7: TSMC_1st oscillates under the rudder lag, TSMC_2nd settles
    k1, k2 = ("paper-step", "tsmc-1st", model), ("paper-step", "tsmc-2nd", model)
    if k1 in runs and k2 in runs:
        osc = tail_max_abs_deg(runs[k1], "heading_error", 20.0)
        calm = tail_max_abs_deg(runs[k2], "heading_error", 20.0)
        both = (osc > 2.0, calm < 0.6)
        c.append(_claim("fig7-tsmc1st-oscillates", None, osc, model,
                        REPRODUCED if all(both) else PARTIAL if any(both) else NOT_REPRODUCED,
                        f"max|e| over the last 20 s: TSMC_1st {osc:.3g} deg (> 2 deg: sustained), "
                        f"TSMC_2nd {calm:.2g} deg (< 0.6 deg: settled)"))
    elif k2 in runs and _get(metrics, *k1) is None and k1 in metrics:
        calm = tail_max_abs_deg(runs[k2], "heading_error", 20.0)
        c.append(_claim("fig7-tsmc1st-oscillates", None, math.inf, model,
                        REPRODUCED if calm < 0.6 else PARTIAL,
                        f"TSMC_1st diverged (unbounded); TSMC_2nd {calm:.2g} deg over the last "
                        "20 s (< 0.6 deg: settled)"))

    # Figs 6, 8: PTSMC surge settles faster than TSMC
    for cid, sc in (("fig6-surge-ptsmc-faster", "paper-step"),
                    ("fig8-surge-ptsmc-faster", "paper-sine")):
        a, b = _get(metrics, sc, "tsmc-2nd", model), _get(metrics, sc, "ptsmc-2nd", model)
        if a and b and a["surge"]["settling_times_s"] and b["surge"]["settling_times_s"]:
            pairs = list(zip(a["surge"]["settling_times_s"], b["surge"]["settling_times_s"],
                             strict=True))  # (TSMC, PTSMC) per step; None: never settled
            faster = sum(tp is not None and (tt is None or tp < tt) for tt, tp in pairs)
            settled = [(tt, tp) for tt, tp in pairs if tt is not None and tp is not None]
            r = (float(np.mean([tp for _, tp in settled]) / np.mean([tt for tt, _ in settled]))
                 if settled else math.nan)
            n = len(pairs)
            status = REPRODUCED if faster == n else PARTIAL if faster else NOT_REPRODUCED
            c.append(_claim(cid, None, r, model, status,
                            f"mean surge settling PTSMC/TSMC (2 % band per step); PTSMC faster at "
                            f"{faster} of {n} steps"))

    # Fig. 9: PTSMC_2nd settles heading about 4x faster than TSMC_2nd (sine)
    ka, kb = ("paper-sine", "tsmc-2nd", model), ("paper-sine", "ptsmc-2nd", model)
    if ka in runs and kb in runs:
        conv_a, conv_b = (convergence_time(runs[k], SINE_BAND_DEG, 20.0) for k in (ka, kb))
        if conv_a is not None and conv_b is not None and conv_b > 0:
            r = conv_a / conv_b
            status = REPRODUCED if 3.0 <= r <= 5.0 else PARTIAL if r > 1.2 else NOT_REPRODUCED
        elif conv_b == 0.0 and conv_a:  # PTSMC_2nd never leaves the band: faster, not 4x
            r, status = math.inf, PARTIAL
        else:
            r, status = math.nan, NOT_REPRODUCED
        c.append(_claim("fig9-heading-4x-faster", 4.0, r, model, status,
                        f"time for |e| to settle into {SINE_BAND_DEG} deg before the 20 s speed "
                        f"step, TSMC_2nd ({conv_a} s) / PTSMC_2nd ({conv_b} s); reproduced in "
                        "[3, 5], partial above 1.2 (the paper gives no criterion)"))

    # Fig. 5: the rudder reaches 30 deg in about 4.5 s
    kr = ("rudder-step", "open-loop", model)
    if kr in runs:
        t98 = rise_time(runs[kr], "delta", 30.0 * DEG)
        ok = t98 is not None and abs(t98 - 4.5) <= 0.3
        c.append(_claim("fig5-rudder-4.5s", 4.5, t98, model,
                        REPRODUCED if ok else NOT_REPRODUCED,
                        "time to 98 % of a 30 deg step, +-0.3 s; t_d was chosen from this "
                        "claim (E-C3), so it checks consistency, not a prediction"))

    # Predefined time: sigma reaches zero within T_c = 3 s (and stays there)
    for cid, var in (("predefined-time-heading", "sigma_r"), ("predefined-time-surge", "sigma_u")):
        k, base = ("paper-step", "ptsmc-2nd", model), ("paper-step", "tsmc-2nd", model)
        if k in runs:
            tr = reach_time(runs[k], var)
            tb = reach_time(runs[base], var) if base in runs else None
            ok = tr is not None and tr <= 3.0
            tb_s = "never" if tb is None else f"{tb:.3g} s"
            c.append(_claim(cid, 3.0, tr, model, REPRODUCED if ok else NOT_REPRODUCED,
                            f"time after which |{var}| stays <= 1 % of its initial value, "
                            f"PTSMC_2nd, paper-step; must be <= T_c = 3 s (None: never). "
                            f"TSMC_2nd, without the predefined-time term: {tb_s}"))

    # Fig. 10: surge tracking almost unchanged by the disturbance
    a, b = _get(metrics, "paper-sine", "ptsmc-2nd", model), pt
    if a and b and a["surge"]["itae_kn_s"] > 0:
        r = b["surge"]["itae_kn_s"] / a["surge"]["itae_kn_s"]
        c.append(_claim("fig10-surge-unchanged", 1.0, r, model,
                        REPRODUCED if abs(r - 1.0) <= 0.1 else NOT_REPRODUCED,
                        "surge ITAE with / without the disturbance, PTSMC_2nd; within +-10 %. "
                        "Holds by construction: D_q never enters the surge channel"))

    c.extend(_porpoising_claims(model, metrics))
    return c


PORPOISING_SCENARIO = "porpoising"
"""The physical boat configured to porpoise (issue 10) with the paper's sine heading command:
Table 5 measured on real porpoising instead of the injected moment of Sec. 4.3."""


def _porpoising_claims(model: str, metrics: Mapping[RunKey, dict | None]
                       ) -> list[dict[str, Any]]:
    """Table 5's two ratios on :data:`PORPOISING_SCENARIO` (only if its runs were made)."""
    kb, kp = (PORPOISING_SCENARIO, "ptsmc-2nd", model), (PORPOISING_SCENARIO, "pptsmc-2nd", model)
    if kb not in metrics and kp not in metrics:
        return []
    pt, pp = metrics.get(kb), metrics.get(kp)
    ids = ("porpoising-table5-itae-ratio", "porpoising-table5-max-error-ratio")
    if not (pt and pp):
        return [_claim(cid, None, None, model, NOT_RUN, "a porpoising run diverged")
                for cid in ids]
    out = []
    for cid, key, paper, what in ((ids[0], "itae_deg_s", 0.78, "ITAE"),
                                  (ids[1], "max_abs_error_deg", 0.37, "max|e|")):
        r = pp["heading"][key] / pt["heading"][key]
        out.append(_claim(cid, paper, r, model, _ratio_status(r, paper),
                          f"{what}(P&PTSMC_2nd)/{what}(PTSMC_2nd) on the porpoising scenario "
                          "(real porpoising, sine heading command, whole run); reproduced "
                          "within +-20 %, partial if at most 0.95 (the paper's direction)"))
    return out


def heading_disturbance(ds: xr.Dataset, t0: float) -> dict[str, float]:
    """How much a run's heading and pitch move after ``t0`` (the porpoising measurement).

    Parameters
    ----------
    ds : xarray.Dataset
        A run with ``heading_error`` and ``theta`` [rad].
    t0 : float
        Start of the window [s] (after the start-up transient).

    Returns
    -------
    dict
        ``max_abs_error_deg``, ``rms_error_deg`` (heading error) and ``pitch_p2p_deg``
        (peak-to-peak pitch) over ``t >= t0``, rounded to six significant digits.
    """
    t = ds.time.values
    w = t >= t0
    e = ds.heading_error.values[w] / DEG
    th = ds.theta.values[w] / DEG
    vals = {"max_abs_error_deg": float(np.abs(e).max()),
            "rms_error_deg": float(np.sqrt(np.mean(e * e))),
            "pitch_p2p_deg": float(th.max() - th.min())}
    return {k: float(f"{v:.6g}") for k, v in vals.items()}


# --------------------------------------------------------------------- beyond the paper

HYBRID = "pptsmc-2nd"
"""The hybrid rejector of the abstract: P&PTSMC_2nd, without a disturbance observer."""

ABSTRACT_COMPARATORS = ("pid", "tsmc-2nd-dob")
"""The conventional controllers the abstract's claim is checked against: a PID autopilot and
"conventional robust control with a disturbance observer" (TSMC_2nd + DO)."""

NO_WORSE = 1.05
"""On the scenarios without the disturbance the hybrid may be at most 5 % worse (ITAE)."""

DISTURBED = "paper-porpoising"
UNDISTURBED = ("paper-step", "paper-sine")


def abstract_claims(metrics: Mapping[RunKey, dict | None], models: tuple[str, ...],
                    comparators: tuple[str, ...] = ABSTRACT_COMPARATORS
                    ) -> list[dict[str, Any]]:
    """The abstract's claim, checked against each conventional controller and model.

    "The hybrid rejector (P&PTSMC_2nd, no disturbance observer) is superior to conventional
    controllers." Rule, for comparator X and one model:

    - reproduced: on ``paper-porpoising`` (the disturbance of Sec. 4.3) the hybrid's heading
      ITAE *and* max |e| are at most :data:`CLEARLY_BETTER` (0.95) times X's, and on
      ``paper-step`` and ``paper-sine`` its heading ITAE is at most :data:`NO_WORSE` (1.05)
      times X's; also reproduced when X diverges on a scenario where the hybrid does not;
    - partial: at least one of the two ``paper-porpoising`` ratios is at most 0.95;
    - not-reproduced: otherwise (or the hybrid diverged where X did not);
    - not-run: a run of the pair is missing.

    ``measured`` is the ``paper-porpoising`` ITAE ratio hybrid / X.

    Parameters
    ----------
    metrics : mapping
        (scenario, controller, model) -> metrics dict, None if the run diverged (a key that
        is absent was not run).
    models : tuple of str
        Model ids to evaluate.
    comparators : tuple of str
        Controller ids to compare against (those that ran).

    Returns
    -------
    list of dict
        Claims in the shape of :func:`evaluate_claims`' (``id`` is
        ``abstract-superior-to-<X>``).
    """
    out: list[dict[str, Any]] = []
    for model in models:
        for x in comparators:
            out.append(_abstract_claim(metrics, model, x))
    return out


def _abstract_claim(metrics: Mapping[RunKey, dict | None], model: str, x: str
                    ) -> dict[str, Any]:
    cid = f"{ABSTRACT_PREFIX}{x}"
    scenarios = (DISTURBED, *UNDISTURBED)
    keys = [(sc, c, model) for sc in scenarios for c in (HYBRID, x)]
    if not any(k[1] == x and k[2] == model for k in metrics):
        return _claim(cid, None, None, model, NOT_RUN,
                      f"{x} did not run (not a registered controller in this version)")
    if any(k not in metrics for k in keys):
        return _claim(cid, None, None, model, NOT_RUN, f"a run of {HYBRID} or {x} is missing")
    hybrid_lost = [sc for sc in scenarios
                   if metrics[(sc, HYBRID, model)] is None and metrics[(sc, x, model)] is not None]
    if hybrid_lost:
        return _claim(cid, None, None, model, NOT_REPRODUCED,
                      f"{HYBRID} diverged on {', '.join(hybrid_lost)} where {x} did not")
    x_lost = [sc for sc in scenarios if metrics[(sc, x, model)] is None]
    h, b = metrics[(DISTURBED, HYBRID, model)], metrics[(DISTURBED, x, model)]
    if h is None or b is None:
        return _claim(cid, None, None, model, REPRODUCED if x_lost else NOT_RUN,
                      f"{x} diverged on {', '.join(x_lost)}; {HYBRID} did not")
    r_itae = h["heading"]["itae_deg_s"] / b["heading"]["itae_deg_s"]
    r_max = h["heading"]["max_abs_error_deg"] / b["heading"]["max_abs_error_deg"]
    undisturbed = {}
    for sc in UNDISTURBED:
        hs, bs = metrics[(sc, HYBRID, model)], metrics[(sc, x, model)]
        undisturbed[sc] = (math.nan if hs is None or bs is None
                           else hs["heading"]["itae_deg_s"] / bs["heading"]["itae_deg_s"])
    effort = _ratio_or_nan(h["rudder"].get("total_variation_deg"),
                           b["rudder"].get("total_variation_deg"))
    clear = [r_itae <= CLEARLY_BETTER, r_max <= CLEARLY_BETTER]
    calm = all(not math.isfinite(v) or v <= NO_WORSE for v in undisturbed.values())
    if x_lost:
        status = REPRODUCED
    elif all(clear) and calm:
        status = REPRODUCED
    elif any(clear):
        status = PARTIAL
    else:
        status = NOT_REPRODUCED
    und = ", ".join(f"{sc} {v:.3g}" for sc, v in undisturbed.items())
    note = (f"{HYBRID} / {x} on {DISTURBED}: heading ITAE {r_itae:.3g}, max|e| {r_max:.3g} "
            f"(both <= {CLEARLY_BETTER}), ITAE without the disturbance: {und} (<= {NO_WORSE}); "
            f"partial if one {DISTURBED} ratio holds. Rudder total variation ratio "
            f"{effort:.3g} (effort, not in the rule)")
    if x_lost:
        note = f"{x} diverged on {', '.join(x_lost)}; " + note
    return _claim(cid, None, r_itae, model, status, note)


def _ratio_or_nan(a: Any, b: Any) -> float:
    try:
        return float(a) / float(b)
    except (TypeError, ValueError, ZeroDivisionError):
        return math.nan
