"""The Monte Carlo on a ``dask.distributed`` cluster: the same chunks, run by the cluster's workers.

`run_distributed` connects a `distributed.Client` to a scheduler address, sends the study once
(``Client.scatter``) and one task per chunk (the chunk function it is given,
`lincoulomb.robust.montecarlo.run_chunk`), and
gathers the chunks as they finish. Each sample depends on (seed, index) only, so the result is
bit-identical to the in-process run whatever the workers, their number or the order the chunks
finish in.

Point it at a real cluster by starting a scheduler and workers where lincoulomb (the same
version) is installed, for example::

    dask scheduler                        # prints tcp://HOST:8786
    dask worker tcp://HOST:8786 --nthreads 1 --nworkers 8    # on every machine
    lincoulomb robust design.toml --scheduler tcp://HOST:8786

Dask is an optional dependency: ``pip install 'lincoulomb[dask]'``.
"""

from ..core.errors import ParameterError

__all__ = ["CONNECT_TIMEOUT", "run_distributed"]

#: How long to wait for the scheduler before giving up.
CONNECT_TIMEOUT = "10s"


def _client(address):
    try:
        from distributed import Client
    except ImportError:
        raise ParameterError("--scheduler", "needs Dask: pip install 'lincoulomb[dask]'") from None
    try:
        return Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ParameterError("--scheduler", f"cannot connect to {address!r} ({type(exc).__name__}: "
                                            f"{str(exc).splitlines()[0] if str(exc) else 'no answer'})") from None


def run_distributed(address, run_chunk, study, ranges, progress=None):
    """Run ``run_chunk(study, range, 1)`` for the chunks ``ranges`` ([start, stop) pairs) on the Dask scheduler
    at ``address``.

    Parameters
    ----------
    address : str or distributed.Client
        A scheduler address (``tcp://host:8786``, or a `LocalCluster`'s ``scheduler_address``), or a
        connected client (kept open).
    run_chunk : callable
        (study, indices, threads) -> the chunk's results (`lincoulomb.robust.montecarlo.run_chunk`).
    progress : callable, optional
        ``progress(done, total)`` as chunks complete.

    Returns
    -------
    list of dict
        The chunks of `lincoulomb.robust.montecarlo.run_chunk` (in completion order).
    """
    from distributed import as_completed

    own = isinstance(address, str)
    client = _client(address) if own else address
    try:
        shared = client.scatter(study, broadcast=True)
        futures = [client.submit(run_chunk, shared, range(start, stop), 1, pure=False) for start, stop in ranges]
        parts = []
        for done, future in enumerate(as_completed(futures, loop=client.loop), start=1):
            parts.append(future.result())
            if progress is not None:
                progress(done, len(futures))
        return parts
    finally:
        if own:
            client.close()
