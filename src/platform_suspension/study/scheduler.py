"""Where batches of designs are evaluated: in process, or on a Dask cluster.

Work is split into tasks of one base motion (one axis of one record) and one block of
designs; each task runs the same compiled per-candidate kernel
(:class:`~platform_suspension.platforms.TwoUnitEvaluation`, i.e.
:func:`~platform_suspension.simulation.simulate_batch`), and the results are put back in the
order the tasks were made, so a run gives bit-identical numbers whatever the scheduler and
the number of workers.

* :class:`LocalScheduler` (``"local"``): in this process; each block is one parallel batch over
  the local cores (numba threads).
* :class:`DaskScheduler` (``"dask"``: a local cluster of 2 single-threaded worker processes on
  the loopback interface; ``"tcp://host:8786"``: an existing cluster). A base motion is sent
  to the workers once (scatter) and referred to by every task that needs it. Needs the
  optional ``distributed`` extra (``pip install "dask[distributed]"``).
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .platforms import SuspensionCase, TwoUnitEvaluation
from .platforms.base import unit_template

#: Names ``make_scheduler`` takes besides a cluster address.
SCHEDULERS = ("local", "dask")


@dataclass(frozen=True)
class UnitTask:
    """Everything one unit's evaluation needs except its base motion (small, picklable).

    Attributes
    ----------
    case : SuspensionCase
        Model, damper parameter set, force-size factor and design variables (their order is
        the column order of the designs).
    k_factor : float
        ``springs / 4``.
    mass : float
        Moving mass [kg].
    integration_time_s, start_s : float
        T of Eq. 28-29 and the window's start [s].
    weighting : str, default "Wd"
        Weighting of the acceleration.
    """

    case: SuspensionCase
    k_factor: float
    mass: float
    integration_time_s: float
    start_s: float
    weighting: str = "Wd"

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.case.variables)

    def evaluation(self, base) -> TwoUnitEvaluation:
        """The compiled batch evaluation of this unit on `base`."""
        return TwoUnitEvaluation(template_of(self.case, self.k_factor), self.names, self.mass, base,
                                 self.integration_time_s, start_s=self.start_s, weighting=self.weighting,
                                 k_factor=self.k_factor)


@functools.lru_cache(maxsize=32)
def template_of(case: SuspensionCase, k_factor: float):
    """The case's suspension model (built once per process)."""
    return unit_template(case, k_factor)


def evaluate_block(base, task: UnitTask, X) -> np.ndarray:
    """(f_acc [m/s^2], f_disp [m], peak relative displacement [m]) of each design of the block `X`
    on `base`, shape (n, 3).

    The unit of work of every scheduler.
    """
    from ..models import command_range_notices_silenced

    with command_range_notices_silenced():
        out = task.evaluation(base)(np.asarray(X, dtype=float))
    return np.column_stack([out["f_acc"], out["f_disp"], out["peak"]])


class Done:
    """A finished local task: its value, or the error it raised."""

    def __init__(self, fn, args) -> None:
        self.value, self.error = None, None
        try:
            self.value = fn(*args)
        except Exception as exc:  # re-raised by result(), where the caller decides
            self.error = exc


class LocalScheduler:
    """In this process; every block is one parallel batch over the local cores."""

    name = "local"
    n_workers = 1

    def share(self, obj):
        return obj

    def forget(self, handle) -> None:
        pass

    def submit(self, fn, *args):
        return Done(fn, args)

    def result(self, handle):
        if handle.error is not None:
            raise handle.error
        return handle.value

    def blocks(self, n: int) -> int:
        """Blocks to split `n` designs into (one: the batch is already parallel)."""
        return 1

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


#: Run by every worker of a local cluster as it starts: a Ctrl-C reaches the whole process
#: group, and only this process acts on it (its KeyboardInterrupt closes the cluster), so the
#: workers print no tracebacks of their own.
WORKER_IGNORES_INTERRUPTS = "import signal\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\n"


class DaskScheduler:
    """On a Dask cluster: a new local one (`address` None) or an existing one.

    Parameters
    ----------
    address : str, optional
        ``tcp://host:port`` of a running scheduler; None starts a local cluster on the
        loopback interface.
    n_workers : int, default 2
        Worker processes of a local cluster, one thread each (``NUMBA_NUM_THREADS=1``); they
        ignore SIGINT (:data:`WORKER_IGNORES_INTERRUPTS`), which this process handles.
    """

    name = "dask"

    def __init__(self, address: str | None = None, n_workers: int = 2) -> None:
        try:
            import logging

            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError('the dask scheduler needs the distributed extra, which is not installed; '
                             'pip install "dask[distributed]"') from None
        self.cluster = None
        if address is None:
            env = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
            if os.environ.get("NUMBA_CACHE_DIR"):
                env["NUMBA_CACHE_DIR"] = os.environ["NUMBA_CACHE_DIR"]
            self.cluster = LocalCluster(n_workers=int(n_workers), threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR,
                                        env=env, preload=[WORKER_IGNORES_INTERRUPTS])
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(address, timeout=10)
            except (OSError, TimeoutError) as exc:
                raise InputError(f"cannot reach the Dask scheduler at {address}: {exc}; start it or check the address") from None
        self.n_workers = max(1, len(self.client.scheduler_info().get("workers", {})))

    def share(self, obj):
        """Send `obj` to every worker once; tasks then refer to it."""
        return self.client.scatter(obj, broadcast=True, hash=False)

    def forget(self, handle) -> None:
        handle.release()

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def result(self, handle):
        return handle.result()

    def blocks(self, n: int) -> int:
        return max(1, min(int(n), self.n_workers))

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def make_scheduler(spec: str | None = "local"):
    """A scheduler from its name: ``"local"`` (default), ``"dask"`` or a ``tcp://`` address."""
    if spec is None or spec == "local":
        return LocalScheduler()
    if spec == "dask":
        return DaskScheduler()
    if isinstance(spec, str) and spec.startswith(("tcp://", "tls://")):
        return DaskScheduler(spec)
    raise InputError(f"unknown scheduler {spec!r}; use local, dask or a cluster address tcp://host:8786")


def split(n: int, blocks: int) -> list[slice]:
    """Consecutive slices of ``range(n)`` in `blocks` nearly equal parts (fixed order)."""
    size = max(1, math.ceil(n / max(1, blocks)))
    return [slice(i, min(n, i + size)) for i in range(0, n, size)]


class ScheduledEvaluation:
    """``evaluate(X)`` over several base motions at once: {"f_acc": (n_records, n), "f_disp": ...}.

    Parameters
    ----------
    scheduler : LocalScheduler or DaskScheduler
    bases : sequence of AxisMotion
        Shared once with the scheduler.
    tasks : sequence of UnitTask
        One per base (its window and unit).
    """

    def __init__(self, scheduler, bases, tasks) -> None:
        self.scheduler = scheduler
        self.handles = [scheduler.share(b) for b in bases]
        self.tasks = list(tasks)

    def per_base(self, X) -> np.ndarray:
        """Metrics of every design on every base, shape (n_bases, n, 3) [f_acc, f_disp, peak travel]."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        parts = split(X.shape[0], self.scheduler.blocks(X.shape[0]))
        futures = [[self.scheduler.submit(evaluate_block, h, t, X[p]) for p in parts]
                   for h, t in zip(self.handles, self.tasks)]
        return np.stack([np.vstack([self.scheduler.result(f) for f in row]) for row in futures])

    def close(self) -> None:
        for h in self.handles:
            self.scheduler.forget(h)
        self.handles = []
