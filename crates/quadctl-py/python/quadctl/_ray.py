"""``Campaign.run_ray``: a campaign's draws as Ray tasks (docs/python.md §2).

The draws are cut into chunks (ranges of draw indices); each chunk is one ``ray.remote`` task
(``max_retries`` >= 2, so a task whose worker process dies is run again) that calls the Rust
batch function for its range and returns its rows as bytes, every number as its bits. The
driver gathers the chunks and sorts the rows, so the result equals ``Campaign.run`` bit for
bit: draw i depends only on the campaign's seed and i.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Optional, Tuple

RAY_MISSING = (
    "Campaign.run_ray needs Ray: pip install quadctl[ray] (or pip install ray); "
    "Campaign.run runs the same campaign on this machine without it"
)

#: Test hook: when set to a path, the first attempt of the chunk that starts at draw 0
#: creates that file and kills its own worker process (``os._exit``); the retry finds the
#: file and runs normally.
CRASH_ONCE_ENV = "QUADCTL_TEST_CRASH_FIRST_CHUNK_ONCE"

#: Each worker process keeps the campaigns it has loaded (by file name and text), so that a
#: worker running many chunks loads and checks a campaign once.
_LOADED: Dict[Tuple[str, str], Any] = {}


def _import_ray():
    try:
        import ray
    except ImportError as e:
        raise ImportError(RAY_MISSING) from e
    return ray


def _chunk_rows(file_name: str, text: str, start: int, stop: int) -> bytes:
    """The body of one Ray task: the rows of draws start … stop − 1 as bytes."""
    from . import _quadctl

    marker = os.environ.get(CRASH_ONCE_ENV)
    if marker and start == 0 and not os.path.exists(marker):
        with open(marker, "w") as f:
            f.write(f"killed the worker of chunk {start}..{stop} (pid {os.getpid()})\n")
        os._exit(1)
    key = (file_name, text)
    campaign = _LOADED.get(key)
    if campaign is None:
        campaign = _LOADED[key] = _quadctl.Campaign.from_text(file_name, text)
    return campaign._run_chunk(start, stop, jobs=1)


def run_ray(
    campaign,
    address: Optional[str] = None,
    chunk: int = 250,
    progress: Optional[Callable[[int, int], Any]] = None,
    max_retries: int = 3,
):
    """Runs ``campaign`` on a Ray cluster; returns what ``campaign.run()`` returns.

    ``address=None`` starts a local Ray on this machine (``num_cpus`` = its cores) unless one
    is running in this process already; an address (``"auto"``, ``"HOST:6379"``,
    ``"ray://HOST:10001"``) joins an existing cluster. ``chunk`` is the number of draws per
    task. ``progress(done_draws, total_draws)`` is called as chunks finish. A Ray started here
    is shut down at the end.
    """
    ray = _import_ray()
    if chunk < 1:
        raise ValueError(f"chunk must be >= 1, got {chunk}")
    if max_retries < 2:
        raise ValueError(f"max_retries must be >= 2, got {max_retries}")
    started = False
    if not ray.is_initialized():
        if address is None:
            ray.init(num_cpus=os.cpu_count() or 1, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
        started = True
    try:
        task = ray.remote(num_cpus=1, max_retries=max_retries, retry_exceptions=False)(
            _chunk_rows
        )
        file_name, text = campaign._file_name_and_text()
        draws = campaign.draws
        ranges = [(s, min(s + chunk, draws)) for s in range(0, draws, chunk)]
        pending = {
            task.remote(file_name, text, s, e): (s, e) for (s, e) in ranges
        }
        chunks: List[bytes] = []
        done = 0
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                s, e = pending.pop(ref)
                chunks.append(ray.get(ref))
                done += e - s
                if progress is not None:
                    progress(done, draws)
        return campaign._result_from_chunks(chunks)
    finally:
        if started:
            ray.shutdown()
