"""The compile step: the kernels compile in processes of their own, all at once; a failure is named."""

import pytest

from platform_suspension.simulation import precompile


def test_the_compile_step_runs_every_statement_and_names_a_failing_one():
    with pytest.raises(RuntimeError, match="no_such_module_here"):
        precompile.compile_in_parallel((("json",), ("no_such_module_here",)), ())
    with pytest.raises(RuntimeError, match="raise SystemExit"):
        precompile.compile_in_parallel((), ("raise SystemExit(3)",))
    assert precompile.compile_in_parallel((("json",),), ("pass",)) >= 0.0
