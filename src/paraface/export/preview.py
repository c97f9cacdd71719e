"""``preview``: ``<stem>.preview.mp4``, the drawn face (:mod:`paraface.render.face`) with the
recording's sound, to judge an animation by eye and ear.

Video: H.264 (libx264, yuv420p, preset ``veryfast``, CRF 20) at the animation's frame rate
(resampled to 60 fps above that), one frame at each ``i / fps``. Sound: the input
recording as AAC (128 kbit/s), or none without a source. With ``compare``, two faces side
by side: "mouth only" (lip sync alone) and "everything" (the paper's Fig. 5).

The frames go to the ffmpeg of ``imageio-ffmpeg`` as raw RGBA through a pipe. ffmpeg runs
on one thread with every bit-exact flag and no metadata, so the same input gives the same
bytes.
"""

from __future__ import annotations

import subprocess
import tempfile
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path

import imageio_ffmpeg
import numpy as np

from paraface.errors import InputError
from paraface.export.model import ExportOptions, Outputs
from paraface.performance import Performance, perform
from paraface.render.face import SIZE, FaceRenderer
from paraface.synthesis import Animation

MAX_FPS = 60.0  # players and H.264 levels: a 200 fps curve export previews at 60
PRESET, CRF, AUDIO_BITRATE = "veryfast", 20, "128k"
BITEXACT = ("-fflags", "+bitexact", "-flags:v", "+bitexact", "-flags:a", "+bitexact")
LABELS = ("mouth only", "everything")


def export_preview(performance: Performance, options: ExportOptions) -> Outputs:
    def write(path: Path) -> None:
        fps = min(performance.animation.fps, MAX_FPS)
        faces = [performance]
        if options.compare:
            mouth = perform(
                performance.analysis,
                performance.profile,
                fps=fps,
                seed=performance.seed,
                rules={"lip_sync"},
            )
            faces.insert(0, mouth)
        labels = LABELS if options.compare else ("",)
        animations = [p.at_fps(fps) for p in faces]
        encode(animations, labels, path, audio=options.source, progress=options.progress)

    return {"preview.mp4": write}


def encode(
    animations: Sequence[Animation],
    labels: Sequence[str],
    path: Path,
    *,
    audio: Path | None = None,
    size: int = SIZE,
    progress: Callable[[int, int], None] | None = None,
) -> None:
    """Draw the animations side by side frame by frame and write them as MP4 to ``path``;
    a failure of ffmpeg (an unreadable recording) is an :class:`InputError`."""
    renderer = FaceRenderer(size, labels)
    names = [list(a.channels) for a in animations]
    tables = [np.column_stack(list(a.channels.values())).tolist() for a in animations]
    total = len(tables[0])
    rate = Fraction(animations[0].fps).limit_denominator(100_000)
    command = [
        imageio_ffmpeg.get_ffmpeg_exe(),
        *("-hide_banner", "-nostats", "-loglevel", "error", "-y"),
        *("-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{size * len(labels)}x{size}"),
        *("-framerate", str(rate), "-i", "pipe:0"),
        *(("-i", _file_argument(audio)) if audio is not None else ()),
        *("-map", "0:v:0", *(("-map", "1:a:0") if audio is not None else ())),
        *("-c:v", "libx264", "-preset", PRESET, "-crf", str(CRF), "-pix_fmt", "yuv420p"),
        *("-c:a", "aac", "-b:a", AUDIO_BITRATE),
        *("-threads", "1", "-filter_threads", "1", *BITEXACT, "-map_metadata", "-1"),
        *("-movflags", "+faststart", "-f", "mp4", str(path)),
    ]
    with tempfile.TemporaryFile() as log:
        ffmpeg = subprocess.Popen(command, stdin=subprocess.PIPE, stderr=log)
        assert ffmpeg.stdin is not None
        try:
            for i in range(total):
                faces = [
                    dict(zip(n, t[i], strict=True)) for n, t in zip(names, tables, strict=True)
                ]
                ffmpeg.stdin.write(renderer.draw(*faces))
                if progress is not None:
                    progress(i + 1, total)
            ffmpeg.stdin.close()
        except BrokenPipeError:
            pass  # ffmpeg stopped early: its message says why
        except BaseException:
            ffmpeg.kill()
            ffmpeg.wait()
            raise
        if ffmpeg.wait() != 0:
            log.seek(0)
            lines = log.read().decode(errors="replace").strip().splitlines() or ["no message"]
            raise InputError(str(audio or path), f"ffmpeg could not make the preview: {lines[-1]}")


def _file_argument(path: Path) -> str:
    """The recording as ffmpeg must read it: a file, even if its name looks like a URL or
    a protocol ("file:take.wav", "http:..."), through ffmpeg's own file: protocol."""
    return "file:" + str(Path(path).resolve())
