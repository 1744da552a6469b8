"""The operator as a whole: the seat on ISO 7096 inputs, the packaged seat study, the working day."""

import json
import math

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.excitation import from_arrays, iso7096_target_psd
from platform_suspension.iso2631 import evaluate_record, weighted_rms, weighting_response
from platform_suspension.platforms.files import load_platform
from platform_suspension.simulation.structure_run import simulate_structure
from platform_suspension.study import load_study
from platform_suspension.study.driver import default_record
from platform_suspension.study.operator import CONFIGURATIONS, operator_exposure

# The packaged seat's matrices, written out from its file's values.
M = np.diag([20.0, 60.0])
K = np.array([[12000.0 + 60000.0, -60000.0], [-60000.0, 60000.0]])
C = np.array([[800.0 + 1500.0, -1500.0], [-1500.0, 1500.0]])


def _seat_transmissibility(f):
    """Occupant over floor acceleration: (K + i w C - w^2 M) r = -M 1 at each frequency (one batched solve)."""
    w = 2 * np.pi * np.asarray(f, dtype=float).reshape(-1, 1, 1)
    rhs = np.broadcast_to(-M @ np.ones((2, 1)), (w.shape[0], 2, 1))
    r = np.linalg.solve(K + 1j * w * C - w * w * M, rhs)
    return 1.0 - w[:, 0, 0] ** 2 * r[:, 1, 0]


