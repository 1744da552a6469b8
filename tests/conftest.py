"""Shared fixtures."""

from pathlib import Path

import numpy as np
import pytest

# ----------------------------------------------------------------------------- measured records
# Realistic stand-ins for users' floor-vibration records (trams, loaders, excavators): gravity on
# z, sensor offsets and a slow drift on x and y, a narrow-band line near 2.4 Hz over broadband
# content, and a quiet stretch (the vehicle at a stop). Deterministic.


def _measured_arrays(fs=500.0, duration_s=120.0, seed=2631, gravity=9.81, quiet_s=(60.0, 75.0), level=1.0):
    from scipy.signal import butter, sosfiltfilt

    rng = np.random.default_rng(seed)
    n = int(round(duration_s * fs))
    t = np.arange(n) / fs
    sos = butter(4, [0.8, min(60.0, 0.4 * fs)], btype="bandpass", fs=fs, output="sos")
    envelope = np.ones(n)
    if quiet_s is not None:
        q0, q1 = quiet_s
        envelope[(t >= q0) & (t < q1)] = 0.03
    out = {}
    for k, (axis, offset, drift, line) in enumerate((("x", 0.31, 0.002, 0.35), ("y", -0.18, -0.0015, 0.25),
                                                      ("z", gravity, 0.0, 0.15))):
        f_line = 2.4 + 0.02 * k
        phase = rng.uniform(0, 2 * np.pi, 5)
        narrow = sum(np.sin(2 * np.pi * (f_line + 0.01 * (j - 2)) * t + phase[j]) for j in range(5)) / np.sqrt(2.5)
        broadband = sosfiltfilt(sos, rng.normal(size=n))
        broadband *= 0.3 / np.std(broadband)
        out[axis] = offset + drift * t + level * envelope * (line * narrow + broadband)
    return t, out


@pytest.fixture
def measured_arrays():
    """Factory: (t, {"x", "y", "z": acceleration [m/s^2]}) of a realistic measured record."""
    return _measured_arrays


@pytest.fixture
def write_headerless(tmp_path):
    """Factory: write columns to a header-less text file, `sep`-separated; return the path."""

    def write(columns, name="record.txt", sep=" ", fmt="%.6f"):
        path = tmp_path / name
        np.savetxt(path, np.column_stack(columns), fmt=fmt, delimiter=sep)
        return path

    return write


# ----------------------------------------------------------------------------- end of measured records


# ----------------------------------------------------------------------------- the embedded record
from platform_suspension import excitation  # noqa: E402


@pytest.fixture(scope="session")
def record():
    """The embedded synthetic excavator-cabin record (seed 1320, 400 samples/s, 162 s)."""
    return excitation.excavator_cabin()


# --------------------------------------------------------------------------- studies and records
# (fixtures of the study layer)


@pytest.fixture(scope="session")
def default_record():
    """The embedded synthetic cabin record (seed 1320, 162 s at 400 samples/s)."""
    from platform_suspension.study import default_record as record

    return record()


@pytest.fixture(scope="session")
def reproduction(tmp_path_factory):
    """The default reproduction (six optimisations on the embedded record), run once: its JSON and
    its printed output. Tests that use it share the xdist group "reproduction"."""
    import contextlib
    import io
    import json

    from platform_suspension.cli import main

    path = tmp_path_factory.mktemp("reproduction") / "table1.json"
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit) as exit_info:
        main(["reproduce", "--json", str(path), "--quiet"])
    assert exit_info.value.code == 0
    return json.loads(path.read_text()), out.getvalue()


#: The shared MR damper characterisation test (outside the package; tests that read it are skipped
#: where it is not found).
SHARED_SD1000_RECORD = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "sd1000_white_noise_test.csv"


@pytest.fixture(scope="session")
def shared_sd1000_test():
    """The shared SD-1000 white-noise test, read once per process: the tests that take it only read
    it, and share the xdist group "sd1000-record" so that one worker reads it."""
    from platform_suspension.identification import load_damper_test

    return load_damper_test(SHARED_SD1000_RECORD)


@pytest.fixture(scope="session")
def short_search():
    """Factory: ``short_search(study, generations, polish=False)`` is `study` with its search
    stopped after `generations` generations, polished or not, for a property that holds at any
    design the search finds, not at the optimum only."""
    from dataclasses import replace

    def shorten(study, generations, polish=False):
        return replace(study, termination=replace(study.termination, max_generations=generations),
                       algorithm=replace(study.algorithm, polish=polish))

    return shorten


@pytest.fixture(scope="session")
def two_unit_study():
    """The packaged two-unit paper study."""
    from platform_suspension.study import load_study

    return load_study("two-unit")


@pytest.fixture
def small_study(tmp_path):
    """Write a packaged paper study with a short window and a tiny search; return its path.

    Call ``small_study("two-unit")`` or ``small_study("plate-3dof")``. The file lives outside
    the package, so it is a user's study: it prints no paper values. Its numbers are not the
    study's; it runs end to end in seconds.
    """
    from platform_suspension.study import paper_study_file

    def make(name="two-unit", *, integration_time_s="4.0", window_start_s="2.0", population="5", generations="4"):
        text = paper_study_file(name).read_text()
        for old, new in (("integration_time_s = 20.0", f"integration_time_s = {integration_time_s}"),
                         ("window_start_s = 10.0", f"window_start_s = {window_start_s}"),
                         ("population_size = 10", f"population_size = {population}"),
                         ("max_generations = 60", f"max_generations = {generations}")):
            assert old in text
            text = text.replace(old, new)
        if 'compare_with = "two_unit.toml"' in text:
            text = text.replace('compare_with = "two_unit.toml"', 'compare_with = "small_two_unit.toml"')
            make("two-unit", integration_time_s=integration_time_s, window_start_s=window_start_s,
                 population=population, generations=generations)
        path = tmp_path / f"small_{name.replace('-', '_')}.toml"
        path.write_text(text)
        return path

    return make
