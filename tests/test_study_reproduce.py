"""`platform-suspension reproduce`: Table 1 from scratch, its JSON, files, determinism, bad input."""

import csv
import json
import math

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.iso2631 import comfort_class
from platform_suspension.study import load_study

REQUIRED_CASE_KEYS = {"suspension", "direction", "parameters", "rms_relative_displacement_m",
                      "weighted_rms_acceleration_m_s2", "improvement_percent"}
PARAMETERS = {"passive": {"k", "c"}, "skyhook": {"k", "c_sky"}, "mr": {"k", "command"}}


def run(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    out, err = capsys.readouterr()
    return exit_info.value.code, out, err


# One worker computes the reproduction once (the conftest's `reproduction`).
pytestmark = pytest.mark.xdist_group("reproduction")


def test_json_has_exactly_the_documented_shape(reproduction):
    doc, _ = reproduction
    assert set(doc) == {"variant", "platform", "excitation", "weight", "integration_time_s", "cases",
                        "total_values", "paper", "warnings", "provenance"}
    assert doc["variant"] == "two-unit" and doc["platform"] == "two-unit"
    assert set(doc["excitation"]) == {"name", "seed", "fs", "duration_s", "window_start_s", "window_duration_s",
                                      "highpass_hz"}
    assert (doc["excitation"]["window_start_s"], doc["excitation"]["window_duration_s"],
            doc["excitation"]["highpass_hz"]) == (10, 20, 1)
    assert doc["excitation"]["seed"] == 1320 and doc["excitation"]["fs"] == 400 and doc["excitation"]["duration_s"] == 162
    assert doc["weight"] == 0.9 and doc["integration_time_s"] == 20
    assert [(c["suspension"], c["direction"]) for c in doc["cases"]] == [
        ("passive", "x"), ("passive", "y"), ("skyhook", "x"), ("skyhook", "y"), ("mr", "x"), ("mr", "y")]
    for case in doc["cases"]:
        assert REQUIRED_CASE_KEYS <= set(case)
        assert set(case["parameters"]) == PARAMETERS[case["suspension"]]
        for key in REQUIRED_CASE_KEYS - {"suspension", "direction", "parameters"}:
            assert isinstance(case[key], float) and math.isfinite(case[key])
    assert [t["suspension"] for t in doc["total_values"]] == ["passive", "skyhook", "mr"]
    for t in doc["total_values"]:
        assert set(t) == {"suspension", "a_v_m_s2", "comfort", "paper"}


def test_packaged_study_on_the_default_record_sets_the_paper_beside_ours_with_the_reasons(reproduction):
    doc, out = reproduction
    cases = {(c["suspension"], c["direction"]): c for c in doc["cases"]}
    for c in doc["cases"]:
        p = c["paper"]
        assert p["rms_relative_displacement_m"] > 0 and p["weighted_rms_acceleration_m_s2"] > 0
        dev = p["deviation"]
        assert dev["weighted_rms_acceleration_m_s2_percent"] == pytest.approx(
            100 * (c["weighted_rms_acceleration_m_s2"] / p["weighted_rms_acceleration_m_s2"] - 1))
        if c["suspension"] != "passive":
            assert dev["improvement_points"] == pytest.approx(c["improvement_percent"] - p["improvement_percent"])
    assert cases[("skyhook", "x")]["paper"]["c_sky"] == 6904.5
    skyhook_total = next(t for t in doc["total_values"] if t["suspension"] == "skyhook")
    assert skyhook_total["paper"]["a_v_m_s2"] == 0.1328
    findings = " ".join(doc["paper"]["findings"])
    assert "6904.5 N s/m lies above our interval's cap of 6000 N s/m" in findings
    assert "0.01139 s^2" in findings and "0.00917 s^2" in findings  # the passive bound, x and y
    assert "not reachable by Eq. 5" in findings
    assert "cannot match the paper" in out and "6904.5" in out


def test_table_is_consistent_and_reproduces_the_papers_mr_improvement(reproduction):
    doc, _ = reproduction
    study = load_study()
    cases = {(c["suspension"], c["direction"]): c for c in doc["cases"]}
    for (suspension, d), c in cases.items():
        a_passive = cases[("passive", d)]["weighted_rms_acceleration_m_s2"]
        assert c["improvement_percent"] == pytest.approx(
            100 * (1 - c["weighted_rms_acceleration_m_s2"] / a_passive), abs=1e-9)
        for v in study.case(suspension, d).variables:
            assert v.lower <= c["parameters"][v.name] <= v.upper
    # The force-size calibration (SPEC 3): the study's 27.1 % (x) and 25.6 % (y), within 2 points.
    assert cases[("mr", "x")]["improvement_percent"] == pytest.approx(27.1, abs=2.0)
    assert cases[("mr", "y")]["improvement_percent"] == pytest.approx(25.6, abs=2.0)
    # Both MR optima sit at the 3000 N/m stiffness bound, as the paper's (3005.4, 3010.7 N/m) nearly do.
    assert cases[("mr", "x")]["parameters"]["k"] == pytest.approx(3000.0, rel=0.01)
    assert cases[("mr", "y")]["parameters"]["k"] == pytest.approx(3000.0, rel=0.01)
    for t in doc["total_values"]:
        ax = cases[(t["suspension"], "x")]["weighted_rms_acceleration_m_s2"]
        ay = cases[(t["suspension"], "y")]["weighted_rms_acceleration_m_s2"]
        assert t["a_v_m_s2"] == pytest.approx(math.hypot(ax, ay), rel=1e-12)
        assert t["comfort"] == comfort_class(t["a_v_m_s2"])


def test_printed_table_states_the_reference_of_the_displacement(reproduction):
    _, out = reproduction
    assert "Table 1" in out and "static equilibrium" in out and "a little uncomfortable" in out
    assert "100 (1 - a_w / a_w,passive)" in " ".join(out.split())  # the caption wraps at the table's width
    # The caption is text, not markup: a study file's key in brackets is printed as it is written.
    assert "([directions.x] stroke_m)" in " ".join(out.split())


def test_same_seed_gives_the_same_json_bit_for_bit(small_study, tmp_path, capsys):
    study = small_study()
    files = [tmp_path / f"{i}.json" for i in range(3)]
    for path, seed in zip(files, (4, 4, 5)):
        code, _, err = run(["reproduce", "--study", str(study), "--seed", str(seed), "--json", str(path),
                            "--quiet"], capsys)
        assert code == 0, err
    # Byte-identical but for the command line of the provenance block (it names each --json file and seed).
    texts = [p.read_text() for p in files]
    assert texts[0].replace(str(files[0]), "") == texts[1].replace(str(files[1]), "")
    a, c = (json.loads(t) for t in (texts[0], texts[2]))
    assert a["provenance"]["command_line"].endswith(f"--seed 4 --json {files[0]} --quiet")
    assert {x["optimiser_seed"] for x in a["cases"]} == {4} and {x["optimiser_seed"] for x in c["cases"]} == {5}
    a.pop("provenance"), c.pop("provenance")
    assert a["cases"] != c["cases"]  # the seed reaches the search
    assert "paper" not in a and all("paper" not in c for c in a["cases"])  # a copy is a user's study


@pytest.mark.parametrize("suspension, direction", [("passive", "y"), ("mr", "x")])
def test_another_seed_gives_the_same_optimum_within_tolerance(reproduction, suspension, direction):
    from platform_suspension.study import default_record, optimise_case

    doc, _ = reproduction
    seed0 = next(c for c in doc["cases"] if (c["suspension"], c["direction"]) == (suspension, direction))
    study = load_study()
    case = study.case(suspension, direction)
    other = optimise_case(study, suspension, direction, default_record(), seed=1)
    for v in case.variables:  # within 0.5 % of each search interval
        assert abs(other.parameters[v.name] - seed0["parameters"][v.name]) <= 5e-3 * (v.upper - v.lower)
    assert other.objectives["f_acc"] == pytest.approx(seed0["weighted_rms_acceleration_m_s2"], rel=2e-3)


def test_out_writes_json_csv_and_labelled_figures(small_study, tmp_path, capsys):
    out = tmp_path / "outputs"
    code, stdout, err = run(["reproduce", "--study", str(small_study()), "--out", str(out), "--quiet"], capsys)
    assert code == 0, err
    assert f"outputs written to {out.resolve()}" in stdout
    # A copy of the paper's study is a user's study: its files are named for the study.
    rows = list(csv.DictReader((out / "two_unit.csv").open()))
    assert [r["suspension"] for r in rows] == ["passive", "passive", "skyhook", "skyhook", "mr", "mr"]
    doc = json.loads((out / "two_unit.json").read_text())
    assert float(rows[4]["improvement_percent"]) == doc["cases"][4]["improvement_percent"]
    figures = sorted(p.name for p in (out / "two_unit_figures").iterdir())
    assert figures == ["convergence.png", "excitation.png", "skyhook_force_surface.png",
                       "time_histories_x.png", "time_histories_y.png", "transmissibility_x.png",
                       "transmissibility_y.png"]
    for name in figures:
        assert (out / "two_unit_figures" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in out.rglob("*.tmp")]  # atomic writes leave no temporary files


def _short_csv(tmp_path, seconds):
    from platform_suspension.excitation import export_csv, from_arrays

    n = int(400 * seconds)
    rng = np.random.default_rng(0)
    path = tmp_path / "short.csv"
    export_csv(from_arrays(400.0, x=rng.normal(size=n), y=rng.normal(size=n), name="short"), path)
    return path


@pytest.mark.parametrize("argv, message", [
    (["reproduce", "--seed", "-1"], "--seed"),
    (["reproduce", "--excitation", "/nonexistent/record.csv"], "record.csv"),
    (["reproduce", "--fs", "400"], "--fs"),
    (["reproduce", "--variant", "plate-3dof", "--excitation", "SHORT", "--duration", "20"], None),
    (["reproduce", "--excitation", "SHORT", "--duration", "20"], "too short"),
])
def test_bad_input_exits_2_with_one_line(argv, message, tmp_path, capsys):
    argv = [str(_short_csv(tmp_path, 5.0)) if a == "SHORT" else a for a in argv]
    code, out, err = run(argv, capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err
    if message:
        assert message in lines[0]
