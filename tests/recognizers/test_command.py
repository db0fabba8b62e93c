import numpy as np
import pytest
import soundfile as sf

from soundsync_tui.cli import main
from soundsync_tui.model import load_track

VOLUME = ["--link", "closed=head.closed", "--link", "half=head.open", "--link", "extreme=head.wide"]


@pytest.fixture
def project(tmp_path, hello, keyset_text):
    (tmp_path / "mouth.keyset").write_text(keyset_text)
    sf.write(tmp_path / "hello.wav", hello.samples, hello.rate)
    stereo = np.stack([hello.samples, hello.samples * 0.5], axis=1)
    sf.write(tmp_path / "stereo.flac", stereo, hello.rate)
    (tmp_path / "hello.txt").write_text(hello.text)
    return tmp_path


def test_batch_volume_writes_a_track_per_sound(project, capsys):
    out = project / "tracks"
    rc = main(
        [
            "recognize",
            str(project / "hello.wav"),
            str(project / "stereo.flac"),
            "-r",
            "volume",
            "-k",
            str(project / "mouth.keyset"),
            *VOLUME,
            "-fps",
            "24",
            "--out-dir",
            str(out),
            "-j",
            "2",
        ]
    )
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "[1/2]" in captured.out and "[2/2]" in captured.out
    for name in ("hello", "stereo"):
        track = load_track(out / f"{name}.track")
        assert track.fps == 24
        assert track.sound == {"hello": "hello.wav", "stereo": "stereo.flac"}[name]
        keys = {e.key for e in track.keytrack("head").events}
        assert keys == {"closed", "open", "wide"}
        config = track.recognizers[0]
        assert config.name == "volume" and len(config.links) == 3
        assert not [d for d in track.diagnostics if d.severity == "error"]


def test_dialog_with_text_writes_events_and_marks(project, capsys):
    links = [f"--link={t}=mouth.{t}" for t in "ABCDEFGHX"]
    rc = main(
        [
            "recognize",
            str(project / "hello.wav"),
            "-r",
            "dialog",
            "-k",
            str(project / "mouth.keyset"),
            *links,
            "-fps",
            "24",
            "-o",
            str(project / "d.track"),
        ]
    )
    assert rc == 0, capsys.readouterr().err
    track = load_track(project / "d.track")
    assert "".join(m.char for m in track.marks) == "Hwtiatotls"
    assert len(track.keytrack("mouth").events) > 10


def test_links_and_settings_come_from_the_keyset_file(project, capsys, keyset_text):
    text = keyset_text + (
        "\nbegin recognizer lipsinc\n    link a head open\nend\n"
        "\nbegin recognizer volume\n    set half_db -2\n    set extreme_db -1\n"
        "    link closed head closed\n    link half head open\n    link extreme head wide\nend\n"
    )
    (project / "mouth.keyset").write_text(text)
    args = [
        "recognize",
        str(project / "hello.wav"),
        "-r",
        "volume",
        "-k",
        str(project / "mouth.keyset"),
        "-fps",
        "24",
        "-o",
        str(project / "v.track"),
    ]
    assert main(args) == 0
    assert "recognizer 'lipsinc' is not installed" in capsys.readouterr().err
    strict = load_track(project / "v.track")
    assert strict.recognizers[0].settings == {"half_db": "-2", "extreme_db": "-1"}
    assert main(args + ["--force", "--set", "half_db=-60", "--set", "extreme_db=-50"]) == 0
    loose = load_track(project / "v.track")
    assert loose.recognizers[0].settings == {"half_db": "-60", "extreme_db": "-50"}

    def closed_frames(track):
        events = track.keytrack("head").events
        ends = [e.frame for e in events[1:]] + [80]
        return sum(b - e.frame for e, b in zip(events, ends, strict=True) if e.key == "closed")

    assert closed_frames(strict) > 3 * closed_frames(loose)


def test_missing_links_refuse_and_name_the_targets(project, capsys):
    rc = main(
        [
            "recognize",
            str(project / "hello.wav"),
            "-r",
            "volume",
            "-k",
            str(project / "mouth.keyset"),
            "--link",
            "closed=head.closed",
        ]
    )
    assert rc == 1
    assert "not linked: half, extreme" in capsys.readouterr().err
    assert not (project / "hello.track").exists()


def test_usage_errors(project, capsys):
    base = [str(project / "hello.wav"), "-k", str(project / "mouth.keyset")]
    assert main(["recognize", *base, "-r", "lipsinc"]) == 2
    assert "installed: dialog, onset, phoneme, volume" in capsys.readouterr().err
    assert main(["recognize", *base, "-r", "volume", *VOLUME, "--set", "hold"]) == 2
    assert main(["recognize", *base, "-r", "volume", *VOLUME, "--set", "half_db=9"]) == 2
    assert "between -80 and 0" in capsys.readouterr().err
    assert main(["recognize", *base, "-r", "volume", "--link", "closed:head"]) == 2


