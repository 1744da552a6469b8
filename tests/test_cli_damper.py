"""`platform-suspension damper` (cli/damper.py), run through its click group."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from platform_suspension.cli.damper import damper
from platform_suspension.models import load_parameter_set

SHARED_RECORD = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "sd1000_white_noise_test.csv"


def _small_record(tmp_path, n=1500, fs=1000.0):
    from test_identification_fit import synthetic_test

    test, _ = synthetic_test(duration=(n - 1) / fs, fs=fs)
    return _write_record(tmp_path / "small.csv", test), test


def _write_record(path, test):
    lines = ["# a synthetic damper test", "time_s,displacement [mm],velocity_m_s,command_V,force [kN]"]
    lines += [f"{t:.6f},{1e3 * x:.9g},{v:.9g},{c:g},{f / 1e3:.9g}" for t, x, v, c, f in
              zip(test.time, test.displacement, test.velocity, test.command, test.force)]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(autouse=True)
def _tests_on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(Path(__file__).parent))


def test_predict_writes_force_on_the_records_time_base(tmp_path):
    record, test = _small_record(tmp_path)
    out, js = tmp_path / "pred.csv", tmp_path / "pred.json"
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(out), "--json", str(js)])
    assert res.exit_code == 0, res.output
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert open(out).readline().strip() == "time_s,force_N"
    assert np.allclose(data[:, 0], test.time)
    doc = json.loads(js.read_text())
    assert doc["parameter_set"] == "spencer_1997_sd1000" and doc["record"] == str(record)
    # The synthetic record was made by this set plus 5 % noise.
    assert doc["normalised_rms_error"] == pytest.approx(0.05, abs=0.01)
    err = np.sqrt(np.mean((data[:, 1] - test.force) ** 2))
    assert doc["rms_force_error_N"] == pytest.approx(err, rel=1e-6)


@pytest.mark.skipif(not SHARED_RECORD.is_file(), reason=f"shared SD-1000 test record not found at {SHARED_RECORD}")
def test_predict_on_the_shared_record(tmp_path):
    out, js = tmp_path / "pred.csv", tmp_path / "pred.json"
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(SHARED_RECORD), "--out", str(out),
                                      "--json", str(js)])
    assert res.exit_code == 0, res.output
    assert 0.22 < json.loads(js.read_text())["normalised_rms_error"] < 0.26


@pytest.fixture(scope="module")
def identified(tmp_path_factory):
    """One `damper identify` run for the tests of its outputs: bounds 2 % either side of a perturbed
    start (the perturbed truth lies outside them for several coefficients), with --json and a
    --figures folder that does not exist yet (created by the command, as the README's `--figures
    fit`). Returns the folder of its files and the run's result; its tests share an xdist group."""
    tmp = tmp_path_factory.mktemp("identify")
    with pytest.MonkeyPatch.context() as mp:
        mp.syspath_prepend(str(Path(__file__).parent))
        record, _ = _small_record(tmp, n=1200)
        start = _perturbed(tmp)
    res = CliRunner().invoke(damper, ["identify", str(record), "--out", str(tmp / "fitted.toml"), "--maxiter", "2",
                                      "--popsize", "2", "--seed", "3", "--no-delay", "--span", "1.02",
                                      "--json", str(tmp / "fit.json"), "--start-from", str(start),
                                      "--figures", str(tmp / "figs")])
    return tmp, res


@pytest.mark.xdist_group("damper-identify")
def test_identify_writes_a_loadable_set_and_figures(identified):
    tmp, res = identified
    assert res.exit_code == 0, res.output
    pset = load_parameter_set(tmp / "fitted.toml")
    assert pset.status == "identified"
    assert pset.identification["seed"] == 3
    assert "damper identify" in pset.identification["command"]
    assert {e["role"] for e in pset.identification["errors"]} == {"training", "validation"}
    assert sorted(p.name for p in (tmp / "figs").iterdir()) == ["fitted_1_training.png", "fitted_2_validation.png"]


@pytest.mark.parametrize("args, match", [
    (["predict", "no_such_set", "{rec}", "--out", "{tmp}/p.csv"], "unknown parameter set"),
    (["predict", "spencer_1997_sd1000", "{tmp}/missing.csv", "--out", "{tmp}/p.csv"], "not found"),
    (["predict", "spencer_1997_sd1000", "{rec}", "--out", "{tmp}/nodir/p.csv"], "does not exist"),
    (["predict", "lord_rd1097_lugre_assumed", "{rec}", "--out", "{tmp}/p.csv"], "command in V"),
    (["identify", "{rec}", "--out", "{tmp}/s.txt"], "must end in .toml"),
])
def test_user_errors_exit_2_with_one_line(tmp_path, args, match):
    record, _ = _small_record(tmp_path, n=50)
    argv = [a.format(rec=record, tmp=tmp_path) for a in args]
    res = CliRunner().invoke(damper, argv)
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit)
    assert match in res.output and res.output.count("\n") == 1


def test_predict_window_writes_only_its_samples_and_its_errors(tmp_path):
    record, test = _small_record(tmp_path, n=3001)
    out, js = tmp_path / "pred.csv", tmp_path / "pred.json"
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(out), "--json",
                                      str(js), "--start", "1.0", "--duration", "1.5"])
    assert res.exit_code == 0, res.output
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape == (1500, 2)
    np.testing.assert_allclose(data[:, 0], test.time[1000:2500], atol=1e-9)
    doc = json.loads(js.read_text())
    assert doc["window"]["start_s"] == pytest.approx(1.0) and doc["window"]["duration_s"] == pytest.approx(1.5)
    assert doc["samples"] == 1500 and doc["record_samples"] == 3001
    measured = test.force[1000:2500]
    expected = np.sqrt(np.mean((data[:, 1] - measured) ** 2)) / np.std(measured)
    assert doc["normalised_rms_error"] == pytest.approx(expected, rel=1e-5)


def test_predict_names_a_clipped_span_and_gives_the_errors_without_it(tmp_path):
    from test_identification_prediction import clipped_test

    test, i0 = clipped_test(clip_from_s=4.2)
    record = _write_record(tmp_path / "clipped.csv", test)
    out, js = tmp_path / "pred.csv", tmp_path / "pred.json"
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(out), "--json",
                                      str(js)])
    assert res.exit_code == 0, res.output
    warnings = [line for line in res.stderr.splitlines() if "saturation" in line]
    assert len(warnings) == 2 and all("4.200-5.000 s" in w for w in warnings)
    assert {"force at its maximum" in w for w in warnings} == {True, False}
    assert "clipped spans excluded" in res.stdout and "all samples" in res.stdout
    doc = json.loads(js.read_text())
    assert {(s["channel"], s["start_s"], s["end_s"]) for s in doc["saturated_spans"]} == {
        ("force", 4.2, 5.0), ("displacement", 4.2, 5.0)}
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    measured = np.loadtxt(record, delimiter=",", skiprows=2)[:, 4] * 1e3
    kept = np.sqrt(np.mean((data[:i0, 1] - measured[:i0]) ** 2)) / np.std(measured[:i0])
    assert doc["errors_without_saturated_spans"]["normalised_rms_error"] == pytest.approx(kept, rel=1e-5)
    assert doc["errors_without_saturated_spans"]["samples"] == i0
    assert doc["normalised_rms_error"] > 2 * kept


def test_predict_on_a_clean_sine_says_nothing_of_saturation(tmp_path):
    from test_identification_prediction import sine_test

    record = _write_record(tmp_path / "sine.csv", sine_test(frequency=1.0, duration=4.0))
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(tmp_path / "p.csv")])
    assert res.exit_code == 0, res.output
    assert "saturation" not in res.output and "clipped spans excluded" not in res.output


def test_predict_prints_the_records_length_and_labels_the_computing_time(tmp_path):
    record, _ = _small_record(tmp_path, n=1501)
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(tmp_path / "p.csv")])
    assert res.exit_code == 0, res.output
    assert "record 1.50 s long (1501 samples at 1000/s)" in res.stdout
    assert re.search(r"computing time \d+\.\d\d s", res.stdout)
    # Every other time in seconds is the record's or the window's.
    rest = re.sub(r"computing time \d+\.\d\d s", "", res.stdout)
    assert set(re.findall(r"(\d+\.\d+) s\b", rest)) <= {"1.50", "0.000", "1.501"}


def test_predict_figures_creates_its_folder_and_writes_the_figure(tmp_path):
    record, _ = _small_record(tmp_path)
    figures = tmp_path / "figs"  # created; its parent must exist (as every output folder)
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(tmp_path / "p.csv"),
                                      "--figures", str(figures)])
    assert res.exit_code == 0, res.output
    assert [p.name for p in figures.iterdir()] == ["p_prediction.png"]
    assert (figures / "p_prediction.png").stat().st_size > 20000


def test_predict_figures_on_a_file_is_a_one_line_error(tmp_path):
    record, _ = _small_record(tmp_path, n=50)
    (tmp_path / "afile").write_text("x")
    res = CliRunner().invoke(damper, ["predict", "spencer_1997_sd1000", str(record), "--out", str(tmp_path / "p.csv"),
                                      "--figures", str(tmp_path / "afile")])
    assert res.exit_code == 2 and "is a file" in res.output and res.output.count("\n") == 1
    assert not (tmp_path / "p.csv").exists()


@pytest.mark.xdist_group("damper-identify")
def test_identify_names_the_parameters_that_ended_on_a_bound(identified):
    import tomllib

    tmp, res = identified
    out, js = tmp / "fitted.toml", tmp / "fit.json"
    assert res.exit_code == 0, res.output
    doc = json.loads(js.read_text())
    hits = doc["at_bound"]
    assert hits, res.output
    written = tomllib.loads(out.read_text())["parameters"]
    warnings = [line for line in res.stderr.splitlines() if "ended on the" in line]
    assert len(warnings) == len(hits)
    for hit, line in zip(hits, warnings):
        # On the bound it names, which is one end of an interval `span` either side of the start.
        assert hit["bound"] == (hit["lower"] if hit["side"] == "lower" else hit["upper"])
        assert abs(hit["value"] - hit["bound"]) <= 5e-3 * (hit["upper"] - hit["lower"]) * 3
        if hit["name"] in written:
            assert written[hit["name"]] == pytest.approx(hit["value"], rel=1e-6)
        assert line.startswith(f"warning: {hit['name']} = ") and f"{hit['side']} bound" in line
        assert "widen the bounds" in line or "check" in line
    assert any(h["upper"] / h["lower"] == pytest.approx(1.02 ** 2) for h in hits)
    assert "widen the bounds (--span" in res.stderr


def _perturbed(tmp_path):
    from test_identification_fit import perturbed_set

    return perturbed_set(tmp_path)


def test_identify_refuses_a_figures_folder_it_cannot_create_before_any_work(tmp_path):
    record, _ = _small_record(tmp_path, n=1200)
    res = CliRunner().invoke(damper, ["identify", str(record), "--out", str(tmp_path / "s.toml"),
                                      "--figures", str(tmp_path / "no" / "figs")])
    assert res.exit_code == 2 and res.output.count("\n") == 1
    assert "--figures" in res.output and "does not exist" in res.output
    assert not (tmp_path / "s.toml").exists() and not (tmp_path / "no").exists()


def test_sizing_creates_its_out_folder_beside_other_files(tmp_path):
    from platform_suspension.study import paper_study_file

    # The paper's two-unit study on a 4 s window (its own sizing has its own tests): each run is
    # mostly its figure.
    study = tmp_path / "short.toml"
    text = paper_study_file("two-unit").read_text()
    for old, new in (("integration_time_s = 20.0", "integration_time_s = 4.0"), ("window_start_s = 10.0",
                                                                                 "window_start_s = 2.0")):
        assert old in text
        text = text.replace(old, new)
    study.write_text(text)
    out = tmp_path / "sizing"
    args = ["sizing", "--study", str(study), "--generations", "1", "--scales", "0.5", "--off-state", "none",
            "--delays-ms", "none"]
    res = CliRunner().invoke(damper, args + ["--out", str(out), "--direction", "x"])
    assert res.exit_code == 0, res.output
    stem = "two-unit_damper_sizing"
    assert sorted(p.name for p in out.iterdir()) == [f"{stem}_x.json", f"{stem}_x.png"]
    doc = json.loads((out / f"{stem}_x.json").read_text())
    assert [p["force_scale"] for p in doc["points"]] == [0.5]
    (out / "notes.txt").write_text("mine\n")
    res = CliRunner().invoke(damper, args + ["--out", str(out), "--direction", "y"])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", f"{stem}_x.json", f"{stem}_x.png",
                                                    f"{stem}_y.json", f"{stem}_y.png"]
    assert (out / "notes.txt").read_text() == "mine\n"
    res = CliRunner().invoke(damper, args + ["--out", str(tmp_path / "no" / "sizing")])
    assert res.exit_code == 2 and "does not exist" in res.output and res.output.count("\n") == 1
