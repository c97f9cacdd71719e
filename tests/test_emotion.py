"""Emotion the user sets: FACS prototypes on the face, blended over time, lip sync kept,
the behaviour scaled, offline as live, from the CLI, the API and a batch manifest."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import EXAMPLE, EXAMPLE_TEXT, RATE, behaviors_of, streamed

from paraface.api import analyze, animate
from paraface.audio import from_array, load
from paraface.behavior.expressions import ACTION_UNITS, PROTOTYPES, prototype
from paraface.channels import EMOTIONS, FACE_CHANNELS, LIDS
from paraface.emotion_track import EmotionKey, EmotionTrack, parse_emotion
from paraface.errors import InputError
from paraface.profile import load_profile
from paraface.stream.engine import StreamEngine

FPS = 100.0
ONSET = load_profile("neutral").emotion.onset_s


@pytest.fixture(scope="module")
def signal():
    return load(EXAMPLE)


@pytest.fixture(scope="module")
def rest(signal):
    return animate(signal, phones="spectral", fps=FPS)


def channel(performance, name: str, t: float) -> float:
    return float(performance.animation.channels[name][round(t * FPS)])


def write_track(path, rows) -> str:
    path.write_text("time_s,emotion,intensity\n" + "".join(f"{t},{e},{i}\n" for t, e, i in rows))
    return str(path)


@pytest.mark.parametrize("emotion", EMOTIONS)
def test_each_emotion_moves_its_action_units_and_returns_to_rest(emotion, signal, rest, tmp_path):
    """From 1.0 s to 2.5 s at full intensity: its own shapes (those no other rule drives)
    reach the prototype within 2 %, shapes of other units stay as without emotion, and
    once the change back has run every channel is back to the emotionless curves (the lids
    too, but for the blinks: the emotion changed their rate, so later ones fall elsewhere)."""
    track = write_track(
        tmp_path / "t.csv", [(0, "neutral", 0), (1.0, emotion, 1), (2.5, "neutral", 0)]
    )
    shown = animate(signal, phones="spectral", fps=FPS, emotion=track)
    wanted = prototype(emotion)
    for name in FACE_CHANNELS:
        expected = wanted.get(name, 0.0)
        assert channel(shown, name, 2.2) == pytest.approx(expected, abs=0.02 * max(expected, 0.05))
        assert channel(shown, name, 0.5) == 0.0
    assert channel(shown, f"emotion_{emotion}", 2.2) == pytest.approx(1.0)
    others = [e for e in EMOTIONS if e != emotion]
    assert all(channel(shown, f"emotion_{e}", 2.2) == 0.0 for e in others)
    settled = shown.animation.times_s >= 2.5 + ONSET + 0.01
    for name, values in shown.animation.channels.items():
        if name in LIDS:
            continue
        np.testing.assert_allclose(
            values[settled], rest.animation.channels[name][settled], atol=1e-9, err_msg=name
        )


def test_the_prototypes_follow_facs():
    """happy = AU6 + AU12, sad = AU1 + AU4 + AU15, disgust = AU9 + AU10 (the issue's and
    the FACS manual's prototypes), and each unit drives the shapes its muscle moves."""
    assert {6, 12} <= set(PROTOTYPES["happy"])
    assert {1, 4, 15} <= set(PROTOTYPES["sad"])
    assert {9, 10} <= set(PROTOTYPES["disgusted"])
    assert {1, 2, 5, 26} <= set(PROTOTYPES["surprised"])
    happy, sad = prototype("happy"), prototype("sad")
    assert happy["cheekSquintLeft"] > 0.5 and happy["mouthSmileLeft"] > 0.5
    assert happy["eyeSquintLeft"] > 0
    assert sad["brow_inner_raise"] > 0.5 and sad["mouthFrownLeft"] > 0.3
    assert sad["head_pitch"] < 0  # AU54, head down
    assert "mouthSmileLeft" not in sad and "mouthFrownLeft" not in happy
    assert ACTION_UNITS[12] == {"mouthSmileLeft": 1.0, "mouthSmileRight": 1.0}


@pytest.fixture(scope="module")
def aligned(signal):
    """The example force-aligned: its one bilabial, the /p/ of 'superlative'."""
    return animate(signal, transcript=EXAMPLE_TEXT, fps=FPS)


@pytest.mark.parametrize("emotion", ["surprised", "disgusted", "happy", "afraid"])
def test_an_emotion_keeps_the_lips_closed_on_bilabials(emotion, signal, aligned):
    """Surprise drops the jaw (AU26), disgust raises the upper lip (AU10), fear stretches
    the lips, a smile pulls the corners: inside the closure of /p/ the jaw and the lips
    are exactly as without emotion, and the lips meet."""
    shown = animate(signal, transcript=EXAMPLE_TEXT, fps=FPS, emotion=f"{emotion}:1")
    (p,) = [x for x in aligned.analysis.phones if x.label == "P"]
    middle = round((p.start_s + p.end_s) / 2 * FPS)
    closed = slice(middle - 1, middle + 2)
    parting = ["jaw_open", "mouthClose", "mouthUpperUpLeft", "mouthLowerDownLeft", "mouthFunnel"]
    for name in parting:
        np.testing.assert_allclose(
            shown.animation.channels[name][closed],
            aligned.animation.channels[name][closed],
            atol=1e-12,
            err_msg=name,
        )
    assert aligned.animation.channels["mouthClose"][middle] > 0.0
    elsewhere = round((p.end_s + 0.3) * FPS)
    if emotion in ("surprised", "disgusted"):  # away from the closure the expression shows
        name = "jaw_open" if emotion == "surprised" else "mouthUpperUpLeft"
        assert (
            shown.animation.channels[name][elsewhere]
            > aligned.animation.channels[name][elsewhere] + 0.05
        )


def test_on_a_closures_eased_edge_the_lips_close_over_the_emotions_jaw_drop(signal):
    """Where P, B or M holds the lips by w (0 < w < 1), surprise's jaw drop passes by 1 - w
    and the lips close over it by w too: it parts them by (1 - w)^2 of its drop, as the
    lips meet over the speech jaw. Recognised phones, 30 fps: frames fall on the edges."""
    from paraface.synthesis.coarticulation import coarticulate

    plain = animate(signal, fps=30)
    shown = animate(signal, fps=30, emotion="surprised:0.8")
    times = np.arange(len(plain.animation.channels["jaw_open"])) / 30
    visemes = [b for b in plain.schedule if b.layer == "coarticulate"]
    _, held = coarticulate(visemes, times, load_profile("neutral").lipsync)
    a, b = plain.animation.channels, shown.animation.channels
    drop = b["jaw_open"] - a["jaw_open"]
    parted = (b["jaw_open"] - b["mouthClose"]) - (a["jaw_open"] - a["mouthClose"])
    edge = (held > 0.01) & (held < 0.99) & (drop > 1e-4)
    assert edge.sum() >= 2
    np.testing.assert_allclose(parted[edge], drop[edge] * (1.0 - held[edge]), atol=1e-9)


def test_two_emotions_blend_without_a_jump(signal, tmp_path):
    """happy, then angry at 2.0 s: every channel changes by at most the smoothstep's
    steepest slope (1.5 / onset) times the largest target change per frame."""
    track = write_track(tmp_path / "t.csv", [(0, "happy", 0.9), (2.0, "angry", 0.8)])
    shown = animate(signal, phones="spectral", fps=FPS, emotion=track)
    step = 1.5 / ONSET / FPS
    for name in (*FACE_CHANNELS, "emotion_happy", "emotion_angry", "brow_lower_left"):
        values = shown.animation.channels[name]
        change = max(abs(prototype("happy").get(name, 0)), abs(prototype("angry").get(name, 0)))
        if name.startswith("emotion_"):
            change = 1.0
        jumps = np.abs(np.diff(values[150:300]))
        assert jumps.max() <= step * change + 1e-9 + (0.05 if name == "brow_lower_left" else 0)
    assert channel(shown, "emotion_happy", 1.9) == pytest.approx(0.9)
    assert channel(shown, "emotion_angry", 2.0 + ONSET + 0.02) == pytest.approx(0.8)
    assert channel(shown, "emotion_happy", 2.0 + ONSET + 0.02) == 0.0


def test_a_track_blends_from_where_the_last_change_had_got_to():
    """A change that comes before the last has finished starts from where it had got."""
    track = EmotionTrack(
        (EmotionKey(0.0, "neutral", 0.0), EmotionKey(1.0, "sad", 1.0), EmotionKey(1.25, "happy", 1))
    )
    times = np.arange(0, 3, 0.01)
    w = track.weights(times, 0.5)
    assert w["sad"][100] == 0.0 and w["sad"][125] == pytest.approx(0.5)  # halfway at 1.25
    assert np.abs(np.diff(w["sad"])).max() < 0.04
    assert w["sad"][200] == 0.0 and w["happy"][200] == 1.0


@pytest.fixture(scope="module")
def long_signal(signal):
    """The example six times over with pauses: blinks, nods and the head's motion."""
    gap = np.zeros(int(0.6 * RATE), dtype=np.float32)
    parts = [np.concatenate([signal.samples, gap]) for _ in range(6)]
    return from_array(np.concatenate(parts), sample_rate=RATE, name="six")


def paraface_pauses(signal) -> int:
    return len(analyze(signal, phones="spectral").pauses)


def figures(performance) -> dict[str, float]:
    c = performance.animation.channels
    blinks = len(behaviors_of(performance, "blink", "involuntary"))
    brows = [
        b.targets["brow_raise_left"] for b in behaviors_of(performance, "brow_raise", "accent")
    ]
    return {
        "head": float(np.mean([np.std(c[a]) for a in ("head_pitch", "head_yaw", "head_roll")])),
        "blinks": blinks,
        "brows": float(np.mean(brows)) if brows else 0.0,
    }


def test_an_emotion_scales_the_behaviour_in_the_documented_direction(long_signal):
    """docs/emotion.md: sadness stills the head, anger moves it more; surprise raises the
    brows higher."""
    base = figures(animate(long_signal, phones="spectral"))
    sad = figures(animate(long_signal, phones="spectral", emotion="sad:1"))
    angry = figures(animate(long_signal, phones="spectral", emotion="angry:1"))
    surprised = figures(animate(long_signal, phones="spectral", emotion="surprised:1"))
    assert sad["head"] < 0.8 * base["head"] < angry["head"] / 1.2 * 0.8
    assert base["brows"] > 0 and surprised["brows"] == pytest.approx(1.5 * base["brows"], rel=0.2)


def test_fear_blinks_more_often_and_surprise_less(signal):
    """The blink clock's rate times 1.4 and 0.6. On 27 s of speech without a pause (the
    example's speech nine times over), where only the clock blinks, the same seed draws the
    same intervals, divided by the factor: the counts can only keep that order."""
    speech = signal.samples[round(0.36 * RATE) : round(3.32 * RATE)]
    joined = from_array(np.tile(speech, 9), sample_rate=RATE, name="joined")
    counts = {
        emotion: figures(animate(joined, phones="spectral", emotion=emotion))["blinks"]
        for emotion in (None, "afraid:1", "surprised:1")
    }
    assert paraface_pauses(joined) == 0
    assert counts["afraid:1"] > counts[None] > counts["surprised:1"] > 0


def test_the_paper_preset_shows_an_emotion_but_keeps_its_rules(long_signal):
    """albrecht2002 with an emotion: the shapes appear, nods, blinks and the head as without."""
    plain = animate(long_signal, phones="spectral", profile="albrecht2002")
    happy = animate(long_signal, phones="spectral", profile="albrecht2002", emotion="happy:1")
    assert happy.animation.channels["mouthSmileLeft"].min() > 0.5
    for name in ("head_pitch", "head_yaw", "lid_close_left", "brow_raise_left"):
        np.testing.assert_array_equal(
            happy.animation.channels[name], plain.animation.channels[name], err_msg=name
        )


def test_the_live_mode_shows_the_same_emotion(signal, tmp_path):
    """Live, the track's weights and shapes are those of the offline curves at every frame."""
    track = write_track(tmp_path / "t.csv", [(0, "neutral", 0), (1.0, "sad", 0.7)])
    profile = load_profile("neutral")
    _, frames = streamed(signal.samples, profile, emotion=parse_emotion(track))
    offline = animate(signal, phones="spectral", fps=profile.stream.fps, emotion=track)
    for name in ("emotion_sad", "brow_inner_raise", "mouthFrownLeft"):
        live = np.array([f.channels[name] for f in frames])
        n = min(live.size, offline.animation.channels[name].size)
        np.testing.assert_allclose(live[:n], offline.animation.channels[name][:n], atol=1e-9)
    assert frames[-1].channels["brow_inner_raise"] == pytest.approx(
        0.7 * prototype("sad")["brow_inner_raise"]
    )


@pytest.mark.parametrize(
    ("given", "problem"),
    [
        ("happpy:0.5", "'happpy:0.5' is neither an emotion"),
        ("happy:", "give an intensity after the colon"),
        ("happy:1.5", "intensity 1.5 is not in 0..1"),
        ("happy:lots", "intensity 'lots' is not a number"),
        ("missing.csv", "no such emotion track"),
    ],
)
def test_a_bad_emotion_is_one_line_and_status_2(given, problem, tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "paraface", "animate", str(EXAMPLE), "-o", str(tmp_path / "out"),
         "--phones", "spectral", "--emotion", given],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )  # fmt: skip
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and problem in run.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


