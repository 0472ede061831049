"""Regenerate tests/golden/metrics.json from a fresh `uph reproduce` (run deliberately, after
a change that is meant to move the numbers; say why in the commit message).

The golden file holds the runs of the paper's controllers and the open-loop actuator test
(not the conventional baselines, not the sea runs) and the claims other than the abstract's, as
tests/test_reproduce.py::test_golden_metrics compares them. ``--out DIR`` keeps the whole
reproduction there (report, figures, runs) instead of a temporary directory.
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

from uph.control import PAPER_CONTROLLERS
from uph.reproduce import reproduce
from uph.scenarios.registry import SEA_SCENARIOS

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="keep the reproduction here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        doc = reproduce(args.out or Path(tmp), progress=False)
        wall = time.perf_counter() - t0
    golden = {"runs": [r for r in doc["runs"]
                       if r["controller"] in (*PAPER_CONTROLLERS, "open-loop")
                       and r["scenario"] not in SEA_SCENARIOS],
              "claims": [c for c in doc["claims"] if not c["id"].startswith("abstract-")]}
    out = Path(__file__).resolve().parents[1] / "tests" / "golden" / "metrics.json"
    out.write_text(json.dumps(golden, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {out}: {len(golden['runs'])} runs, {len(golden['claims'])} claims "
          f"(reproduce took {wall:.1f} s)")
