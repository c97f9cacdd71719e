"""The benchmark corpus of varied real speech, built on this machine from what it has:

- the bundled example (a CMU ARCTIC sentence, read in a studio);
- the five LibriVox recordings in Debian's pocketsphinx-testdata (read speech from an
  audiobook, 3-7 s each), one by one and joined with 0.6 s of room noise between them;
- TTS paragraphs from espeak-ng with pauses of 0.3-1.2 s and filled pauses ("um", "uh"),
  statements and questions.

The files are written to ``benchmarks/.corpus/`` (not committed; rebuilt when missing).
``python benchmarks/corpus.py`` lists them with their lengths.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import soundfile as sf

ROOT = Path(__file__).resolve().parent
CACHE = ROOT / ".corpus"
EXAMPLE = ROOT.parent / "examples" / "arctic_a0007.wav"
LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")
RATE = 16_000

TTS = {
    "tts_explain": (
        "So, the thing about the old bridge is that nobody really knows who built it. "
        '<break time="700ms"/> Um, <break time="300ms"/> some people say it was the Romans. '
        '<break time="500ms"/> Others think it is much younger than that, maybe four hundred '
        'years old. <break time="1200ms"/> Anyway, it is still standing, and that is what matters.'
    ),
    "tts_questions": (
        'Have you ever been to the coast in winter? <break time="800ms"/> It is cold, of course, '
        'but the light is beautiful. <break time="400ms"/> Uh, <break time="400ms"/> we went last '
        'year, and we walked for hours. <break time="600ms"/> Would you like to come with us next '
        'time? <break time="900ms"/> We could leave on Friday morning.'
    ),
}


def _room(seconds: float, seed: int) -> np.ndarray:
    return (1e-3 * np.random.default_rng(seed).standard_normal(round(seconds * RATE))).astype(
        np.float32
    )


def _tts(name: str, text: str) -> Path | None:
    target = CACHE / f"{name}.wav"
    if target.exists():
        return target
    if shutil.which("espeak-ng") is None:
        return None
    raw = CACHE / f"{name}.raw.wav"
    subprocess.run(["espeak-ng", "-m", "-s", "160", "-w", str(raw), text], check=True)
    samples, rate = sf.read(raw, dtype="float32")
    raw.unlink()
    import soxr

    samples = soxr.resample(samples, rate, RATE).astype(np.float32)
    sf.write(target, np.concatenate([_room(0.5, 1), samples + _room(len(samples) / RATE, 2)]), RATE)
    return target


def corpus() -> dict[str, Path]:
    """Name -> WAV (16 kHz mono) of every recording this machine can make."""
    CACHE.mkdir(exist_ok=True)
    found = {"example": EXAMPLE}
    clips = sorted(LIBRIVOX.glob("*.wav"))
    for clip in clips:
        found[f"librivox_{clip.stem[-4:]}"] = clip
    if clips:
        joined = CACHE / "librivox_joined.wav"
        if not joined.exists():
            pieces = []
            for k, clip in enumerate(clips):
                pieces += [sf.read(clip, dtype="float32")[0], _room(0.6, 10 + k)]
            sf.write(joined, np.concatenate(pieces), RATE)
        found["librivox_joined"] = joined
    for name, text in TTS.items():
        path = _tts(name, text)
        if path is not None:
            found[name] = path
    return found


def main() -> None:
    for name, path in corpus().items():
        print(f"{name:18s} {sf.info(path).duration:6.2f} s  {path}")
    if not LIBRIVOX.exists():
        print("LibriVox recordings missing: apt-get install pocketsphinx-testdata")
    if shutil.which("espeak-ng") is None:
        print("TTS missing: apt-get install espeak-ng")


if __name__ == "__main__":
    main()