@pytest.mark.parametrize(
    ("text", "suffix", "problem"),
    [
        ("time_s,emotion,intensity\n1,sad,0.5\n0.5,happy,1\n", ".csv", "line 3: keys must be in"),
        ("time,emotion\n0,sad\n", ".csv", "needs the columns time_s, emotion, intensity"),
        ('[{"time_s": 0, "emotion": "sad"}]', ".json", "key 0 needs the fields"),
        ("{not json", ".json", "not valid JSON"),
        ("time_s,emotion,intensity\n", ".csv", "holds no emotion keys"),
        ("time_s,emotion,intensity\n-1,sad,0.5\n", ".csv", "time -1 is before the start"),
    ],
)  # fmt: skip
def test_a_bad_track_file_names_the_file_and_the_problem(text, suffix, problem, tmp_path):
    path = tmp_path / f"track{suffix}"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        parse_emotion(path)
    assert problem in str(caught.value) and str(path) in str(caught.value)


def test_a_json_track_equals_the_csv_track(tmp_path):
    rows = [(0, "neutral", 0), (1.5, "happy", 0.6), (3, "sad", 0.4)]
    csv_track = parse_emotion(write_track(tmp_path / "t.csv", rows))
    keys = [{"time_s": t, "emotion": e, "intensity": i} for t, e, i in rows]
    (tmp_path / "t.json").write_text(json.dumps({"keys": keys}))
    assert parse_emotion(tmp_path / "t.json") == csv_track
    assert parse_emotion("sad") == EmotionTrack((EmotionKey(0.0, "sad", 1.0),))


