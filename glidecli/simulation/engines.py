"""Where the batches of ``glidecli montecarlo`` run: the project's process pool by default
(:func:`glidecli.processes.parallel_map`, in :func:`.montecarlo.run_plan`), or a Dask cluster
(the optional extra ``pip install 'glidecli[dask]'``):

- ``dask-local``: a LocalCluster of ``jobs`` worker processes, one thread each, started for
  the run and closed after it;
- ``tcp://HOST:PORT`` or a scheduler file (``dask scheduler --scheduler-file F``): a running
  cluster, reached within :data:`CONNECT_TIMEOUT` seconds or a clear error (not a hang);
  a worker must join within :data:`WORKER_TIMEOUT` seconds.

On connecting, every worker's glidecli, numpy and scipy versions are compared with this
process's: a worker that would compute with other code is refused (the CSV records the
versions).  Work goes out as batches of samples (one task per batch: Dask's cost per task
is of the order of a sample's), and the results come back to the same sorting as the local
pool's; Ctrl-C cancels the futures and closes the client.
"""
from __future__ import annotations

import os
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ..progress import SILENT, Progress

CONNECT_TIMEOUT = 5.0      # seconds to reach a scheduler
WORKER_TIMEOUT = 30.0      # seconds for a first worker to join it
POLL = 1.0                 # seconds between checks for Ctrl-C while the cluster works
ADDRESS = re.compile(r"(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})")


class SchedulerError(RuntimeError):
    """The Dask engine cannot run (no Dask installed, no scheduler, no worker, a worker of
    other versions); the command line exits 1 with the message."""


MAX_SCHEDULER_FILE = 1 << 20    # bytes: dask's scheduler file is a few hundred


def check_scheduler(value: object) -> str | None:
    """``value`` if it names an engine (``dask-local``, ``tcp://HOST:PORT``, ``tls://...``,
    HOST a name of the DNS's lengths, labels of 1 to 63 characters and 253 in all, or a
    bracketed IPv6 address); else a ValueError that says what is expected."""
    if value is None or value == "dask-local":
        return None if value is None else "dask-local"
    if not isinstance(value, str):
        raise ValueError(f"expected a string (dask-local or tcp://HOST:PORT), got "
                         f"{type(value).__name__}")
    match = ADDRESS.fullmatch(value)
    if not match or not 0 < int(match.group(3)) < 65536 or not _host(match.group(2)):
        raise ValueError(f"{_quoted(value)} is not a scheduler: dask-local, or tcp://HOST:PORT "
                         "with a host name or address and a port from 1 to 65535")
    return value


def _host(host: str) -> bool:
    """Whether ``host`` can name a machine: a bracketed IPv6 address, an IPv4 address (every
    label a number: each at most 255), or a name whose labels are 1 to 63 characters, none
    starting or ending with a hyphen, and which is at most 253 in all."""
    import ipaddress

    if host.startswith("["):
        try:
            return ipaddress.ip_address(host[1:-1]).version == 6
        except ValueError:
            return False
    labels = host.split(".")
    if all(label.isdigit() for label in labels):           # a dotted quad, or no name
        try:
            return ipaddress.ip_address(host).version == 4
        except ValueError:
            return False
    return len(host) <= 253 and all(0 < len(label) <= 63 and label[0] != "-" != label[-1]
                                    for label in labels)


