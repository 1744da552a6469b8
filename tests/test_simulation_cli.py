"""`platform-suspension simulate`: output, JSON, defaults and one-line errors (exit status 2)."""

import json

import numpy as np
import pytest

from platform_suspension.cli import main
from platform_suspension.excitation import excavator_cabin, export_csv, from_arrays
from platform_suspension.simulation import simulate
from platform_suspension.models import MRBoucWen, MRLuGre, Passive


def run(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return info.value.code, out, err


@pytest.fixture(scope="module")
def record_file(tmp_path_factory):
    rng = np.random.default_rng(4)
    t = np.arange(4000) / 400.0
    a = 0.8 * np.sin(2 * np.pi * 2.418 * t) + 0.3 * rng.standard_normal(t.size)
    rec = from_arrays(400.0, x=a, y=0.9 * a, name="test record")
    path = tmp_path_factory.mktemp("cli") / "record.csv"
    export_csv(rec, path)
    return path


def test_passive_run_prints_and_writes_the_metrics(record_file, tmp_path, capsys):
    out_json = tmp_path / "result.json"
    code, out, err = run(["simulate", "--suspension", "passive", "--direction", "x", "--param", "k=4119.7",
                          "--param", "c=1108.8", "--excitation", str(record_file), "--start", "0", "--duration", "6",
                          "--json", str(out_json)], capsys)
    assert code == 0, err
    assert "weighted RMS acceleration (Wd)" in out and "RMS relative displacement" in out
    assert "damper force peak" in out
    data = json.loads(out_json.read_text())
    from platform_suspension.excitation import load

    expected = simulate(Passive(4119.7, 1108.8), 220.0, load(record_file).axis("x"), 6.0).metrics()
    assert data["metrics"]["weighted_rms_acceleration_m_s2"] == expected.weighted_rms_acceleration
    assert data["metrics"]["rms_relative_displacement_m"] == expected.rms_relative_displacement
    assert data["mass_kg"] == 220.0 and data["design"] == {"k": 4119.7, "c": 1108.8}
    assert f"{expected.weighted_rms_acceleration:.4f}" in out


def test_mr_is_bouc_wen_in_x_and_lugre_in_y_with_the_studys_masses(record_file, tmp_path, capsys):
    for direction, cls, mass in (("x", MRBoucWen, 220.0), ("y", MRLuGre, 170.0)):
        out_json = tmp_path / f"mr_{direction}.json"
        code, out, err = run(["simulate", "--suspension", "mr", "--direction", direction, "--param", "k=3005.4",
                              "--param", "command=1.0", "--excitation", str(record_file), "--duration", "4",
                              "--json", str(out_json)], capsys)
        assert code == 0, err
        data = json.loads(out_json.read_text())
        assert data["suspension"] == cls.__name__ and data["mass_kg"] == mass
        assert cls.__name__ in out
    code, out, err = run(["simulate", "--suspension", "mr", "--param", "k=3005.4", "--param", "command=1.0",
                          "--param", "force_scale=0.05", "--parameter-set", "spencer_1997_sd1000", "--mass", "200",
                          "--excitation", str(record_file), "--duration", "4"], capsys)
    assert code == 0, err
    assert "m = 200 kg" in out and "static equilibrium" in out


def test_a_parameter_sets_model_is_the_one_simulated(record_file, tmp_path, capsys):
    # A LuGre set in x (the study's x unit is Bouc-Wen) is simulated as the LuGre unit it is,
    # with the same numbers as the model built directly.
    from platform_suspension.excitation import load

    out_json = tmp_path / "lugre_x.json"
    code, out, err = run(["simulate", "--suspension", "mr", "--direction", "x", "--param", "k=3005.4",
                          "--param", "command=2.0", "--parameter-set", "lord_rd1097_lugre_calibrated",
                          "--excitation", str(record_file), "--duration", "4", "--json", str(out_json)], capsys)
    assert code == 0, err
    data = json.loads(out_json.read_text())
    assert data["suspension"] == "MRLuGre" and data["parameter_set"] == "lord_rd1097_lugre_calibrated"
    expected = simulate(MRLuGre(3005.4, 2.0, parameter_set="lord_rd1097_lugre_calibrated"), 220.0,
                        load(record_file).axis("x"), 4.0).metrics()
    assert data["metrics"]["weighted_rms_acceleration_m_s2"] == expected.weighted_rms_acceleration


def test_default_excitation_is_the_embedded_record(capsys):
    code, out, err = run(["simulate", "--suspension", "skyhook", "--param", "k=4119.7", "--param", "c_sky=2000",
                          "--duration", "2"], capsys)
    assert code == 0, err
    assert excavator_cabin().name in out


@pytest.mark.parametrize("argv, fragment", [
    (["--suspension", "passive", "--param", "k=4000"], "needs --param c=..."),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--param", "command=1"],
     "--param command does not apply"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=abc"], "is not a number"),
    (["--suspension", "passive", "--param", "k4000", "--param", "c=1"], "is not NAME=VALUE"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "k=5000", "--param", "c=1"], "given twice"),
    (["--suspension", "passive", "--param", "k=-4000", "--param", "c=1"], "stiffness k must be > 0"),
    (["--suspension", "skyhook", "--param", "k=4000", "--param", "c_sky=-1"], "c_sky must be >= 0"),
    (["--suspension", "mr", "--param", "k=4000", "--param", "command=-1"], "must be >= 0"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--mass", "0"], "mass must be > 0"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--duration", "500"], "record is 162 s long"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--parameter-set", "x"],
     "--parameter-set applies to --suspension mr only"),
    (["--suspension", "mr", "--param", "k=4000", "--param", "command=1", "--parameter-set", "nope"],
     "unknown parameter set 'nope'"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--excitation", "/no/such/file.csv"],
     "does not exist"),
    (["--suspension", "passive", "--param", "k=4000", "--param", "c=1", "--json", "/no/such/dir/out.json"],
     "does not exist"),
])
def test_bad_input_exits_2_with_one_line_and_no_traceback(argv, fragment, capsys):
    code, out, err = run(["simulate", *argv], capsys)
    assert code == 2
    assert fragment in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
