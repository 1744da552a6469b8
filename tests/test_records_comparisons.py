"""Measured records in simulations and studies: the removed band, the window, honest comparisons, safe outputs."""

import dataclasses
import json

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.excitation import default_window, from_arrays
from platform_suspension.simulation.floor import REMOVED_BAND_WARNING, floor_reference

#: A user's small study on a record file (fast: short window, small search).
STUDY = """
[study]
name = "tram-seat"
platform = "two-unit"
weight = 0.9
integration_time_s = 6.0
window_start_s = 4.0

[excitation]
record = "{record}"
{excitation}

[directions.x]
mass_kg = 220.0

[suspensions.passive.x]
model = "passive"
k = [2000.0, 8000.0]
c = [100.0, 3000.0]

[suspensions.mr.x]
model = "mr-bouc-wen"
parameter_set = "{pset}"
k = [2000.0, 8000.0]
command = [0.0, 2.25]

[optimiser]
population_size = 5
max_generations = 3
"""


def run(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    out, err = capsys.readouterr()
    return exit_info.value.code, out, err


@pytest.fixture
def headerless(measured_arrays, write_headerless):
    """A 40 s header-less record at 500 samples/s with offsets, drift and gravity on z (columns x y z)."""
    t, acc = measured_arrays(duration_s=40.0, quiet_s=(20.0, 24.0))
    return write_headerless([acc["x"], acc["y"], acc["z"]], name="tram.txt")


def _study(tmp_path, record, excitation="columns = \"x,y,z\"\nfs = 500.0", pset="spencer_1997_sd1000_calibrated"):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.format(record=record, excitation=excitation, pset=pset))
    return path


# ------------------------------------------------------------------------------------- the removed band
def test_removed_band_share_is_the_energy_share_the_highpass_removed(measured_arrays):
    t, acc = measured_arrays(duration_s=60.0, quiet_s=None)
    rec = from_arrays(500.0, x=acc["x"], z=acc["z"], name="loader")
    ref = floor_reference(rec, "x", 4.0, 50.0)
    assert 0.0 <= ref.removed_band_share < 0.1 and ref.warning() is None
    hp = rec.axis("x").window(4.0, 50.0).acceleration
    from platform_suspension.iso2631 import weighted_rms

    assert ref.weighted_rms_acceleration_m_s2 == pytest.approx(weighted_rms(hp, 500.0, "Wd"), rel=1e-12)
    assert ref.removed_band_share == pytest.approx(
        1 - ref.weighted_rms_acceleration_m_s2 ** 2 / ref.raw_weighted_rms_acceleration_m_s2 ** 2)
    # Gravity and offsets do not count as removed vibration (the raw side is detrended).
    shifted = from_arrays(500.0, x=acc["x"] + 9.81, name="tilted")
    assert floor_reference(shifted, "x", 4.0, 50.0).removed_band_share == pytest.approx(ref.removed_band_share, abs=1e-6)
    # Strong content below 1 Hz (a sway at 0.6 Hz): the high-pass removes most of it, and says so.
    sway = acc["x"] + 1.5 * np.sin(2 * np.pi * 0.6 * t)
    big = floor_reference(from_arrays(500.0, x=sway, name="sway"), "x", 4.0, 50.0)
    assert big.removed_band_share > REMOVED_BAND_WARNING
    assert "lower --highpass" in big.warning("direction x") and "\n" not in big.warning()
    # A lower cut-off keeps it.
    assert floor_reference(from_arrays(500.0, x=sway), "x", 4.0, 50.0, highpass_hz=0.3).removed_band_share < 0.2


def test_simulate_reports_the_floor_reference_window_and_highpass(headerless, tmp_path, capsys):
    out_json = tmp_path / "sim.json"
    code, out, err = run(["simulate", "--suspension", "passive", "--param", "k=4000", "--param", "c=1100",
                          "--excitation", str(headerless), "--columns", "x,y,z", "--fs", "500", "--highpass", "0.8",
                          "--json", str(out_json)], capsys)
    assert code == 0, err
    data = json.loads(out_json.read_text())
    assert data["excitation"]["window_start_s"] == 4 and data["excitation"]["window_duration_s"] == 32
    assert data["excitation"]["highpass_hz"] == 0.8
    assert 0 < data["floor_weighted_rms_acceleration_m_s2"] and "removed_band_share" in data
    assert isinstance(data["warnings"], list)
    assert "window 4-36 s" in out and "0-0.8 Hz removed" in out and "rigid mount" in out