def test_a_batch_manifest_gives_each_line_its_emotion(tmp_path):
    """A manifest's emotion column: one line happy, one a track file next to it, one none."""
    from paraface.batch import batch

    write_track(tmp_path / "track.csv", [(0, "neutral", 0), (1, "angry", 1)])
    manifest = tmp_path / "lines.csv"
    for name in ("x.wav", "y.wav"):
        (tmp_path / name).write_bytes(EXAMPLE.read_bytes())
    manifest.write_text(f"path,emotion\n{EXAMPLE},happy:0.5\nx.wav,track.csv\ny.wav,\n")
    out = tmp_path / "out"
    report = batch([manifest], output_dir=out, phones="spectral", jobs=1)
    assert not report.failures
    data = {
        n: json.loads((out / f"{n}.animation.json").read_text()) for n in ("arctic_a0007", "x", "y")
    }
    assert max(data["arctic_a0007"]["channels"]["emotion_happy"]) == pytest.approx(0.5)
    assert max(data["x"]["channels"]["emotion_angry"]) == pytest.approx(1.0)
    assert max(data["x"]["channels"]["emotion_angry"][:25]) == 0.0
    assert not any(v for e in EMOTIONS for v in data["y"]["channels"][f"emotion_{e}"])


def test_the_same_emotion_gives_the_same_bytes(signal):
    one = animate(signal, phones="spectral", emotion="afraid:0.6").to_json()
    two = animate(signal, phones="spectral", emotion="afraid:0.6").to_json()
    assert one == two