def test_a_bad_file_is_reported_and_the_others_still_run(project, capsys):
    (project / "noise.wav").write_bytes(b"RIFF\x00\x00not a wave at all")
    rc = main(
        [
            "recognize",
            str(project / "noise.wav"),
            str(project / "hello.wav"),
            "-r",
            "volume",
            "-k",
            str(project / "mouth.keyset"),
            *VOLUME,
        ]
    )
    captured = capsys.readouterr()
    assert rc == 1
    assert "noise.wav" in captured.err
    assert (project / "hello.track").exists()
    rc = main(
        [
            "recognize",
            str(project / "hello.wav"),
            "-r",
            "volume",
            "-k",
            str(project / "mouth.keyset"),
            *VOLUME,
        ]
    )
    assert rc == 1
    assert "exists (use --force" in capsys.readouterr().err


def test_dialog_without_text_is_an_error_per_file(project, capsys):
    (project / "hello.txt").unlink()
    links = [f"--link={t}=mouth.{t}" for t in "ABCDEFGHX"]
    rc = main(
        [
            "recognize",
            str(project / "hello.wav"),
            "-r",
            "dialog",
            "-k",
            str(project / "mouth.keyset"),
            *links,
        ]
    )
    assert rc == 1
    assert "needs the spoken text" in capsys.readouterr().err


def test_list_shows_recognizers_without_importing_them():
    import subprocess
    import sys

    code = (
        "import sys; from soundsync_tui.cli import main; rc = main(['recognize', '--list']); "
        "print([m for m in sys.modules if m.startswith('soundsync_tui.recognizers.') and "
        "m.rsplit('.', 1)[1] in ('volume', 'phoneme', 'dialog', 'onset')], rc)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    lines = out.stdout.splitlines()
    assert lines[-1] == "[] 0"
    text = "\n".join(lines)
    assert "volume: Loudness" in text
    assert "  targets: closed half extreme" in text
    assert "  targets (shapes=preston): AI E O U etc FV L MBP WQ rest" in text
    assert "  half_db (float -80..0, default -26): loudness" in text
    assert "  shapes (rhubarb|preston, default rhubarb)" in text


def test_sound_recognizer_and_keyset_are_required_without_list(capsys):
    assert main(["recognize", "x.wav", "-k", "k.keyset"]) == 2
    assert "--recognizer is required" in capsys.readouterr().err


def test_sound_names_a_track_cannot_hold_are_refused(project, capsys):
    import shutil

    shutil.copy(project / "hello.wav", project / "my line.wav")
    rc = main(
        [
            "recognize",
            str(project / "my line.wav"),
            "-r",
            "volume",
            "-k",
            str(project / "mouth.keyset"),
            *VOLUME,
        ]
    )
    assert rc == 1
    assert "cannot name this sound" in capsys.readouterr().err
    assert not (project / "my line.track").exists()


def test_a_long_sound_is_read_a_few_seconds_at_a_time(tmp_path, keyset_text, monkeypatch, capsys):
    """Ten minutes of tone bursts and silence: the command decodes them in blocks of
    a few seconds (counted by a wrapped reader), never the whole file at once, and the
    track still follows the bursts."""
    from soundsync_tui.audio.source import SoundSource
    from soundsync_tui.recognizers.request import READ_SECONDS

    rate = 8000
    sound = tmp_path / "long.wav"
    with sf.SoundFile(sound, "w", rate, 1, subtype="PCM_16") as f:
        t = np.arange(rate * 60) / rate
        minute = (0.5 * np.sin(2 * np.pi * 300 * t) * (t % 10 < 2)).astype(np.float32)
        for _ in range(10):
            f.write(minute)  # each 10 s: 2 s of tone, 8 s of silence
    (tmp_path / "mouth.keyset").write_text(keyset_text)
    sizes = []
    original = SoundSource.read

    def read(src, start=0, end=None, dtype="float32"):
        out = original(src, start, end, dtype)
        sizes.append(len(out))
        return out

    monkeypatch.setattr(SoundSource, "read", read)
    args = ["recognize", str(sound), "-r", "volume", "-k", str(tmp_path / "mouth.keyset")]
    assert main([*args, *VOLUME, "-fps", "24"]) == 0, capsys.readouterr().err
    assert "600.0 s of sound" in capsys.readouterr().out
    assert sum(sizes) == rate * 600 and max(sizes) <= READ_SECONDS * rate < rate * 10
    opens = [e.frame for e in load_track(tmp_path / "long.track").keytrack("head").events]
    bursts = sorted({int(f // 240) for f in opens if f % 240 < 60})  # 10 s = 240 frames
    assert bursts == list(range(60))  # every burst opens the mouth
