"""The connection to a Dask cluster, for a run's evaluations and a sweep's runs alike.

Dask is the `cluster` extra (`pip install "shepherd-gp[cluster]"`); only `--dask` (or a
scenario's `parallel: {backend: dask}`) needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .errors import RunError

if TYPE_CHECKING:
    from distributed import Client

MISSING_EXTRA = '--dask needs the cluster extra: pip install "shepherd-gp[cluster]"'


def connect(address: str, workers: int | None = None) -> Client:
    """A client of the Dask scheduler at `address` (the caller closes it).

    RunError if `workers` is set (this machine's threads: a cluster's size is its
    workers'), if Dask is not installed, or if the scheduler cannot be reached.
    """
    if workers is not None:
        raise RunError("workers: applies to this machine; a Dask cluster's size is its workers'")
    try:
        from distributed import Client
    except ImportError:
        raise RunError(MISSING_EXTRA) from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError) as error:
        raise RunError(f"cannot reach the Dask scheduler at {address}: {error}") from None
