"""Regenerate tests/golden/metrics.json from a fresh `uph reproduce` (run deliberately, after
a change that is meant to move the numbers; say why in the commit message)."""

import json
import tempfile
from pathlib import Path

from uph.reproduce import reproduce

if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        doc = reproduce(Path(tmp), progress=False)
    golden = {"runs": doc["runs"], "claims": doc["claims"]}
    out = Path(__file__).resolve().parents[1] / "tests" / "golden" / "metrics.json"
    out.write_text(json.dumps(golden, indent=2) + "\n", encoding="utf-8")
    print(f"wrote {out}: {len(doc['runs'])} runs, {len(doc['claims'])} claims")
