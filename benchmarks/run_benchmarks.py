"""Speed, memory and scaling of the compiled closed loop (issue 5): the same as ``uph bench``.

    python benchmarks/run_benchmarks.py            # table; exit 1 if a target is missed
    python benchmarks/run_benchmarks.py --json     # the documented JSON (README, "Benchmarks")
    python benchmarks/run_benchmarks.py --quick    # short horizons, a smoke test (~12 s)

The measurements and targets live in :mod:`uph.bench`; this script only calls it.
"""

from __future__ import annotations

import sys

from uph.bench import main

if __name__ == "__main__":
    sys.exit(main())
