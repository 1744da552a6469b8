"""The compile step: the kernels compile in processes of their own, all at once; a failure is named."""

import pytest

from platform_suspension.errors import InputError
from platform_suspension.simulation import precompile
from platform_suspension.simulation.structure_run import compile_kernels


def test_the_compile_step_runs_every_statement_and_names_a_failing_one():
    with pytest.raises(RuntimeError, match="no_such_module_here"):
        precompile.compile_in_parallel(("import json", "import no_such_module_here"))
    assert precompile.compile_in_parallel(("import json", "pass")) >= 0.0
    assert len(precompile.COMPILE_STATEMENTS) == 2  # the scheme and the linear path, side by side


def test_an_unknown_part_is_refused():
    with pytest.raises(InputError, match="part 'plate' is unknown"):
        compile_kernels("plate")
