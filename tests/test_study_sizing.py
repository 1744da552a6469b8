"""Damper sizing on the study's platform (study/sizing.py): the physics it must show."""

import json

import pytest
from click.testing import CliRunner

from platform_suspension.cli.damper import damper
from platform_suspension.errors import InputError
from platform_suspension.study.sizing import damper_sizing, default_force_scales
from platform_suspension.models import load_parameter_set

CALIBRATED_X = load_parameter_set("spencer_1997_sd1000_calibrated").force_scale


@pytest.fixture(scope="module")
def x_sizing():
    # Three sizes: the calibrated damper, one twice its size, the full-size SD-1000; one delay.
    return damper_sizing("x", force_scales=(CALIBRATED_X, 2 * CALIBRATED_X, 1.0), off_state_factors=None,
                         delays_s=(0.02,))


def test_full_size_sd1000_is_worse_than_passive(x_sizing):
    assert x_sizing.point(1.0).improvement_percent < 0


def test_calibrated_size_gives_the_studys_improvement(x_sizing):
    assert x_sizing.point(CALIBRATED_X).improvement_percent == pytest.approx(27.1, abs=3.0)


def test_improvement_peaks_above_the_calibrated_size(x_sizing):
    assert x_sizing.point(2 * CALIBRATED_X).improvement_percent > x_sizing.point(CALIBRATED_X).improvement_percent + 2
    assert x_sizing.peak.force_scale > CALIBRATED_X


def test_a_command_delay_costs_improvement(x_sizing):
    delayed, = x_sizing.delay_points
    assert delayed.delay_s == 0.02
    assert delayed.improvement_percent < x_sizing.point(CALIBRATED_X).improvement_percent - 3


def test_default_sweep_spans_the_required_range():
    scales = default_force_scales("x", CALIBRATED_X)
    assert len(scales) >= 8 and max(scales) == 1.0 and min(scales) <= 10 ** -1.5
    assert CALIBRATED_X in scales


def test_bad_sizing_inputs():
    with pytest.raises(InputError, match="direction"):
        damper_sizing("z")
    with pytest.raises(InputError, match="force scale must be > 0"):
        damper_sizing("x", force_scales=(0.0,))


def test_sizing_command_writes_json_and_figure(tmp_path):
    res = CliRunner().invoke(damper, ["sizing", "--direction", "y", "--out", str(tmp_path), "--scales", "0.3,1",
                                      "--off-state", "0.5", "--delays-ms", "none", "--generations", "5"])
    assert res.exit_code == 0, res.output
    doc = json.loads((tmp_path / "damper_sizing_y.json").read_text())
    assert [p["force_scale"] for p in doc["points"]] == [0.3, 1.0]
    assert set(doc["points"][0]) >= {"force_scale", "improvement_percent", "command", "command_at_bound"}
    assert len(doc["off_state_points"]) == 1 and doc["delay_points"] == []
    assert (tmp_path / "damper_sizing_y.png").stat().st_size > 10000
