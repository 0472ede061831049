"""Throughput and memory of `uph sweep` on the local Dask cluster (issue 6 targets).

Runs a study of ``--runs`` runs of ``paper-porpoising`` (300 s at dt = 1 ms by default;
two controllers on the same sampled boats) with 1 and with 2 worker processes and prints,
for each, the wall time, the runs per second of the compute phase and the peak resident
memory of the workers; then the throughput ratio and the targets:

- 1,000 runs finish in under 5 minutes with the local cluster (2 workers here);
- 2 workers give at least 1.7x the throughput of 1;
- peak memory per worker stays under 500 MB.

Not run by the tests. Examples::

    python benchmarks/sweep_benchmark.py                 # the full benchmark (~15 min)
    python benchmarks/sweep_benchmark.py --runs 100      # a short trial
    python benchmarks/sweep_benchmark.py --runs 40 --duration 60 --workers 2

Exit code 0 when every target checked is met, 1 otherwise (the wall-time target is checked
only at ``--runs 1000`` or more with the default duration, pro rata otherwise).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

TARGET_WALL_S_PER_1000 = 300.0
TARGET_RATIO = 1.7
TARGET_PEAK_MB = 500.0


def study_text(runs: int, duration: float, chunk_size: int) -> str:
    """A paper-porpoising study of ``runs`` runs (two controllers)."""
    samples = max(1, runs // 2)
    return f"""\
scenario = "paper-porpoising"
model = "paper"
controllers = ["ptsmc-2nd", "pptsmc-2nd"]
samples = {samples}
seed = 7
duration = {duration!r}
chunk_size = {chunk_size}

[vary]
"rudder.t_d" = {{ uniform = [0.5, 1.8] }}
"hull.m" = {{ normal = [20.8, 1.0], min = 15.0 }}
"""


def main(argv: list[str] | None = None) -> int:
    from uph.studies.study import loads_study
    from uph.studies.sweep import run_study

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=1000, help="runs per trial (default 1000)")
    ap.add_argument("--duration", type=float, default=300.0, help="simulated s per run")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2],
                    help="worker counts to try (default: 1 2)")
    ap.add_argument("--chunk-size", type=int, default=25, help="runs per task")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)

    study = loads_study(study_text(args.runs, args.duration, args.chunk_size),
                        name="sweep-benchmark")
    print(f"study: {study.n_runs} runs of {study.scenario} ({args.duration:g} s at "
          f"dt = {study.dt:g} s), {study.n_chunks} tasks of {study.chunk_size} runs")
    results = {}
    for n in args.workers:
        with tempfile.TemporaryDirectory(prefix="uph-sweep-bench-") as tmp:
            res = run_study(study, Path(tmp) / "out", workers=n,
                            progress=not args.no_progress)
        peak = max(res.worker_peak_rss_mb.values()) if res.worker_peak_rss_mb else float("nan")
        results[n] = (res, peak)
        print(f"{n} worker(s): {res.elapsed_s:7.1f} s wall ({res.compute_s:.1f} s computing), "
              f"{res.runs_per_s:6.2f} runs/s, peak worker memory {peak:.0f} MB, "
              f"{res.counts['ok']} ok / {res.counts['diverged']} diverged / "
              f"{res.counts['error']} error")

    ok = True
    if 1 in results and 2 in results:
        ratio = results[2][0].runs_per_s / results[1][0].runs_per_s
        met = ratio >= TARGET_RATIO
        ok &= met
        print(f"throughput 2 vs 1 workers: {ratio:.2f}x (target >= {TARGET_RATIO}x) "
              f"{'met' if met else 'MISSED'}")
    if 2 in results:
        wall = results[2][0].elapsed_s
        budget = TARGET_WALL_S_PER_1000 * study.n_runs / 1000.0 * args.duration / 300.0
        met = wall < budget
        ok &= met
        print(f"wall time with 2 workers: {wall:.1f} s (target < {budget:.0f} s for "
              f"{study.n_runs} runs, pro rata of 5 min per 1,000) {'met' if met else 'MISSED'}")
    peak_all = max(p for _, p in results.values())
    met = peak_all < TARGET_PEAK_MB
    ok &= met
    print(f"peak memory per worker: {peak_all:.0f} MB (target < {TARGET_PEAK_MB:.0f} MB) "
          f"{'met' if met else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
