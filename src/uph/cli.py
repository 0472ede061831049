"""The ``uph`` command: parse, validate, call the layers, print, exit.

Exit codes: 0 success; 2 bad input (one line on stderr, no traceback, nothing written);
1 anything else (including a diverged simulation).
"""

from __future__ import annotations

import argparse
import math
import sys
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from uph.errors import ParameterError, SimulationDiverged, UphError

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _positive_float(name: str):  # type: ignore[no-untyped-def]
    def parse(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got '{text}'") from None
        if not math.isfinite(x) or x <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be positive, got '{text}'")
        return x

    return parse


def _positive_int(name: str):  # type: ignore[no-untyped-def]
    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            msg = f"{name} must be a whole number, got '{text}'"
            raise argparse.ArgumentTypeError(msg) from None
        if n <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be positive, got '{text}'")
        return n

    return parse


def _parse_sets(items: Sequence[str]) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ParameterError(f"--set '{item}': expected KEY=VALUE (see `uph list` for keys)")
        out[key.strip()] = value.strip()
    return out


def _check_output_file(path: Path, suffix: str) -> None:
    if path.is_dir():
        raise ParameterError(f"--out '{path}': is a directory, expected a {suffix} file")
    if path.suffix != suffix:
        raise ParameterError(f"--out '{path}': expected a {suffix} file name")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(f"--out '{path}': directory '{parent}' does not exist")
    import os

    if not os.access(parent, os.W_OK):
        raise ParameterError(f"--out '{path}': directory '{parent}' is not writable")


def _cmd_run(args: argparse.Namespace) -> int:
    from uph.analysis import metrics
    from uph.io import write_netcdf
    from uph.params import Params, load
    from uph.sim import MODELS, simulate

    overrides = _parse_sets(args.set)
    if args.out is not None:
        _check_output_file(Path(args.out), ".nc")
    if args.config is not None and args.model is not None:
        raise ParameterError("--config and --model: give one (a config file names its base)")
    model: Params | str
    if args.config is not None:
        model = load(args.config)
    elif (args.model or "paper") in MODELS:
        model = args.model or "paper"
    else:
        raise ParameterError(f"--model '{args.model}' unknown (allowed: {', '.join(MODELS)})")
    controller = args.controller
    if controller is not None and ":" in controller:
        # a user's controller: import it, build it from the nominal set and check it
        # before the run, so bad input is one line and exit 2, with nothing written
        from uph.control import check_controller
        from uph.sim import nominal_params

        check_controller(controller, nominal_params(model))
    ds = simulate(args.scenario, controller=controller, model=model, dt=args.dt,
                  overrides=overrides or None)
    m = metrics(ds)
    h, s = m["heading"], m["surge"]
    print(f"{ds.attrs['scenario']} / {ds.attrs['controller']} / {ds.attrs['model']}: "
          f"{m['duration_s']:g} s at dt = {m['dt_s']:g} s")
    print(f"  heading: ITAE {h['itae_deg_s']:.6g} s*deg, max |e| {h['max_abs_error_deg']:.4g} deg,"
          f" settling {h['settling_time_s']} s")
    print(f"  surge:   ITAE {s['itae_kn_s']:.6g} s*kn, max |e| {s['max_abs_error_kn']:.4g} kn, "
          f"settling {s['settling_time_s']} s")
    print(f"  rudder max {m['rudder']['max_abs_deg']:.4g} deg, "
          f"rate max {m['rudder']['max_rate_deg_s']:.4g} deg/s; "
          f"thrust max {m['thrust']['max_abs_n']:.5g} N")
    if args.out is not None:
        write_netcdf(ds, args.out)
        print(f"  wrote {args.out}")
    return EXIT_OK


def _cmd_list(args: argparse.Namespace) -> int:
    from uph.control import CONTROLLERS
    from uph.params import SCHEMA, load
    from uph.params.schema import CHOICE_DOCS, CHOICES
    from uph.scenarios import SCENARIOS
    from uph.sim import MODELS
    from uph.units import TO_SI

    print("scenarios:")
    for sc in SCENARIOS.values():
        print(f"  {sc.id:<18} v{sc.version}  {sc.description}")
    print("controllers:")
    for c in CONTROLLERS.values():
        print(f"  {c.id:<18} {c.paper_name:<12} {c.description}")
    print(f"  {'package.module:attr':<18} {'':<12} your own controller (an object with "
          "initial_state() and step(), or a callable taking the nominal Params)")
    print("models:")
    sets = {m: load(m) for m in MODELS}
    for m in MODELS:
        print(f"  {m:<18} {_model_doc(m)}")
    print("parameter keys (values in the unit shown; --set KEY=VALUE uses that unit):")
    print("  A boat key (any section but [controller]) given with --set, [vary] or [grid]")
    print("  changes the simulated boat only: the controller is built from the nominal set")
    print("  (the model or --config). design.KEY (e.g. design.rudder.t_d) changes what the")
    print("  controller believes. controller.* keys (gains, rate) are read by the controller")
    print("  alone: with or without the prefix they change the controller.")
    print("  A value inside the allowed range but outside the plausible one runs, with a")
    print("  warning (often a unit slip, e.g. rudder.delta_max = 0.52 given in deg).")
    print(f"  {'key':<28} {'unit':<10} " + " ".join(f"{m:>12}" for m in MODELS) + "  meaning")
    for section, specs in SCHEMA.items():
        for key, spec in specs.items():
            dotted = f"{section}.{key}"
            entry = sets[MODELS[0]].entries[dotted]
            vals = " ".join(f"{sets[m].entries[dotted].value:>12.6g}" for m in MODELS)
            factor = TO_SI[entry.unit]
            ranges = f"allowed {spec.range_text(entry.unit, factor)}"
            if spec.plausible is not None:
                ranges += f", plausible {spec.plausible_text(entry.unit, factor)}"
            print(f"  {dotted:<28} {entry.unit:<10} {vals}  {spec.doc} ({ranges})")
    for section, choices in CHOICES.items():
        for key in choices:
            dotted = f"{section}.{key}"
            vals = " ".join(f"{sets[m].entries[dotted].value!s:>12}" for m in MODELS)
            print(f"  {dotted:<28} {'':<10} {vals}  {CHOICE_DOCS.get(dotted, '')}")
    return EXIT_OK


def _model_doc(model: str) -> str:
    from importlib import resources

    text = (resources.files("uph.params") / "data" / f"{model}.toml").read_text("utf-8")
    return str(tomllib.loads(text).get("meta", {}).get("description", ""))


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from uph.reproduce import reproduce, summary_line

    models = ("paper", "physical") if args.model == "both" else (args.model,)
    doc = reproduce(Path(args.out), models=models, dt=args.dt, progress=None)
    print(summary_line(doc, Path(args.out)))
    return EXIT_OK


def _model_arg(model: str | None) -> str:
    from uph.sim import MODELS

    if (model or "paper") not in MODELS:
        raise ParameterError(f"--model '{model}' unknown (allowed: {', '.join(MODELS)})")
    return model or "paper"


def _cmd_compare(args: argparse.Namespace) -> int:
    from uph.compare import compare, parse_controllers

    ids = parse_controllers(args.controllers)
    overrides = _parse_sets(args.set)
    out = Path(args.out) if args.out else Path("compare") / args.scenario
    doc = compare(args.scenario, ids, out, model=_model_arg(args.model), dt=args.dt,
                  overrides=overrides or None)
    for r in doc["runs"]:
        h = r["heading"]
        if r.get("status") != "ok":
            print(f"  {r['controller']:<20} {r.get('status')}: {r.get('error', '')}")
            continue
        print(f"  {r['controller']:<20} heading ITAE {h['itae_deg_s']:.6g} s*deg, max |e| "
              f"{h['max_abs_error_deg']:.4g} deg; rudder TV "
              f"{r['rudder']['total_variation_deg']:.4g} deg, RMS rate "
              f"{r['rudder']['rms_rate_deg_s']:.4g} deg/s")
    n_ok = sum(r.get("status") == "ok" for r in doc["runs"])
    print(f"compare: {len(doc['runs'])} controllers ({n_ok} ok) on {doc['scenario']} / "
          f"{doc['model']}; wrote {out / 'compare.html'}, {out / 'compare.png'}, "
          f"{out / 'metrics.json'}")
    return EXIT_OK


def _cmd_plot(args: argparse.Namespace) -> int:
    from uph.report.runplots import check_run_file, plot_run, write_figure

    src = Path(args.run)
    out = Path(args.out) if args.out else src.with_suffix(".png")
    _check_output_file(out, ".png")
    ds = check_run_file(src)
    write_figure(plot_run(ds), out)
    print(f"plot: wrote {out}")
    return EXIT_OK


def _cmd_bench(args: argparse.Namespace) -> int:
    from uph.bench import cli_main

    return int(cli_main(json_output=args.json, quick=args.quick))


def _cmd_sweep(args: argparse.Namespace) -> int:
    from uph.studies.sweep import cli_main

    return int(cli_main(Path(args.study), out=Path(args.out) if args.out else None,
                        scheduler=args.scheduler, workers=args.workers))


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``uph`` command."""
    parser = _Parser(prog="uph", description="Unmanned planing hull simulation and control.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    rep = sub.add_parser("reproduce", help="run every paper scenario x controller x model")
    rep.add_argument("--out", default="results", help="output directory (default: results)")
    rep.add_argument("--model", default="both", choices=("paper", "physical", "both"))
    rep.add_argument("--dt", type=_positive_float("--dt"), default=1e-3, help="RK4 step [s]")
    rep.set_defaults(func=_cmd_reproduce)

    run = sub.add_parser("run", help="simulate one scenario with one controller")
    run.add_argument("scenario")
    run.add_argument("--controller", default=None,
                     help="controller id (see `uph list`) or package.module:attr (an object "
                     "with initial_state() and step(), or a callable taking the nominal "
                     "Params and returning one)")
    run.add_argument("--model", default=None, help="paper (default) or physical")
    run.add_argument("--dt", type=_positive_float("--dt"), default=1e-3, help="RK4 step [s]")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a parameter, in the unit `uph list` shows: a boat key "
                     "changes the simulated boat only, design.KEY what the controller is "
                     "built from, controller.* the controller")
    run.add_argument("--config", default=None, help="parameter file (TOML) instead of --model")
    run.add_argument("--out", default=None, help="write the run as NetCDF (FILE.nc)")
    run.set_defaults(func=_cmd_run)

    lst = sub.add_parser("list", help="scenarios, controllers, models and parameter keys")
    lst.set_defaults(func=_cmd_list)

    swp = sub.add_parser("sweep", help="Monte Carlo / parameter sweep study on Dask")
    swp.add_argument("study", help="study file (TOML), see examples/study.toml")
    swp.add_argument("--out", default=None, help="output directory (default: sweeps/STUDY)")
    swp.add_argument("--scheduler", default=None, help="address of a running dask scheduler")
    swp.add_argument("--workers", type=_positive_int("--workers"), default=None,
                     help="local worker processes (default: all cores)")
    swp.set_defaults(func=_cmd_sweep)

    cmp_ = sub.add_parser("compare", help="several controllers on the same boat: "
                          "compare.html, compare.png, metrics.json")
    cmp_.add_argument("scenario")
    cmp_.add_argument("--controllers", action="append", required=True, metavar="ID[,ID...]",
                      help="controller ids (see `uph list`), comma-separated")
    cmp_.add_argument("--model", default=None, help="paper (default) or physical")
    cmp_.add_argument("--dt", type=_positive_float("--dt"), default=1e-3, help="RK4 step [s]")
    cmp_.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                      help="override a parameter of the boat, in the unit `uph list` shows")
    cmp_.add_argument("--out", default=None,
                      help="output directory (default: compare/SCENARIO)")
    cmp_.set_defaults(func=_cmd_compare)

    plot = sub.add_parser("plot", help="heading, error, rudder, surge and path of a run file")
    plot.add_argument("run", help="a NetCDF run file uph wrote (RUN.nc)")
    plot.add_argument("--out", default=None, help="PNG to write (default: RUN.png)")
    plot.set_defaults(func=_cmd_plot)

    bench = sub.add_parser("bench", help="speed and memory benchmarks")
    bench.add_argument("--json", action="store_true", help="print the results as JSON")
    bench.add_argument("--quick", action="store_true", help="short horizons (smoke test)")
    bench.set_defaults(func=_cmd_bench)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uph`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code: 0 success, 2 bad input, 1 anything else.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed as one line
        return int(exc.code or 0)
    try:
        return int(args.func(args))
    except ParameterError as exc:
        print(f"uph: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except SimulationDiverged as exc:
        print(f"uph: simulation diverged: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except UphError as exc:
        print(f"uph: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("uph: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
