"""`evaluate` and `excitation info` on users' records: window, columns, --out, messages."""

import json
import subprocess
import sys

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.cli.options import load_record_from_options

PNG = b"\x89PNG\r\n\x1a\n"


def _run(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


@pytest.fixture
def tram_file(measured_arrays, write_headerless):
    _, acc = measured_arrays(fs=500.0, duration_s=40.0)
    return write_headerless([acc["x"], acc["y"], acc["z"]], name="tram.txt"), acc


def test_evaluate_headerless_record_with_window_and_json(tram_file, tmp_path, capsys):
    path, acc = tram_file
    out_json = tmp_path / "e.json"
    code, out, err = _run(["evaluate", str(path), "--columns", "x,y,z", "--fs", "500", "--start", "5",
                           "--duration", "30", "--json", str(out_json)], capsys)
    assert code == 0, err
    assert "window 5-35 s (30 s)" in out and "mean and linear trend removed" in out
    data = json.loads(out_json.read_text())
    assert data["window_start_s"] == 5.0 and data["window_duration_s"] == 30.0 and data["duration_s"] == 40.0
    z = acc["z"][2500:17500]
    assert data["axes"]["z"]["mean_removed_m_s2"] == pytest.approx(np.mean(z), abs=1e-6)
    assert data["axes"]["z"]["mean_removed_m_s2"] == pytest.approx(9.81, abs=0.05)
    assert "note:" not in out


def test_evaluate_headerless_without_columns_names_the_options(tram_file, capsys):
    path, _ = tram_file
    code, _, err = _run(["evaluate", str(path)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--columns x,y,z" in err and "--fs" in err


def test_evaluate_out_dir_writes_json_and_pictures(tram_file, tmp_path, capsys, monkeypatch):
    path, _ = tram_file
    out_dir = tmp_path / "run"
    argv = ["evaluate", str(path), "--columns", "x y z", "--fs", "500", "--out", str(out_dir)]
    code, out, err = _run(argv, capsys)
    assert code == 0, err
    assert json.loads((out_dir / "evaluation.json").read_text())["fs"] == 500.0
    for name in ("psd.png", "running_rms.png"):
        assert (out_dir / name).read_bytes()[:8] == PNG
    # A second run replaces the first: its pictures (here stand-ins, the real ones are checked
    # above) are what the folder then holds.
    from platform_suspension.report import figures

    monkeypatch.setattr(figures, "save_figure", lambda fig, target: target.write_bytes(b"second run"))
    code, _, err = _run(argv, capsys)
    assert code == 0, err
    for name in ("psd.png", "running_rms.png"):
        assert (out_dir / name).read_bytes() == b"second run"
    assert json.loads((out_dir / "evaluation.json").read_text())["fs"] == 500.0
    monkeypatch.undo()
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    (theirs / "notes.txt").write_text("keep me")
    code, _, err = _run(argv[:-1] + [str(theirs)], capsys)
    assert code == 2 and "already holds other files" in err
    assert (theirs / "notes.txt").read_text() == "keep me"


def test_outputs_under_a_file_are_refused_before_any_work(tram_file, tmp_path, capsys):
    path, _ = tram_file
    blocker = tmp_path / "plain.txt"
    blocker.write_text("x")
    for argv in (["evaluate", "--json", str(blocker / "e.json")],
                 ["evaluate", "--out", str(blocker / "run")],
                 ["excitation", "export", str(blocker / "r.csv")]):
        code, _, err = _run(argv, capsys)
        assert code == 2 and "is a file, not a folder" in err, argv
        assert len(err.strip().splitlines()) == 1


def test_excitation_info_window_and_columns(tram_file, capsys):
    path, _ = tram_file
    code, out, err = _run(["excitation", "info", str(path), "--columns", "x,y,z", "--fs", "500",
                           "--start", "4", "--duration", "30"], capsys)
    assert code == 0, err
    assert "window shown: 4-34 s (30 s)" in out and "default simulation window of this record: 4-36 s" in out
    code, _, err = _run(["excitation", "info", "--columns", "x,y,z"], capsys)
    assert code == 2 and "--columns applies to a record file" in err


def test_messages_name_only_existing_options(capsys):
    # Every option a message tells the user to pass exists on the command that printed it.
    from platform_suspension.cli.evaluate import evaluate
    from platform_suspension.cli.excitation import info

    for command in (evaluate, info):
        names = {opt for p in command.params for opt in getattr(p, "opts", [])}
        assert {"--fs", "--units", "--columns", "--start", "--duration"} <= names
    code, _, err = _run(["evaluate", "--start", "-1"], capsys)
    assert code == 2 and "--start" in err
    code, _, err = _run(["evaluate", "--duration", "500"], capsys)
    assert code == 2 and "162 s long" in err


def test_band_limit_warning_is_one_line_without_traceback(measured_arrays, write_headerless):
    _, acc = measured_arrays(fs=100.0, duration_s=20.0)
    path = write_headerless([acc["x"], acc["z"]], name="slow.txt")
    result = subprocess.run(
        [sys.executable, "-c", "from platform_suspension.cli import main; main()", "evaluate", str(path),
         "--columns", "x,z", "--fs", "100"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr and "Warning" not in result.stderr
    notes = [line for line in result.stdout.splitlines() if line.startswith("note:") and "6.3.3" not in line]
    assert notes and all("omits content above 50 Hz" in n for n in notes)


def test_load_record_from_options_default_record():
    rec, label = load_record_from_options(None)
    assert rec.fs == 400.0 and "excavator_cabin" in label
