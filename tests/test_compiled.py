"""The compiled kernels' cache: one folder per version of the sources they are compiled from."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import platform_suspension
from platform_suspension._compiled import compiled_sources, sources_digest

PACKAGE = Path(platform_suspension.__file__).parent


def _copy(tmp_path):
    root = tmp_path / "package"
    shutil.copytree(PACKAGE, root, ignore=shutil.ignore_patterns("__pycache__", "data"))
    return root


def test_an_edit_of_a_compiled_source_names_a_new_folder_and_no_other_edit_does(tmp_path):
    root = _copy(tmp_path)
    before = sources_digest(root)
    assert before == sources_digest.__wrapped__(root)  # the same sources, the same key
    for python_only in ("report/tables.py", "simulation/structure.py", "simulation/structure_run.py",
                        "platforms/files.py"):
        with open(root / python_only, "a") as f:
            f.write("\n# an edit\n")
        assert sources_digest.__wrapped__(root) == before, python_only
    with open(root / "simulation" / "element_laws.py", "a") as f:  # a file the scheme inlines
        f.write("\n# an edit\n")
    edited = sources_digest.__wrapped__(root)
    assert edited != before
    with open(root / "models" / "bouc_wen.py", "a") as f:  # a model's law
        f.write("\n# an edit\n")
    assert sources_digest.__wrapped__(root) not in (before, edited)
    # A file that starts to define a compiled function joins, with what it imports.
    with open(root / "simulation" / "floor.py", "a") as f:
        f.write("\nfrom .._compiled import jit\nfrom ..iso2631 import weightings\n\n\n@jit()\ndef _twice(x):\n"
                "    return 2.0 * x\n")
    names = {str(p.relative_to(root)) for p in compiled_sources(root)}
    assert {"simulation/floor.py", "iso2631/__init__.py", "iso2631/weightings.py"} <= names


def test_the_compiled_sources_are_the_compiled_code_and_what_it_imports():
    names = {str(p.relative_to(PACKAGE)) for p in compiled_sources()}
    # Each file that defines compiled functions, and the modules the scheme reads constants from.
    assert {"simulation/scheme.py", "simulation/element_laws.py", "simulation/linear.py", "_compiled.py",
            "models/bouc_wen.py", "models/lugre.py", "models/skyhook.py", "models/passive.py",
            "models/end_stop.py", "models/damper_model.py"} <= names
    # Not the Python above them: platforms as data, runs, results, the study, reports.
    assert not {n for n in names if n.split("/")[0] in ("platforms", "study", "report", "cli", "excitation")}
    assert not {"simulation/structure.py", "simulation/structure_run.py", "simulation/plate.py",
                "simulation/engine.py"} & names


#: After the kernels `make kernels` compiles, a run of every kind (a unit and its batch, MR and
#: passive; the plate and its batches; a platform file; a damper test on read-only arrays) and
#: the number of compiled forms of each kernel: one each, or the first run compiles anew.
_EVERY_RUN = """
import json
import numpy as np
from platform_suspension.simulation.structure_run import compile_kernels, simulate_structure
from platform_suspension._compiled import cache_folder
from platform_suspension.simulation import scheme, linear, simulate, simulate_batch, stroke_response
from platform_suspension.simulation.plate import simulate_plate, simulate_plate_batch
from platform_suspension.models import MRBoucWen, Passive, Skyhook
from platform_suspension.models.plate import PlateSuspension
from platform_suspension.platforms.files import load_platform
from platform_suspension.excitation import excavator_cabin
compile_kernels()
r = excavator_cabin()
x = r.axis("x")
simulate(MRBoucWen(4000.0, 1.0), 220.0, x, 0.5, start=10.0)
simulate_batch(MRBoucWen(4000.0, 1.0), {"k": np.array([4000.0, 5000.0])}, 220.0, x, 0.5, start=10.0)
simulate_batch(Passive(4000.0, 1000.0), {"k": np.array([4000.0, 5000.0])}, 220.0, x, 0.5, start=10.0)
plate = PlateSuspension(x=Skyhook(4000.0, 1000.0), y=Skyhook(4000.0, 1000.0))
simulate_plate(plate, r, 0.5, start=10.0)
simulate_plate_batch(plate, {"k_x": np.array([4000.0, 5000.0])}, r, 0.5, start=10.0)
simulate_structure(load_platform("unit"), r, 0.5, start_s=10.0)
stroke = 0.01 * np.sin(np.arange(200) / 20.0)
stroke.setflags(write=False)
stroke_response(MRBoucWen(4000.0, 1.0), stroke, stroke, 1000.0)
print(json.dumps({"folder": cache_folder(), "forms": {k.__name__: len(k.signatures) for k in
                  (scheme.integrate, linear.run_linear)}}))
"""


def test_the_element_scheme_caches_in_this_versions_folder_and_every_run_finds_its_form():
    out = subprocess.run([sys.executable, "-c", _EVERY_RUN], capture_output=True, text=True, check=True)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    folder = Path(result["folder"])
    assert folder.name == f"platform_suspension-{sources_digest()[:16]}"
    for kernel in ("scheme.integrate", "linear.run_linear"):
        assert list(folder.rglob(f"{kernel}-*.nbi")), f"{kernel} is not cached there"
    assert result["forms"] == {"integrate": 1, "run_linear": 1}


def test_the_command_run_without_make_uses_the_checkouts_cache(tmp_path):
    """``make`` sets NUMBA_CACHE_DIR to the checkout's .numba_cache; a command run directly from
    the checkout's environment (no NUMBA_CACHE_DIR) must find the kernels there, not compile them
    again elsewhere."""
    import os

    checkout_cache = PACKAGE.parents[1] / ".numba_cache"
    checkout_cache.mkdir(exist_ok=True)
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    code = "from platform_suspension._compiled import cache_folder; print(cache_folder())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env,
                         cwd=tmp_path)
    assert Path(out.stdout.strip()) == checkout_cache / f"platform_suspension-{sources_digest()[:16]}"
