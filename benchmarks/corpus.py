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
from pathlib import Path

import numpy as np
import soundfile as sf

from paraface.evaluate.constructed import TTS_PARAGRAPHS, room_noise, spoken

ROOT = Path(__file__).resolve().parent
CACHE = ROOT / ".corpus"
EXAMPLE = ROOT.parent / "examples" / "arctic_a0007.wav"
LIBRIVOX = Path("/usr/share/pocketsphinx/test/data/librivox")
RATE = 16_000

TTS = TTS_PARAGRAPHS


def _room(seconds: float, seed: int) -> np.ndarray:
    return room_noise(seconds, seed).astype(np.float32)


def _tts(name: str) -> Path | None:
    target = CACHE / f"{name}.wav"
    if target.exists():
        return target
    samples = spoken(name)
    if samples is None:
        return None
    sf.write(target, samples, RATE)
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
    for name in TTS:
        path = _tts(name)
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
