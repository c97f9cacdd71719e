"""The one settings object of a run: everything that shapes the outputs, checked once and
carried from the command line through the Python API into batch workers and the batch's
up-to-date check, so an option is named, validated and defaulted in one place."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, fields, replace
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Any

from paraface.channels import DEFAULT_FPS
from paraface.emotion_track import EmotionTrack, parse_emotion, track_file
from paraface.errors import InputError
from paraface.export import DEFAULT_FORMATS, FORMATS
from paraface.profile import Profile, load_profile
from paraface.text_or_file import names_a_file

MAX_FPS = 1000.0
MAX_SEED = 2**63 - 1


def check_seed(seed: int, option: str = "--seed") -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise InputError(option, f"{seed!r} is not a whole number in 0..{MAX_SEED}")
    return seed


def check_jobs(jobs: int | None, option: str = "--jobs") -> int | None:
    """Worker processes: None for all cores, else at least one."""
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise InputError(option, f"{jobs!r} is not a number of processes (1 or more)")
    return jobs


@dataclass(frozen=True)
class Settings:
    """What to make of a recording. ``transcript`` and ``alignment`` belong to one
    recording; ``mesh`` is a .glb of your own for the ``gltf`` format."""

    profile: str | Profile = "neutral"  # a preset name, a TOML file or a loaded profile
    overrides: tuple[tuple[str, str], ...] = ()  # ``section.key=value`` over the profile
    pitch: str = "rapt"  # rapt or praat
    phones: str = "recognize"  # recognize, words or spectral
    transcript: str | None = None  # text, or a text file, to force-align
    alignment: str | None = None  # a TextGrid with words and phones
    fps: float = DEFAULT_FPS
    seed: int = 0
    mirror: bool = False  # swap Left and Right in the ARKit-named formats
    formats: tuple[str, ...] = DEFAULT_FORMATS
    mesh: str | None = None
    compare: bool = False  # preview: the mouth-only face beside the whole one
    # "happy:0.6" for the whole line, a track file (CSV, JSON) or an EmotionTrack
    emotion: str | EmotionTrack | None = None

    @classmethod
    def checked(cls, **options: Any) -> Settings:
        """Settings from keyword options (the fields above; ``overrides`` may be a mapping,
        ``formats`` a comma-separated string or ``"all"``), each checked, the profile
        loaded: a bad option or profile stops here, before any work."""
        unknown = set(options) - {f.name for f in fields(cls)}
        if unknown:
            raise TypeError(f"unknown settings: {', '.join(sorted(unknown))}")
        overrides = options.pop("overrides", None) or ()
        if not isinstance(overrides, tuple):
            try:
                overrides = tuple(sorted((str(k), str(v)) for k, v in dict(overrides).items()))
            except (TypeError, ValueError):
                raise InputError("overrides", "give a mapping of section.key to value") from None
        if overrides and isinstance(options.get("profile"), Profile):
            raise InputError(
                "overrides",
                "apply to a preset's name or a TOML file; for a loaded Profile use "
                "load_profile(name, overrides)",
            )
        if isinstance(options.get("profile"), Path):
            options["profile"] = str(options["profile"])
        # a file by its absolute path: one file named two ways is one setting, and a batch
        # worker in another folder finds it
        for option in ("profile", "transcript"):
            given = options.get(option)
            if isinstance(given, str) and names_a_file(given):
                options[option] = str(Path(given).resolve())
        if options.get("alignment") is not None:
            options["alignment"] = str(Path(options["alignment"]).resolve())
        if isinstance(options.get("emotion"), str | Path):
            options["emotion"] = _absolute_track(str(options["emotion"]))
        if options.get("mesh") is not None:
            options["mesh"] = str(Path(options["mesh"]).resolve())
        if "fps" in options:
            try:
                options["fps"] = float(options["fps"])
            except (TypeError, ValueError):
                raise InputError("--fps", f"{options['fps']!r} is not a frame rate") from None
        if "formats" in options:
            options["formats"] = check_formats(options["formats"])
        settings = cls(overrides=overrides, **options)
        settings._check()
        return settings

    def _check(self) -> None:
        from paraface.analysis import PHONE_MODES
        from paraface.analysis.pitch import TRACKERS

        _choice("--pitch", self.pitch, TRACKERS)
        _choice("--phones", self.phones, PHONE_MODES)
        if not 0 < self.fps <= MAX_FPS:
            raise InputError("--fps", f"{self.fps:g} is not a frame rate in (0, {MAX_FPS:g}]")
        check_seed(self.seed)
        if self.mesh is not None and "gltf" not in self.formats:
            raise InputError("--mesh", "only the gltf format uses a rig: add gltf to --formats")
        _ = self.loaded_profile  # a bad profile or override: an error now
        _ = self.loaded_emotion  # a bad emotion or track: an error now

    @cached_property
    def loaded_profile(self) -> Profile:
        if isinstance(self.profile, Profile):
            return self.profile
        return load_profile(self.profile, dict(self.overrides))

    @cached_property
    def loaded_emotion(self) -> EmotionTrack | None:
        return None if self.emotion is None else parse_emotion(self.emotion)

    def for_line(
        self,
        profile: str | None,
        seed: int | None,
        transcript: str | None,
        emotion: str | None = None,
    ) -> Settings:
        """These settings for one line of a batch manifest (its own profile, seed,
        transcript or emotion where it gives one)."""
        seed = self.seed if seed is None else seed
        transcript = self.transcript if transcript is None else transcript
        emotion = self.emotion if emotion is None else emotion
        changed = replace(
            self,
            profile=profile or self.profile,
            seed=seed,
            transcript=transcript,
            emotion=emotion,
        )
        # the same settings: these, with the profile already loaded (a batch loads it once)
        return self if changed == self else Settings.checked(**_fields(changed))

    def digest(self) -> str:
        """Of everything that shapes the outputs: the version, every profile value and
        every setting, an emotion track's keys, and the contents of the files the settings
        name (a transcript file, a TextGrid, a rig), so a batch line is redone when any of
        them changes, even in place."""
        from paraface import __version__

        named = {
            option: _contents_digest(getattr(self, option))
            for option in ("transcript", "alignment", "mesh")
        }
        text = json.dumps(
            {
                "version": __version__,
                "profile": asdict(self.loaded_profile),
                "settings": _fields(self),
                "emotion": asdict(self.loaded_emotion) if self.loaded_emotion else None,
                "files": named,
            },
            sort_keys=True,
            default=str,
        )
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def one_recording(self, count: int) -> None:
        """``transcript`` and ``alignment`` belong to one recording."""
        for option in ("transcript", "alignment"):
            if getattr(self, option) is not None and count != 1:
                raise InputError(f"--{option}", f"belongs to one recording, but {count} were given")


def _contents_digest(value: str | None) -> str | None:
    """The SHA-256 of the file ``value`` names, or None where it names none (a transcript
    given as text)."""
    if value is None or not names_a_file(value):
        return None
    try:
        status = Path(value).stat()
        return _file_sha256(str(Path(value).resolve()), status.st_size, status.st_mtime_ns)
    except OSError:
        return None  # the run itself reports the file


@lru_cache(maxsize=64)
def _file_sha256(path: str, size: int, mtime_ns: int) -> str:
    """Read once per version of a file: a batch's every line names the same rig."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _fields(settings: Settings) -> dict[str, Any]:
    return {f.name: getattr(settings, f.name) for f in fields(Settings)}


def _choice(option: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise InputError(option, f"{value!r} is not one of {', '.join(allowed)}")


def check_formats(formats: str | tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """``"all"``, a comma-separated list, or names: each must be a registered format; in
    the registry's order, so the order they were named in is not a setting."""
    names = formats.split(",") if isinstance(formats, str) else list(formats)
    names = [n.strip() for n in names if n.strip()]
    if names == ["all"]:
        return tuple(FORMATS)
    for name in names:
        if name not in FORMATS:
            raise InputError("--formats", f"{name!r} is not one of all, {', '.join(FORMATS)}")
    if not names:
        raise InputError("--formats", "names no format")
    return tuple(name for name in FORMATS if name in names)  # json,bvh is bvh,json


def _absolute_track(given: str) -> str:
    """A track file by its absolute path (a batch worker may run elsewhere); an emotion's
    name as it is."""
    path = track_file(given)
    return given if path is None else str(path.resolve())