def _quoted(value: str) -> str:
    """``value`` as a message quotes it: at most 60 characters."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def scheduler_address(path: str) -> str:
    """The address in the scheduler file ``path`` (the JSON that ``dask scheduler
    --scheduler-file`` writes), checked as :func:`check_scheduler` checks an address; a
    :class:`SchedulerError` naming the file when it is missing, not a regular file (a named
    pipe is never opened: it could block), larger than :data:`MAX_SCHEDULER_FILE`, not JSON
    or without an address."""
    import json
    import stat

    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise SchedulerError(f"{path}: no such scheduler file (dask scheduler "
                             "--scheduler-file F writes it)") from None
    except (OSError, ValueError) as err:
        raise SchedulerError(f"{path}: cannot read the scheduler file: "
                             f"{getattr(err, 'strerror', None) or err}") from None
    if not stat.S_ISREG(mode):
        kind = ("a folder" if stat.S_ISDIR(mode) else "a named pipe" if stat.S_ISFIFO(mode)
                else "not a regular file")
        raise SchedulerError(f"{path}: {kind}, not a scheduler file (dask scheduler "
                             "--scheduler-file F writes it)")
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_SCHEDULER_FILE + 1)
    except OSError as err:
        raise SchedulerError(f"{path}: cannot read the scheduler file: "
                             f"{err.strerror or err}") from None
    if len(data) > MAX_SCHEDULER_FILE:
        raise SchedulerError(f"{path}: larger than {MAX_SCHEDULER_FILE >> 20} MB: not a "
                             "scheduler file")
    try:
        info = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as err:
        reason = " ".join(str(err).split())[:80]
        raise SchedulerError(f"{path}: not a scheduler file (not JSON: {reason})") from None
    address = info.get("address") if isinstance(info, dict) else None
    if not isinstance(address, str):
        raise SchedulerError(f"{path}: not a scheduler file (no \"address\" string in it)")
    try:
        return check_scheduler(address) or address
    except ValueError as err:
        raise SchedulerError(f"{path}: its address: {err}") from None


def _dask() -> Any:
    try:
        import distributed
    except ImportError:
        raise SchedulerError("--scheduler needs Dask's distributed scheduler, an optional "
                             "extra: pip install 'glidecli[dask]'") from None
    return distributed


def worker_versions() -> tuple[str, str, str]:
    """(glidecli, numpy, scipy) versions of the process it runs in (a worker)."""
    from .montecarlo import versions

    v = versions()
    return v["glidecli"], v["numpy"], v["scipy"]


def _check_versions(client: Any) -> None:
    mine = worker_versions()
    theirs = client.run(worker_versions)
    for worker, found in sorted(theirs.items()):
        if tuple(found) != mine:
            raise SchedulerError(
                f"the Dask worker {worker} runs glidecli {found[0]}, numpy {found[1]}, scipy "
                f"{found[2]}; this process glidecli {mine[0]}, numpy {mine[1]}, scipy "
                f"{mine[2]}: install the same versions on the workers")


@contextmanager
def dask_client(scheduler: str | None, scheduler_file: str | None = None,
                jobs: int = 1) -> Iterator[Any]:
    """A connected, checked Dask client (and its LocalCluster for ``dask-local``), closed
    on leaving."""
    distributed = _dask()
    import logging

    logging.getLogger("distributed").setLevel(logging.ERROR)
    cluster = None
    try:
        if scheduler == "dask-local":
            cluster = distributed.LocalCluster(n_workers=jobs, threads_per_worker=1,
                                               processes=True, dashboard_address=None,
                                               silence_logs=logging.ERROR)
            client = distributed.Client(cluster)
        else:
            client = _connect(distributed, scheduler, scheduler_file)
    except BaseException:
        if cluster is not None:
            cluster.close()
        raise
    try:
        try:
            client.wait_for_workers(1, timeout=WORKER_TIMEOUT)
        except (TimeoutError, OSError):
            raise SchedulerError(f"no Dask worker joined the scheduler within "
                                 f"{WORKER_TIMEOUT:g} s (start one: dask worker "
                                 "ADDRESS)") from None
        _check_versions(client)
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _connect(distributed: Any, scheduler: str | None, scheduler_file: str | None) -> Any:
    what = scheduler
    try:
        if scheduler_file is not None:
            scheduler = scheduler_address(scheduler_file)
            what = f"{scheduler} (from {scheduler_file})"
        try:
            return distributed.Client(scheduler, timeout=CONNECT_TIMEOUT)
        except TypeError:
            if not str(scheduler).startswith("tls://"):
                raise
            # Dask's TLS needs its certificates configured (a TypeError without them)
            raise SchedulerError(f"{what}: a tls:// scheduler needs Dask's TLS configuration "
                                 "(distributed.comm.tls.ca-file and client's cert and key in "
                                 "the Dask config), which is not set") from None
    except SchedulerError:
        raise
    except (OSError, TimeoutError, ValueError) as err:      # (a UnicodeError is one)
        raise SchedulerError(f"cannot reach the Dask scheduler at {what} within "
                             f"{CONNECT_TIMEOUT:g} s ({type(err).__name__}: "
                             f"{' '.join(str(err).split())[:120]})") from None


def dask_mapper(client: Any, progress: Progress = SILENT,
                workers: int = 1) -> Callable[..., Iterator[Any]]:
    """A mapper for :func:`.montecarlo.run_plan`: one Dask task per batch, results yielded in
    the order of the batches as soon as each and those before it are done, at most
    :func:`.montecarlo.look_ahead` tasks submitted beyond the next one due (the results
    that wait for an earlier one are never more, whatever the batches), progress as they
    finish, Ctrl-C honoured every :data:`POLL` s."""
    from ..interrupts import checkpoint
    from .montecarlo import look_ahead

    distributed = _dask()

    def mapper(function: Callable[..., Any], batches: list[Any]) -> Iterator[Any]:
        window = look_ahead(workers, len(batches[0]) if batches else 1)
        index: dict[Any, int] = {}
        ready: dict[int, Any] = {}
        pending: set[Any] = set()
        submitted = following = 0
        try:
            while following < len(batches):
                while submitted < len(batches) and submitted < following + window:
                    future = client.submit(function, batches[submitted], pure=False)
                    index[future.key] = submitted
                    pending.add(future)
                    submitted += 1
                try:
                    done, pending = distributed.wait(pending, timeout=POLL,
                                                     return_when="FIRST_COMPLETED")
                except TimeoutError:
                    done = set()
                checkpoint()
                if not done:
                    progress.beat()
                for future in done:
                    k = index.pop(future.key)
                    ready[k] = future.result()
                    progress.advance(len(batches[k]))
                while following in ready:
                    yield ready.pop(following)
                    following += 1
        except BaseException:
            client.cancel(list(pending))
            raise
    return mapper


def execute(plan: Any, samples: int | None = None, seed: int | None = None,
            batch: int | None = None, jobs: int = 1, scheduler: str | None = None,
            scheduler_file: str | None = None, progress: Progress = SILENT,
            sink: Any = None) -> Any:
    """Run ``plan`` (:func:`.montecarlo.run_plan`) on the engine named: the process pool
    (``scheduler`` None), a LocalCluster (``dask-local``) or a running cluster (an address or
    ``scheduler_file``); an :class:`.montecarlo.Outcome`, its per-sample table written to
    ``sink`` as the batches came back (default: an anonymous temporary file)."""
    from .montecarlo import run_plan

    check_scheduler(scheduler)
    if scheduler_file is not None:
        if not isinstance(scheduler_file, (str, os.PathLike)):
            raise ValueError(f"scheduler_file: expected a path, got "
                             f"{type(scheduler_file).__name__}")
        scheduler_file = os.fspath(scheduler_file)
    if scheduler is None and scheduler_file is None:
        return run_plan(plan, samples, seed, batch, jobs, progress, sink=sink)
    if scheduler is not None and scheduler_file is not None:
        raise ValueError("give a scheduler or a scheduler file, not both")
    with dask_client(scheduler, scheduler_file, jobs) as client:
        workers = len(client.scheduler_info().get("workers", {})) or 1
        return run_plan(plan, samples, seed, batch, workers, progress,
                        mapper=dask_mapper(client, progress, workers),
                        engine="dask-local" if scheduler == "dask-local" else "dask",
                        sink=sink)