@pytest.mark.parametrize("emotion", ["happy", "surprised", "afraid"])
def test_an_emotion_at_rest_is_its_vrm_preset_not_a_vowel(emotion):
    """A smile, a stretch or a dropped jaw at rest show as the emotion's preset (or the
    ARKit shapes), not again as an I or an A; speech on top still opens the vowels."""
    from paraface.export.arkit import BLENDSHAPES, ROTATIONS
    from paraface.export.vrm import vrm_expressions

    rest = dict.fromkeys((*BLENDSHAPES, *ROTATIONS), 0.0)
    face = dict(rest)
    for name, value in prototype(emotion).items():
        face["jawOpen" if name == "jaw_open" else name] = value
    felt = {e: float(e == emotion) for e in EMOTIONS}
    vowels = ("aa", "ih", "ou", "ee", "oh")
    shown = vrm_expressions(face, "vrm1", felt)
    assert all(shown[v] == 0.0 for v in vowels)
    speaking = dict(face, jawOpen=face["jawOpen"] + 0.5)
    assert vrm_expressions(speaking, "vrm1", felt)["aa"] > 0.3


def test_keys_at_one_time_the_last_counts_and_a_track_may_outrun_the_recording(signal):
    """Two keys at 0: the second is the emotion from the start. Keys after the recording's
    end change nothing in it and make no behaviour past it."""
    track = EmotionTrack(
        (EmotionKey(0.0, "happy", 1.0), EmotionKey(0.0, "sad", 0.5), EmotionKey(60.0, "angry", 1))
    )
    assert track.weights(np.array([0.0]), ONSET)["sad"][0] == 0.5
    shown = animate(signal, phones="spectral", fps=FPS, emotion=track)
    (expression,) = behaviors_of(shown, "expression")
    assert expression.cause == "sad" and expression.end_s == shown.analysis.duration_s
    assert shown.animation.channels["emotion_sad"].min() == 0.5
    assert not shown.animation.channels["emotion_happy"].any()