def test_near_rigid_damper_runs_and_divergence_names_an_existing_option(headerless, capsys):
    base = ["simulate", "--suspension", "passive", "--param", "k=4000", "--param", "c=1e6",
            "--excitation", str(headerless), "--columns", "x,y,z", "--fs", "500", "--duration", "4"]
    code, out, err = run(base, capsys)
    assert code == 0, err
    code, out, err = run(base + ["--substeps", "1"], capsys)
    assert code == 2 and "--substeps" in err and "substeps=" not in err and len(err.strip().splitlines()) == 1


# ------------------------------------------------------------------------ studies: window, honesty, outputs
def test_a_users_study_on_a_headerless_record_flags_mr_worse_than_passive(headerless, tmp_path, capsys):
    # The uncalibrated 3 kN-class SD-1000 locks a 220 kg platform: worse than passive (SPEC 3).
    study = _study(tmp_path, headerless.name, pset="spencer_1997_sd1000")
    out_json = tmp_path / "r.json"
    code, out, err = run(["study", "run", str(study), "--json", str(out_json), "--quiet",
                          "--interval", "passive.c=200:2500", "--highpass", "0.9"], capsys)
    assert code == 0, err
    doc = json.loads(out_json.read_text())
    assert doc["excitation"]["window_start_s"] == 4 and doc["excitation"]["window_duration_s"] == 6
    assert doc["excitation"]["highpass_hz"] == 0.9
    assert doc["cases"][0]["intervals"]["c"] == [200.0, 2500.0]
    mr = doc["cases"][1]
    assert mr["improvement_percent"] < 0
    assert mr["floor_weighted_rms_acceleration_m_s2"] == doc["cases"][0]["floor_weighted_rms_acceleration_m_s2"]
    worse = [w for w in doc["warnings"] if w.startswith("mr x: worse than passive")]
    assert worse and "platform-suspension damper sizing" in worse[0]
    # The table's caption wraps at the table's width.
    assert "!" in out and "worse than passive in the same direction" in " ".join(out.split())
    assert "paper" not in doc and "window 4-10 s (6 s), 0-0.9 Hz removed" in out.replace("\n", " ")


def test_window_and_intervals_on_the_command_line(headerless, tmp_path, capsys):
    study = _study(tmp_path, headerless.name)
    out_json = tmp_path / "r.json"
    # --units applies to the record file: allowed.
    code, out, err = run(["study", "run", str(study), "--json", str(out_json), "--quiet", "--start", "10",
                          "--duration", "5", "--units", "g"], capsys)
    assert code == 0, err
    doc = json.loads(out_json.read_text())
    assert (doc["excitation"]["window_start_s"], doc["excitation"]["window_duration_s"]) == (10, 5)
    assert doc["integration_time_s"] == 5
    for argv, fragment in ((["--interval", "passive.k=8000:2000"], "LO < HI"),
                           (["--interval", "passive.k"], "SUSPENSION.VARIABLE=LO:HI"),
                           (["--interval", "skyhook.k=1:2"], "no suspension 'skyhook'"),
                           (["--interval", "passive.command=1:2"], "no design variable 'command'"),
                           (["--interval", "passive.k=0:2"], "lower bound must be > 0"),
                           (["--highpass", "-1"], "--highpass"),
                           (["--start", "100"], "past the end")):
        code, out, err = run(["study", "run", str(study), "--quiet", *argv], capsys)
        assert code == 2 and fragment in err and len(err.strip().splitlines()) == 1, (argv, err)
        assert "optimised" not in out


def test_highpass_in_the_study_file_is_validated(headerless, tmp_path, capsys):
    for value, fragment in (("-1.0", "must be >= 0"), ("\"x\"", "must be a number"), ("25.0", "below 20 Hz")):
        study = _study(tmp_path, headerless.name, excitation=f"columns = \"x,y,z\"\nfs = 500.0\nhighpass_hz = {value}")
        code, out, err = run(["study", "run", str(study), "--quiet"], capsys)
        assert code == 2 and "highpass_hz" in err and fragment in err, err


