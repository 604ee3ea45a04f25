"""Independent tasks on Dask, for the dataset and sweep drivers (``grasp-dataset``,
``simulate --sweep``): the optional-dependency check, the three schedulers and the loop that
hands each finished task to the caller.

Execution (``scheduler``):

- ``None``: a :class:`distributed.LocalCluster` of ``workers`` single-threaded worker
  processes (default: the number of cores, at most one per task), started and shut down here;
- ``"synchronous"``: Dask's synchronous scheduler in this process (tests, debugging);
- any other string: the address of a running Dask scheduler (``tcp://host:8786``); its
  workers must be able to import contactmech.

Results come back as they finish, in any order; the drivers key them by task and sort, so
that their tables do not depend on the scheduler or the number of workers. Dask, distributed
and pyarrow are the ``datasets`` extra (``pip install 'contactmech[datasets]'``); their
absence is a :class:`~contactmech.errors.MissingExtraError`.

>>> out = {}
>>> run_tasks(pow, [(2, 3), (3, 2)], lambda i, r: out.update({i: r}), "synchronous")
>>> out
{0: 8, 1: 9}
"""

from __future__ import annotations

import importlib
import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from contactmech.errors import ContactMechError, InputError, MissingExtraError
from contactmech.validation import positive_int

__all__ = ["CONNECT_TIMEOUT", "EXTRA", "check_scheduler", "local_cluster", "require", "run_tasks"]

#: Seconds to wait for an existing scheduler (``scheduler=ADDRESS``) to answer.
CONNECT_TIMEOUT = 10.0
#: The optional dependencies' extra.
EXTRA = "datasets"


def require(module: str, purpose: str) -> Any:
    """Import ``module`` of the ``datasets`` extra, or raise :class:`MissingExtraError`
    naming ``purpose`` (``"grasp datasets"``)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(module.split(".")[0], EXTRA, purpose) from None


def check_scheduler(scheduler: Any, workers: Any) -> int | None:
    """Validate ``scheduler`` (None, ``"synchronous"`` or an address) and ``workers`` (a
    positive int, only with the local cluster); returns ``workers`` as an int or None."""
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise InputError("scheduler", scheduler, "must be 'synchronous' or a scheduler address")
    if workers is None:
        return None
    count = positive_int(workers, "workers")
    if scheduler is not None:
        raise InputError(
            "workers", workers, f"is for the local cluster, not with scheduler {scheduler!r}"
        )
    return count


def run_tasks(
    task: Callable[..., Any],
    args: Sequence[tuple[Any, ...]],
    done: Callable[[int, Any], None],
    scheduler: str | None = None,
    workers: int | None = None,
    shared: Sequence[Any] = (),
) -> None:
    """Run ``task(*shared_refs, *args[i])`` for every ``i`` and call ``done(i, result)`` as
    each finishes (synchronously: in order). ``shared``: objects every task takes, sent to
    the workers once (Dask ``scatter``) and passed before each task's own arguments.
    An ``ImportError`` on a worker (contactmech missing there) is a ``ContactMechError``.
    """
    if scheduler == "synchronous":
        dask = require("dask", "Dask tasks")
        delayed = dask.delayed(task, pure=True)
        for i, a in enumerate(args):
            done(i, dask.compute(delayed(*shared, *a), scheduler="synchronous")[0])
        return
    distributed = require("distributed", "Dask tasks")
    cluster = None
    if scheduler is None:
        cluster = local_cluster(min(workers or os.cpu_count() or 1, len(args)))
        client = distributed.Client(cluster)
    else:
        try:
            client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                "scheduler", scheduler, f"no Dask scheduler answers there ({exc})"
            ) from None
    try:
        refs = client.scatter(list(shared)) if shared else []
        futures = {client.submit(task, *refs, *a, pure=False): i for i, a in enumerate(args)}
        for future in distributed.as_completed(futures):
            try:
                result = future.result()
            except ImportError as exc:  # a worker of an existing cluster without contactmech
                raise ContactMechError(
                    f"a Dask worker cannot import what a task needs ({exc}): install "
                    f"contactmech[{EXTRA}] on every worker"
                ) from None
            done(futures[future], result)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def local_cluster(workers: int) -> Any:
    """``workers`` single-threaded worker processes whose ``PYTHONPATH`` finds this package
    (it may run from a source tree that is not installed). The tasks are independent and
    known up front, so the scheduler sends workers more than one at a time (worker saturation
    unlimited): a worker starts its next task without a round trip to the scheduler."""
    import logging

    import contactmech

    dask = require("dask", "Dask tasks")
    distributed = require("distributed", "Dask tasks")
    root = str(Path(contactmech.__file__).resolve().parent.parent)
    path = os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH", "")) if p)
    with dask.config.set({"distributed.scheduler.worker-saturation": math.inf}):
        return distributed.LocalCluster(
            n_workers=max(1, workers),
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
            env={"PYTHONPATH": path},
        )
