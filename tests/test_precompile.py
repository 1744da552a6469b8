"""The parallel compile step and the borrowed array views of the integrator's loop."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from platform_suspension.simulation import precompile
from platform_suspension.simulation.kernels import borrowed

SIMULATION = Path(precompile.__file__).parent


def test_every_kernel_module_is_in_a_compile_group():
    # A module whose kernels compile when it loads defines them with @laws_kernel (or a signature);
    # the shared helpers (kernels) load in every group's process.
    kernel_modules = {path.stem for path in SIMULATION.glob("*.py")
                      if re.search(r"^@(laws_kernel|jit)\([A-Za-z_]*signature", path.read_text(), re.M)}
    grouped = {name.rsplit(".", 1)[1] for group in precompile.KERNEL_GROUPS for name in group}
    assert {"unit_kernels"} <= kernel_modules
    assert kernel_modules - {"kernels"} <= grouped


def test_the_groups_load_on_their_own_without_the_element_scheme():
    # The point of the processes: the unit's does not compile the element scheme's kernels (every
    # platform file's and the plate's), which compile in a process of their own beside it.
    code = ("import sys, " + ", ".join(precompile.KERNEL_GROUPS[0])
            + "; print('platform_suspension.simulation.scheme' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_form_for_models_written_outside_the_package_waits_for_its_first_use():
    # Loading the groups compiles (or loads) the built-in models' form only; the form for laws
    # as function values compiles the first time a model written outside the package runs.
    modules = [name for group in precompile.KERNEL_GROUPS for name in group]
    code = ("import importlib, inspect\n"
            "from platform_suspension.simulation.kernels import LawsKernel\n"
            f"mods = [importlib.import_module(m) for m in {modules!r}]\n"
            "import platform_suspension.simulation.kernels as k\n"
            "found = [o for m in mods + [k] for _, o in inspect.getmembers(m) if isinstance(o, LawsKernel)]\n"
            "print(len(found), sum(o.laws_form_compiled for o in found), "
            "all(o.code_form.signatures for o in found))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    kernels, compiled, code_forms = out.stdout.split()
    assert int(kernels) >= 3 and compiled == "0" and code_forms == "True"


def test_a_failing_group_is_reported_by_name():
    with pytest.raises(RuntimeError, match="no_such_module_here"):
        precompile.compile_in_parallel((("json",), ("no_such_module_here",)))
    assert precompile.compile_in_parallel((("json",),)) >= 0.0


@njit
def _write_through(a):
    view = borrowed(a)
    view[1] = 5.0
    return view.sum(), view.shape[0]


def test_a_borrowed_view_is_the_same_memory():
    a = np.arange(4.0)
    total, n = _write_through(a)
    assert a[1] == 5.0 and total == 0.0 + 5.0 + 2.0 + 3.0 and n == 4