def test_outputs_are_checked_before_any_work_and_written_as_a_whole(headerless, tmp_path, capsys):
    study = _study(tmp_path, headerless.name)
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("keep")
    for argv, fragment in ((["--out", str(other)], "already holds other files"),
                           (["--json", str(tmp_path / "no" / "r.json")], "does not exist"),
                           (["--json", str(tmp_path)], "is a folder")):
        code, out, err = run(["study", "run", str(study), "--quiet", *argv], capsys)
        assert code == 2 and fragment in err and "optimised" not in out and "Traceback" not in err, err
    assert (other / "notes.txt").read_text() == "keep"
    out_dir = tmp_path / "out"
    code, out, err = run(["study", "run", str(study), "--quiet", "--out", str(out_dir), "--no-figures"], capsys)
    assert code == 0, err
    first = sorted(p.name for p in out_dir.iterdir())
    assert "tram_seat.csv" in first and "tram_seat.json" in first
    code, out, err = run(["reproduce", "--quiet", "--json", str(tmp_path / "x" / "r.json")], capsys)
    assert code == 2 and "does not exist" in err and "optimised" not in out


def test_reproduce_on_a_record_file_takes_its_default_window_and_no_paper_values(headerless, tmp_path, capsys):
    from platform_suspension.excitation import load

    out_json = tmp_path / "r.json"
    code, out, err = run(["reproduce", "--excitation", str(headerless), "--columns", "x,y,z", "--fs", "500",
                          "--duration", "1", "--interval", "skyhook.c_sky=200:9000", "--json", str(out_json),
                          "--quiet"], capsys)
    assert code == 0, err
    doc = json.loads(out_json.read_text())
    start, _ = default_window(load(headerless, fs=500.0, columns="x,y,z"))
    assert doc["excitation"]["window_start_s"] == start == 4.0 and doc["excitation"]["window_duration_s"] == 1
    assert "paper" not in doc and all("paper" not in c for c in doc["cases"])
    assert "paper" not in out and "(0.3063" not in out
    sky = [c for c in doc["cases"] if c["suspension"] == "skyhook"]
    assert all(c["intervals"]["c_sky"] == [200.0, 9000.0] for c in sky)


def test_paper_values_only_for_the_packaged_study_as_packaged():
    from platform_suspension.optimization import Termination
    from platform_suspension.study import load_study, run_study

    quick = dataclasses.replace(load_study("two-unit"), termination=Termination(max_generations=1))
    quick = dataclasses.replace(quick, cases=quick.cases[:2])
    # Runs of 2 s (set on the definition, not given as an override).
    short = dataclasses.replace(quick, integration_time_s=2.0)
    assert run_study(short).paper is not None
    for changed in (short.with_overrides(highpass_hz=0.8), short.with_overrides(window_start_s=20.0),
                    short.with_overrides(intervals={("passive", "k"): (2000.0, 8000.0)})):
        assert changed.overrides
        assert run_study(changed).paper is None
    # The study's own values given again are no overrides (the cut-off is kept as given, so that it
    # also applies to a record given on the command line).
    same = quick.with_overrides(highpass_hz=1.0, window_start_s=10.0, integration_time_s=20.0)
    assert same.overrides == () and same.highpass_hz == 1.0 and same.window_start_s == 10.0
    assert quick.with_overrides(window_start_s=10.0, integration_time_s=20.0) is quick


# ----------------------------------------------------------------------------------------------- pictures
def test_estimated_transmissibility_matches_the_passive_analytic_one():
    from platform_suspension.models import Passive
    from platform_suspension.study.spectral import passive_unit_response
    from platform_suspension.report.figures_suspension import estimated_transmissibility
    from platform_suspension.simulation import simulate

    rng = np.random.default_rng(7)
    rec = from_arrays(400.0, x=rng.normal(size=400 * 120), name="white")
    run = simulate(Passive(4000.0, 800.0), 220.0, rec.axis("x"), 100.0, start=10.0)
    floor = rec.axis("x").window(10.0, 100.0).acceleration[:run.time.size]
    f, h, coh = estimated_transmissibility(floor, run.acceleration, 400.0)
    # 0.25 Hz resolution: the resonance peak itself is smeared; above, the outputs' interval
    # means (a few per cent at 45 Hz).
    band = (f > 3.0) & (f < 45.0)
    t, _ = passive_unit_response(f[band], 4000.0, 800.0, 220.0)
    np.testing.assert_allclose(h[band], np.abs(t), rtol=0.07)
    assert np.all(coh[band] > 0.95)
    # The displacements' ratio: the floor's integrated displacement and the scheme's integration
    # of its acceleration differ by more than the platform's motion above 20 Hz.
    f, h, _ = estimated_transmissibility(run.base_displacement, run.displacement, 400.0)
    high = (f > 25.0) & (f < 45.0)
    t, _ = passive_unit_response(f[high], 4000.0, 800.0, 220.0)
    assert np.max(h[high] / np.abs(t)) > 2.0
