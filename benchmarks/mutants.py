"""Small deliberate faults in the rules, each of which a test must catch: run the tests
nearest each fault with it in place, and say which test failed (or MISSED).

Run: ``python benchmarks/mutants.py`` (it restores every file it touches).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

MUTANTS = [
    (
        "curves 200 ms late at a non-integer rate",
        "src/paraface/synthesis/__init__.py",
        "    times = np.arange(n_frames(duration_s, fps)) / fps\n",
        "    times = np.arange(n_frames(duration_s, fps)) / fps"
        " + (0.2 if fps != round(fps) else 0.0)\n",
        "tests/test_animate.py tests/test_export_livelink.py",
    ),
    (
        "the right eye never blinks",
        "src/paraface/behavior/blinks.py",
        '            "lid_close_right": closure,',
        '            "lid_close_right": 0.0,',
        "tests/test_blinks.py",
    ),
    (
        "nod strokes 100 ms late",
        "src/paraface/behavior/accents.py",
        "                stroke_s=peak.time_s,",
        "                stroke_s=min(peak.time_s + 0.1, relax),",
        "tests/test_accents.py",
    ),
    (
        "the first pause blink dropped",
        "src/paraface/behavior/blinks.py",
        '    starts = {t: "pause" for t in punctuators}',
        '    starts = {t: "pause" for t in punctuators[1:]}',
        "tests/test_blinks.py",
    ),
    (
        "brows left and right swapped",
        "src/paraface/behavior/brows.py",
        '    targets = {"brow_raise_left": left, "brow_raise_right": p.right}',
        '    targets = {"brow_raise_left": p.right, "brow_raise_right": left}',
        "tests/test_accents.py",
    ),
]


def main() -> None:
    for name, path, old, new, tests in MUTANTS:
        source = Path(path).read_text()
        assert old in source, (name, old)
        Path(path).write_text(source.replace(old, new, 1))
        try:
            done = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "pytest",
                    "-q",
                    "-x",
                    "-p",
                    "no:cacheprovider",
                    *tests.split(),
                ],
                capture_output=True,
                text=True,
            )
            caught = done.returncode != 0
            lines = done.stdout.splitlines()
            which = next((x for x in lines if x.startswith("FAILED")), "")
            print(("caught " if caught else "MISSED ") + name + ": " + which[:110])
        finally:
            Path(path).write_text(source)


if __name__ == "__main__":
    main()
