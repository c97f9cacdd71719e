"""Every bad and odd run of ``tests/reliability_cases.py``, run as a user runs them (the
installed ``paraface`` command), with the counts the reliability promise is about: cases,
clean outcomes, tracebacks, partial output sets, lost files.

Run: ``python benchmarks/reliability.py``.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from reliability_cases import CASES, run


def main() -> None:
    outcomes = []
    with tempfile.TemporaryDirectory() as root:
        for k, case in enumerate(CASES):
            outcome = run(case, Path(root) / f"case{k}")
            outcomes.append(outcome)
            first = next((x for x in outcome.stderr.splitlines() if x.strip()), "")
            mark = "ok  " if outcome.passed else "FAIL"
            print(f"{mark} {case.name:40s} exit {outcome.status}  {first[:90]}")
    print(
        f"cases {len(outcomes)}, as promised {sum(o.passed for o in outcomes)}, "
        f"tracebacks {sum(o.traceback for o in outcomes)}, "
        f"partial output sets {sum(o.partial for o in outcomes)}, "
        f"lost files {sum(o.lost for o in outcomes)}"
    )


if __name__ == "__main__":
    main()
