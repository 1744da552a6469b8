"""The compiled kernels' cache: one folder per version of the sources they are compiled from."""

import shutil
import subprocess
import sys
from pathlib import Path

import platform_suspension
from platform_suspension._compiled import COMPILED_SOURCES, sources_digest

PACKAGE = Path(platform_suspension.__file__).parent


def _copy(tmp_path):
    root = tmp_path / "package"
    for folder in COMPILED_SOURCES + ("report",):
        shutil.copytree(PACKAGE / folder, root / folder, ignore=shutil.ignore_patterns("__pycache__", "data"))
    return root


def test_an_edit_of_a_compiled_source_names_a_new_folder_and_no_other_edit_does(tmp_path):
    root = _copy(tmp_path)
    before = sources_digest(root)
    assert before == sources_digest.__wrapped__(root)  # the same sources, the same key
    with open(root / "report" / "tables.py", "a") as f:  # outside models/ and simulation/
        f.write("\n# an edit\n")
    assert sources_digest.__wrapped__(root) == before
    with open(root / "simulation" / "element_laws.py", "a") as f:  # a file the scheme inlines
        f.write("\n# an edit\n")
    edited = sources_digest.__wrapped__(root)
    assert edited != before
    with open(root / "models" / "bouc_wen.py", "a") as f:  # a model's law
        f.write("\n# an edit\n")
    assert sources_digest.__wrapped__(root) not in (before, edited)


def test_the_element_scheme_caches_in_this_versions_folder():
    code = ("from platform_suspension.simulation.structure_run import compile_kernels\n"
            "from platform_suspension._compiled import cache_folder\n"
            "compile_kernels()\n"
            "print(cache_folder())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    folder = Path(out.stdout.strip())
    assert folder.name == f"platform_suspension-{sources_digest()[:16]}"
    for kernel in ("scheme.integrate", "scheme.integrate_batch", "linear.run_linear"):
        assert list(folder.rglob(f"{kernel}-*.nbi")), f"{kernel} is not cached there"
