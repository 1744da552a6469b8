"""`platform-suspension excitation export / info`: output, files, user errors."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from platform_suspension import excitation
from platform_suspension.cli import main
from platform_suspension.cli import excitation as cli_excitation


def _run(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


def test_export_writes_the_requested_record(tmp_path, capsys):
    out = tmp_path / "cabin.csv"
    code, stdout, err = _run(["excitation", "export", str(out), "--seed", "42", "--duration", "12",
                              "--fs", "200"], capsys)
    assert code == 0, err
    assert f"wrote {out}" in stdout and "seed 42" in stdout and "2400 samples at 200 samples/s" in stdout
    expected = excitation.excavator_cabin(42, duration_s=12.0, fs=200.0)
    back = excitation.load(out)
    assert back.fs == 200.0 and back.axes == ("x", "y", "z")
    for a in back.axes:
        np.testing.assert_allclose(back.accelerations[a], expected.accelerations[a], rtol=5.1e-9, atol=1e-15)


def test_export_default_seed_is_the_library_default():
    assert cli_excitation._DEFAULT_SEED == excitation.DEFAULT_SEED


def test_info_of_a_file_prints_rate_duration_and_levels(tmp_path, capsys):
    fs = 400.0
    t = np.arange(int(20 * fs)) / fs
    x = 0.5 * np.sin(2 * np.pi * 2.5 * t)  # displacement amplitude 0.5 / (5 pi)^2 = 2.026 mm
    rec = excitation.from_arrays(fs, x=x, y=0.25 * x, name="sine")
    path = excitation.export_csv(rec, tmp_path / "sine.csv")
    code, stdout, err = _run(["excitation", "info", str(path)], capsys)
    assert code == 0, err
    assert "400 samples/s, 20 s (8000 samples), axes x, y" in stdout
    row = next(line.split() for line in stdout.splitlines() if line.strip().startswith("x "))
    raw_rms, raw_peak, disp_rms, disp_peak = map(float, row[1:5])
    assert raw_rms == pytest.approx(0.5 / np.sqrt(2), abs=1e-4)
    assert raw_peak == pytest.approx(0.5, abs=1e-4)
    assert disp_rms == pytest.approx(1e3 * 0.5 / (5 * np.pi) ** 2 / np.sqrt(2), rel=2e-3)
    assert disp_peak == pytest.approx(1e3 * 0.5 / (5 * np.pi) ** 2, rel=2e-3)


def test_info_without_record_describes_the_embedded_default(capsys):
    code, stdout, err = _run(["excitation", "info"], capsys)
    assert code == 0, err
    assert "400 samples/s, 162 s (64800 samples), axes x, y, z" in stdout
    assert "seed 1320" in stdout
    rec = excitation.excavator_cabin()
    row = next(line.split() for line in stdout.splitlines() if line.strip().startswith("y "))
    assert float(row[1]) == pytest.approx(np.sqrt(np.mean(rec.accelerations["y"] ** 2)), abs=1e-4)
    assert float(row[3]) == pytest.approx(1e3 * np.sqrt(np.mean(rec.axis("y").displacement ** 2)), abs=1e-3)


@pytest.mark.parametrize("argv, fragment", [
    (["excitation", "info", "missing.csv"], "does not exist"),
    (["excitation", "info", "--fs", "100"], "to a record file"),
    (["excitation", "export", "out.txt"], "must end in .csv"),
    (["excitation", "export", "no/such/folder/out.csv"], "does not exist"),
    (["excitation", "export", "out.csv", "--fs", "-5"], "--fs must be a positive"),
    (["excitation", "export", "out.csv", "--duration", "0"], "--duration must be a positive"),
    (["excitation", "export", "out.csv", "--seed", "-1"], "--seed"),
])
def test_user_errors_exit_2_with_one_line(argv, fragment, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, stdout, err = _run(argv, capsys)
    assert code == 2
    assert err.startswith("error: ") and fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not list(Path(tmp_path).glob("*.csv"))


def test_console_script_bad_file_no_traceback(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0,1\n0.0025,oops\n", encoding="utf-8")
    exe = Path(sys.executable).with_name("platform-suspension")
    proc = subprocess.run([str(exe), "excitation", "info", str(bad)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: ") and "'oops'" in proc.stderr and "line 3" in proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
