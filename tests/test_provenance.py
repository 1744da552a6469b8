"""What every JSON says of its inputs, and how a user's study names its files."""

import hashlib
import json
from types import SimpleNamespace

import numpy as np
import pytest

import platform_suspension
from platform_suspension import excitation
from platform_suspension.cli import main
from platform_suspension.study import load_study

#: A user's two-direction machine on its own record file, with a short window and a tiny search.
USER_STUDY = """
[study]
name = "tram-seat"
platform = "two-unit"
weight = 0.8
integration_time_s = 3.0
window_start_s = 5.0

[excitation]
record = "tram.csv"

[directions.x]
mass_kg = 300.0
springs = 3

[directions.y]
mass_kg = 250.0
springs = 2

[suspensions.passive.x]
model = "passive"
k = [1000.0, 9000.0]
c = [100.0, 3000.0]

[suspensions.passive.y]
model = "passive"
k = [1000.0, 9000.0]
c = [100.0, 3000.0]

[optimiser]
population_size = 5
max_generations = 2
"""


def run(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    out, err = capsys.readouterr()
    return exit_info.value.code, out, err


def sha256(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def user_study(tmp_path):
    """Factory: a user's study file beside its record (in g)."""

    def make():
        rng = np.random.default_rng(7)
        fs, n = 200.0, 2400
        rec = excitation.from_arrays(fs, x=rng.normal(0, 0.04, n), y=rng.normal(0, 0.03, n), name="tram")
        text = "x [g],y [g]\n" + "\n".join(f"{a:.6f},{b:.6f}" for a, b in zip(rec.accelerations["x"],
                                                                           rec.accelerations["y"]))
        (tmp_path / "tram.csv").write_text("# fs = 200\n" + text + "\n")
        path = tmp_path / "tram.toml"
        path.write_text(USER_STUDY)
        return path

    return make


def test_a_study_s_json_states_the_tool_the_command_the_study_and_the_record(user_study, tmp_path, capsys):
    study = user_study()
    out_json = tmp_path / "r.json"
    argv = ["study", "run", str(study), "--json", str(out_json), "--quiet", "--seed", "3"]
    code, out, err = run(argv, capsys)
    assert code == 0, err
    p = json.loads(out_json.read_text())["provenance"]
    assert p["tool"] == "platform-suspension" and p["version"] == platform_suspension.__version__
    assert p["command_line"] == "platform-suspension " + " ".join(argv)
    assert p["study"]["path"] == str(study.resolve()) and p["study"]["sha256"] == sha256(study)
    assert p["study"]["directions"] == {"x": {"mass_kg": 300.0, "springs": 3}, "y": {"mass_kg": 250.0, "springs": 2}}
    record = tmp_path / "tram.csv"
    assert p["record"]["path"] == str(record.resolve()) and p["record"]["sha256"] == sha256(record)
    assert p["record"]["fs"] == 200.0 and p["record"]["units"] == {"x": "g", "y": "g"}


def test_simulate_and_evaluate_json_state_their_record(user_study, tmp_path, capsys):
    user_study()
    record = tmp_path / "tram.csv"
    runs = {"simulate": ["simulate", "--suspension", "passive", "--direction", "x", "--param", "k=3000",
                         "--param", "c=800", "--excitation", str(record), "--duration", "3"],
            "evaluate": ["evaluate", str(record)]}
    for name, argv in runs.items():
        path = tmp_path / f"{name}.json"
        code, _, err = run(argv + ["--json", str(path)], capsys)
        assert code == 0, err
        p = json.loads(path.read_text())["provenance"]
        assert p["command_line"].startswith(f"platform-suspension {argv[0]} ") and str(path) in p["command_line"]
        assert p["record"]["sha256"] == sha256(record) and p["record"]["fs"] == 200.0, name


def test_a_users_study_names_its_files_for_the_study(user_study, tmp_path, capsys, monkeypatch):
    # The names are checked here; the figures themselves are drawn and checked by
    # test_study_files.py::test_a_users_study_runs_end_to_end_and_borrows_no_paper_values.
    from platform_suspension.report import figures

    drawn_into = []
    monkeypatch.setattr(figures, "study_figures", lambda result, folder: drawn_into.append(folder.name) or [])
    out_dir = tmp_path / "out"
    code, _, err = run(["study", "run", str(user_study()), "--out", str(out_dir), "--quiet"], capsys)
    assert code == 0, err
    assert drawn_into == ["tram_seat_figures"]
    names = sorted(p.name for p in out_dir.iterdir() if not p.name.startswith("."))
    assert names == ["tram_seat.csv", "tram_seat.json", "tram_seat_figures"], names
    assert json.loads((out_dir / "tram_seat.json").read_text())["variant"] == "tram-seat"


def test_the_paper_s_studies_keep_their_names():
    from platform_suspension.report import output_names

    for name, stem in (("two-unit", "two_unit"), ("plate-3dof", "plate_3dof")):
        result = SimpleNamespace(study=load_study(name), variant=name)
        assert output_names(result) == {"json": f"reproduction_{stem}.json", "csv": f"table1_{stem}.csv",
                                        "comparison": f"comparison_{stem}.csv", "figures": f"figures_{stem}"}


def test_damper_predict_json_states_its_test_record(tmp_path, capsys):
    fs, n = 1000.0, 600
    t = np.arange(n) / fs
    lines = ["time_s,displacement [mm],command_V,force [kN]"]
    lines += [f"{s:.4f},{5 * np.sin(2 * np.pi * 2 * s):.6f},1,{0.4 * np.cos(2 * np.pi * 2 * s):.6f}" for s in t]
    record = tmp_path / "damper_test.csv"
    record.write_text("\n".join(lines) + "\n")
    out_json = tmp_path / "pred.json"
    code, _, err = run(["damper", "predict", "spencer_1997_sd1000", str(record), "--out", str(tmp_path / "p.csv"),
                        "--json", str(out_json)], capsys)
    assert code == 0, err
    p = json.loads(out_json.read_text())["provenance"]
    assert p["record"]["path"] == str(record.resolve()) and p["record"]["sha256"] == sha256(record)
    assert p["record"]["fs"] == pytest.approx(fs) and p["record"]["units"]["force"] == "kN"
    assert p["record"]["units"]["displacement"] == "mm"