def test_a_long_track_is_a_few_points_per_key():
    """An hour of keys every 4 s: the weights are kept at breakpoints (the changes, every
    10 ms for 0.5 s), not per frame, so the live mode holds them in a few MB."""
    keys = tuple(EmotionKey(4.0 * k, EMOTIONS[k % 6], 0.8) for k in range(900))
    times, _ = EmotionTrack(keys).breakpoints(ONSET)
    assert times.size <= 900 * (ONSET / 0.01 + 2)
    assert np.all(np.diff(times) > 0)
    far = EmotionTrack((EmotionKey(0.0, "happy", 1.0), EmotionKey(1e9, "sad", 1.0)))
    assert far.breakpoints(ONSET)[0].size <= 60


def test_the_live_mode_takes_a_track_with_a_key_far_ahead(signal):
    profile = load_profile("neutral")
    far = parse_emotion("happy:0.4")
    far = EmotionTrack((*far.keys, EmotionKey(1e9, "sad", 1.0)))
    _, frames = streamed(signal.samples[: RATE // 2], profile, emotion=far)
    assert frames[-1].channels["emotion_happy"] == pytest.approx(0.4)


def test_arousal_scales_the_head_and_the_brows(long_signal):
    """The voice's arousal (analysis.arousal) scales the head's motion by 1 + 0.3 a: the
    same analysis with its arousal set to +1 and to -1 moves the head 1.3 and 0.7 times."""
    import dataclasses

    from paraface.performance import perform

    profile = load_profile("neutral")
    analysis = animate(long_signal, phones="spectral").analysis
    n = analysis.n_frames
    runs = {
        a: perform(dataclasses.replace(analysis, arousal=np.full(n, a)), profile)
        for a in (-1.0, 0.0, 1.0)
    }
    motion = {a: behaviors_of(p, "head_motion")[0] for a, p in runs.items()}
    base = motion[0.0].curve.values["head_yaw"]
    for a, gain in ((1.0, 1.3), (-1.0, 0.7)):
        np.testing.assert_allclose(motion[a].curve.values["head_yaw"], gain * base, rtol=1e-12)
        brows = [b.amplitude for b in behaviors_of(runs[a], "brow_raise", "accent")]
        plain = [b.amplitude for b in behaviors_of(runs[0.0], "brow_raise", "accent")]
        np.testing.assert_allclose(brows, np.multiply(plain, gain), rtol=1e-9)
    paper = load_profile("albrecht2002")
    lifted = perform(dataclasses.replace(analysis, arousal=np.full(n, 1.0)), paper)
    assert lifted.to_json() == perform(analysis, paper).to_json()  # the paper: no arousal


def test_the_lick_parts_the_lips_runs_the_tip_along_them_and_presses_after(long_signal):
    """In order: the lips part, the tongue tip reaches the lip line (0.3), goes to the own
    right corner and then the left, withdraws, and the lips press; albrecht2002 keeps the
    paper's single pass of the tongue."""
    shown = animate(
        long_signal, phones="spectral", fps=FPS, overrides={"moistening.mean_interval_s": 4}
    )
    lick = behaviors_of(shown, "lip_moisten")[0]
    c, t = shown.animation.channels, shown.animation.times_s
    inside = (t >= lick.start_s) & (t <= lick.end_s + 0.05)

    def peak(name: str) -> float:
        return float(t[inside][np.argmax(c[name][inside])])

    assert c["tongue_out"][inside].max() == pytest.approx(0.3, abs=0.01)
    assert peak("mouthLowerDownLeft") < peak("tongue_right") < peak("tongue_left")
    assert peak("tongue_left") < peak("mouthRollLower")
    assert c["mouthPressLeft"][inside].max() > 0.4
    paper = animate(long_signal, phones="spectral", profile="albrecht2002", fps=FPS)
    (one, *_) = behaviors_of(paper, "lip_moisten")
    assert one.layer == "track" and set(one.targets) == {"tongue_out"}


def test_the_thinking_frown_tightens_the_lids_and_presses_the_lips(long_signal):
    profile = load_profile("neutral").thinking
    shown = animate(long_signal, phones="spectral", overrides={"thinking.up_probability": 0})
    frowns = behaviors_of(shown, "brow_lower", "thinking")
    assert frowns
    for b in frowns:
        assert b.targets["eyeSquintLeft"] == pytest.approx(profile.down_squint * b.gain, rel=1e-6)
        assert b.targets["mouthPressLeft"] > 0


def test_effort_tightens_the_face_on_loud_prominent_accents_only(signal):
    """A +8 st accent said 6 dB louder than the rest gets effort; the same accent at the
    speaker's usual level, and the paper preset, do not."""
    from paraface.analysis import analyze_signal
    from paraface.behavior.effort import loud_accents

    profile = load_profile("neutral")
    analysis = analyze_signal(signal, profile, phones="spectral")
    times = loud_accents(analysis, profile.effort)
    for t in times:
        e = min(analysis.extrema, key=lambda x: abs(x.time_s - t))
        assert (
            e.kind == "max" and e.prominent and e.prominence_st >= profile.effort.min_prominence_st
        )
    quiet = dataclasses_replace_power(analysis, -20.0, times)
    assert not loud_accents(quiet, profile.effort)
    made = animate(signal, phones="spectral")
    assert len(behaviors_of(made, "effort")) == len(times)
    paper = animate(signal, phones="spectral", profile="albrecht2002")
    assert not behaviors_of(paper, "effort")


def dataclasses_replace_power(analysis, db: float, times: list[float]):
    """The analysis with the power near ``times`` lowered by ``db``."""
    import dataclasses

    power = analysis.loudness.power_db.copy()
    for t in times:
        k = round(t / 0.01)
        power[max(k - 6, 0) : k + 7] += db
    return dataclasses.replace(
        analysis, loudness=dataclasses.replace(analysis.loudness, power_db=power)
    )


def test_a_bad_emotion_in_a_manifest_fails_its_line_alone(tmp_path):
    """The line is reported by the manifest's name and line, and the other lines are made."""
    from paraface.batch import batch

    (tmp_path / "x.wav").write_bytes(EXAMPLE.read_bytes())
    (tmp_path / "y.wav").write_bytes(EXAMPLE.read_bytes())
    manifest = tmp_path / "lines.csv"
    manifest.write_text("path,emotion\nx.wav,joy:0.5\ny.wav,sad:0.5\n")
    report = batch([manifest], output_dir=tmp_path / "out", phones="spectral", jobs=1)
    ((source, message),) = report.failures
    assert f"{manifest}:2" in source and "'joy:0.5' is neither an emotion" in message
    assert (tmp_path / "out" / "y.animation.json").exists()
    assert not (tmp_path / "out" / "x.animation.json").exists()


def test_a_spreadsheets_csv_with_a_byte_order_mark_reads(tmp_path):
    path = tmp_path / "track.csv"
    path.write_bytes("time_s,emotion,intensity\n0,sad,0.5\n".encode("utf-8-sig"))
    assert parse_emotion(path) == EmotionTrack((EmotionKey(0.0, "sad", 0.5),))
    short = tmp_path / "short.csv"
    short.write_text("time_s,emotion,intensity\n0,sad\n")
    with pytest.raises(InputError, match="line 2: needs the fields"):
        parse_emotion(short)


def test_a_live_track_of_many_changes_is_one_expression_per_emotion(signal):
    """A thousand keys: the live engine composes six expressions, whatever the track's
    length, and each frame shows the weight the keys give."""
    keys = tuple(EmotionKey(0.5 * k, EMOTIONS[k % 6], 0.7) for k in range(1000))
    track = EmotionTrack(keys)
    engine, frames = streamed(signal.samples[: RATE * 2], load_profile("neutral"), emotion=track)
    assert sum(b.kind == "expression" for b in engine.behaviors) == len(EMOTIONS)
    expected = track.weights(np.array([f.time_s for f in frames]), ONSET)
    for emotion in EMOTIONS:
        live = np.array([f.channels[f"emotion_{emotion}"] for f in frames])
        np.testing.assert_allclose(live, expected[emotion], atol=1e-9)


def test_the_live_mode_makes_effort_where_offline_does():
    """The LibriVox read: offline tightens the face on two loud accents (19.4 and 21.2 s);
    live, by the same rule on the accents as heard and the history's loud level, within
    0.2 s of at least one of them and at most one more often; the paper preset never."""
    from test_arousal import _librivox

    samples = _librivox()
    signal = from_array(samples, sample_rate=RATE, name="read")
    offline = [b.stroke_s for b in behaviors_of(animate(signal, phones="spectral"), "effort")]
    engine, _ = streamed(samples, load_profile("neutral"))
    live = [b.start_s for b in engine.behaviors if b.kind == "effort"]
    assert offline and live
    assert any(abs(a - b) <= 0.2 for a in live for b in offline)
    assert len(live) <= len(offline) + 1
    paper, _ = streamed(samples, load_profile("albrecht2002"))
    assert not any(b.kind == "effort" for b in paper.behaviors)


def test_the_live_mode_hears_the_arousal_rise():
    """The example's resynthesis in four parts, each 2 st higher, louder by 3 dB and faster
    than the one before: the live estimate (the offline one over the history) read at the
    end of each part rises part by part, and the head's live factor with it."""
    from conftest import world
    from test_arousal import _joined, _steps

    signal, spans = _joined(world(), _steps(level_st=2.0, gain_db=3.0, faster=0.15), 1)
    engine = StreamEngine(load_profile("neutral"))
    read = []
    ends = iter(end for _, end in spans)
    end = next(ends)
    for start in range(0, signal.samples.size, 160):
        engine.push(signal.samples[start : start + 160])
        if start / RATE >= end:
            read.append((engine.arousal, engine.factor("head")))
            end = next(ends, np.inf)
    arousal, head = np.array(read).T
    assert len(read) >= 3
    assert np.all(np.diff(arousal) > 0.1), arousal
    assert np.all(np.diff(head) > 0), head