def _run(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


def test_seat_test_seat_values_match_the_spectral_integral(tmp_path, capsys):
    """SEAT of the linear seat on EM6 against sqrt(int |H|^2 |W_k|^2 G df / int |W_k|^2 G df) with
    G the class's target PSD (a 300 s record: the estimate's scatter is a few per cent)."""
    path = tmp_path / "seat.json"
    code, out, err = _run(["seat-test", "--classes", "EM6,EM8", "--duration", "300", "--json", str(path)], capsys)
    assert code == 0, err
    doc = json.loads(path.read_text())
    f = np.linspace(0.05, 60.0, 20000)
    h = np.abs(_seat_transmissibility(f))
    for name in ("EM6", "EM8"):
        g = iso7096_target_psd(name, f)
        wk2 = np.abs(weighting_response("Wk", f)) ** 2
        expected = math.sqrt(np.trapezoid(h ** 2 * wk2 * g, f) / np.trapezoid(wk2 * g, f))
        assert doc["classes"][name]["seat_value"] == pytest.approx(expected, rel=0.05)
        # No end-stop contact: the run followed the seat's transfer function, whose peak it reports.
        peak = f[np.argmax(h)]
        assert doc["classes"][name]["resonance_method"] == "transfer function"
        assert doc["classes"][name]["resonance_frequency_hz"] == pytest.approx(peak, rel=2e-3)
    assert "EM6" in out and "SEAT" in out


def test_seat_test_bad_class(capsys):
    code, out, err = _run(["seat-test", "--classes", "EM10"], capsys)
    assert code == 2 and "EM10" in err and "EM1" in err and len(err.strip().splitlines()) == 1


def test_packaged_seat_study_loads_its_platform_file():
    study = load_study("seat")
    assert study.platform.structure.name == "seat"
    assert {c.suspension for c in study.cases} == {"passive", "skyhook"}
    assert study.highpass_hz == 0.0 and study.weighting == "Wk"


@pytest.fixture(scope="module")
def day(short_search):
    # A short search: the day's properties hold at any design, not at the optimum only.
    return operator_exposure(default_record(), short_search(load_study("two-unit"), 3), "passive",
                             short_search(load_study("seat"), 3), "passive", exposure_h=4.0)


def test_rigid_is_the_record_evaluated_over_the_window(day):
    record = default_record()
    expected = evaluate_record(record, start_s=10.0, duration_s=20.0)
    rigid = day.configurations["rigid"]
    for axis in ("x", "y", "z"):
        assert rigid.a_w[axis] == pytest.approx(expected.axes[axis].a_w, rel=1e-9)
    assert rigid.evaluation.a_v == pytest.approx(expected.a_v, rel=1e-9)


def test_configurations_combine_the_axes(day):
    c = day.configurations
    assert tuple(c) == CONFIGURATIONS
    assert c["seat"].a_w["x"] == c["rigid"].a_w["x"] and c["platform"].a_w["z"] == c["rigid"].a_w["z"]
    assert c["platform+seat"].a_w["x"] == c["platform"].a_w["x"]
    assert c["platform+seat"].a_w["z"] == c["seat"].a_w["z"]
    assert c["platform+seat"].a_w["z"] < c["rigid"].a_w["z"]


def test_working_day_follows_the_directive(day):
    for c in day.configurations.values():
        a = c.a_w
        a8 = max(1.4 * a["x"], 1.4 * a["y"], a["z"]) * math.sqrt(4.0 / 8.0)
        assert c.exposure.a8_m_s2 == pytest.approx(a8, rel=1e-12)
        a8_full_day = a8 / math.sqrt(4.0 / 8.0)
        assert c.exposure.hours_to_action_value == pytest.approx(8.0 * (0.5 / a8_full_day) ** 2, rel=1e-12)
        assert c.exposure.hours_to_limit_value == pytest.approx(8.0 * (1.15 / a8_full_day) ** 2, rel=1e-12)


def test_the_platform_runs_on_the_unfiltered_record(day):
    """The x unit of the optimum on the record without band removal, against the platform file
    unit.toml driven by the same acceleration (an independent scheme)."""
    case = next(c for c in day.platform if c.direction == "x")
    unit = load_platform("unit").with_values({"springs.k": case.parameters["k"], "damper.c": case.parameters["c"]})
    run = simulate_structure(unit, default_record(), 20.0, start_s=10.0, highpass_hz=0.0)
    a_w = float(weighted_rms(run.acceleration("platform"), run.fs, "Wd"))
    assert day.configurations["platform"].a_w["x"] == pytest.approx(a_w, rel=2e-3)


def test_operator_cli_writes_the_configurations(tmp_path, capsys):
    from platform_suspension.study import paper_study_file

    # The packaged studies with a short search (the same windows and suspensions).
    platform = paper_study_file("two-unit").read_text()
    for old, new in (("population_size = 10", "population_size = 5"), ("max_generations = 60", "max_generations = 3"),
                     ("polish = true", "polish = false")):
        assert old in platform
        platform = platform.replace(old, new)
    (tmp_path / "platform.toml").write_text(platform)
    seat = paper_study_file("seat").read_text()
    assert "[optimiser]" not in seat
    (tmp_path / "seat.toml").write_text(seat + "\n[optimiser]\npopulation_size = 5\nmax_generations = 3\n"
                                        "polish = false\n")
    path = tmp_path / "day.json"
    code, out, err = _run(["operator", "--exposure-hours", "6", "--platform-study", str(tmp_path / "platform.toml"),
                           "--seat-study", str(tmp_path / "seat.toml"), "--json", str(path)], capsys)
    assert code == 0, err
    doc = json.loads(path.read_text())
    assert doc["window"] == {"start_s": 10.0, "duration_s": 20.0}
    for name in CONFIGURATIONS:
        entry = doc["configurations"][name]
        assert set(entry["a_w_m_s2"]) == {"x", "y", "z"}
        for key in ("vibration_total_value_m_s2", "comfort", "a8_m_s2", "dominant_axis", "hours_to_action_value",
                    "hours_to_limit_value", "vdv_day_m_s1_75"):
            assert key in entry
    assert "platform+seat" in out and "provenance" in doc


@pytest.mark.parametrize("argv, message", [
    (["--exposure-hours", "0"], "exposure"),
    (["--exposure-hours", "25"], "exposure"),
    (["--seat-suspension", "nope"], "nope"),
    (["--seat-study", "two-unit"], "seat study"),
])
def test_operator_bad_input(argv, message, capsys):
    code, out, err = _run(["operator", *argv], capsys)
    assert code == 2 and message in err and "Traceback" not in err


def test_seat_simulation_reports_its_resonance(tmp_path, capsys):
    path = tmp_path / "s.json"
    fs = 200.0
    rng = np.random.default_rng(3)
    z = rng.standard_normal(int(200 * fs))
    code, out, err = _run(["simulate", "--platform", "seat", "--highpass", "0", "--excitation", str(_csv(tmp_path, fs, z)),
                           "--json", str(path)], capsys)
    assert code == 0, err
    seat = json.loads(path.read_text())["outputs"]["seat"]
    f = np.linspace(0.5, 20.0, 4000)
    t = np.abs(_seat_transmissibility(f))
    assert seat["resonance_method"] == "transfer function"
    assert seat["resonance_frequency_hz"] == pytest.approx(f[np.argmax(t)], rel=3e-3)
    assert seat["resonance_transmissibility"] == pytest.approx(t.max(), rel=1e-5)


def _csv(tmp_path, fs, z):
    from platform_suspension.excitation import export_csv

    path = tmp_path / "white.csv"
    export_csv(from_arrays(fs, z=z, name="white"), path)
    return path
