"""Generate a dataset on dask.distributed: the mill once per operating point, cases in parallel.

The task graph: one *mill task* per operating point (a DEM run, cached on
disk by content hash under ``DIR/cache/mill``) and one *case task* per case
(three gearbox runs -> exact components -> one Zarr store), each case task
depending on its operating point's mill task. The driver (this process)
alone writes the manifest.

Workers are processes started with ``spawn`` (GNU OpenMP, used by the DEM
kernels, is not fork-safe); a LocalCluster is made with that method, and an
external scheduler's ``dask worker`` processes are fresh processes anyway.
A task uses at most the threads its worker was given (``--nthreads``): the
worker runs one case at a time (a per-process lock), with the DEM's threads
chosen by :func:`gearvib.threads.choose_threads` under that cap (one thread
for a small charge or on a busy machine).

Failures: a worker that dies mid-task is replaced and its task rerun by the
scheduler (``distributed.scheduler.allowed-failures``), other exceptions are
retried ``retries`` times; a case that fails on physics (DEM blow-up,
non-finite response) is recorded as ``failed`` with its reason and the others
go on. A rerun skips complete cases and retries failed ones.
"""

from __future__ import annotations

import os
import socket
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gearvib.chain import StageCache, components_stage, indicators_stage, mill_stage
from gearvib.dataset import store
from gearvib.dataset.design import Case, Design
from gearvib.errors import EngineError, ParameterError, check_workers
from gearvib.io import atomic_path, code_version, plain
from gearvib.mill.engines import NO_MILL
from gearvib.progress import Progress, fraction_progress
from gearvib.threads import choose_threads

#: retries of a task that raised (worker deaths are handled by the scheduler)
RETRIES = 2
#: environment variable for fault-injection tests: a file path; the first case task that
#: finds the file absent creates it and kills its own worker process (SIGKILL)
FAULT_ENV = "GEARVIB_FAULT_KILL_WORKER_ONCE"

#: how long generate waits for a --scheduler to answer
CONNECT_TIMEOUT = "20s"

_CASE_LOCK = threading.Lock()


def _worker_threads() -> int:
    try:
        from distributed import get_worker

        return max(1, int(get_worker().state.nthreads))
    except (ImportError, ValueError, AttributeError):
        return 1


def _peak_rss_mb() -> float:
    """Peak resident memory of this (worker) process so far [MB]."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _cache_dir(root: str, cache: str | None) -> Path:
    return Path(cache) if cache else Path(root) / "cache"


def mill_task(op_id: str, mill: Any, root: str, cache_dir: str | None = None) -> dict[str, Any]:
    """Worker side: the DEM record of one operating point (from the cache or computed)."""
    with _CASE_LOCK:
        cache = StageCache(_cache_dir(root, cache_dir))
        t0 = time.perf_counter()
        try:
            # the one thread policy, capped by the worker's --nthreads
            threads = choose_threads(mill.scene.n_balls, mill.run.threads,
                                     cap=_worker_threads())
            forces, summary = mill_stage(mill, cache=cache, threads=threads)
        except (EngineError, ParameterError, FloatingPointError) as exc:
            return {"op_id": op_id, "forces": None, "error": f"mill: {exc}",
                    "cached": False, "wall_s": time.perf_counter() - t0}
        return {"op_id": op_id, "forces": forces, "summary": summary, "error": None,
                "cached": bool(cache.hits.get("mill")), "wall_s": time.perf_counter() - t0,
                "mill_key": mill.key}


def case_task(case: Case, root: str, mill: dict[str, Any] | None, quick: bool,
              cache_dir: str | None = None) -> dict[str, Any]:
    """Worker side: components of one case, written as its Zarr store; returns its row."""
    fault = os.environ.get(FAULT_ENV)
    if fault and not os.path.exists(fault):
        Path(fault).write_text(str(os.getpid()))
        os.kill(os.getpid(), 9)
    with _CASE_LOCK:
        row = base_row(case, quick)
        row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
        forces = None
        if mill is not None:
            row["mill_wall_s"] = float(mill.get("wall_s", 0.0))
            row["mill_cached"] = bool(mill.get("cached", False))
            row["mill_key"] = mill.get("mill_key", "")
            if mill.get("error"):
                row.update(status="failed", error=mill["error"])
                return row
            forces = mill["forces"]
        t0 = time.perf_counter()
        try:
            comp = components_stage(case.gearbox, forces,
                                    cache=StageCache(_cache_dir(root, cache_dir)))
        except (EngineError, ParameterError, FloatingPointError, np.linalg.LinAlgError) as exc:
            row.update(status="failed", error=f"gearbox: {exc}",
                       gearbox_wall_s=time.perf_counter() - t0)
            return row
        if not all(np.all(np.isfinite(a)) for a in comp.as_dict().values()):
            row.update(status="failed", error="gearbox: non-finite response")
            return row
        t1 = time.perf_counter()
        info = comp.info
        row.update(
            status="complete", error="",
            gearbox_wall_s=t1 - t0,
            n_samples=int(comp.signal.shape[1]),
            mesh_frequency_hz=float(info.get("mesh_frequency_hz", np.nan)),
            cracked_rotation_hz=float(info.get("cracked_gear_rotation_hz", np.nan)),
            no_mill_torque_n_m=float(info.get("no_mill_torque_n_m", np.nan)),
            resistive_torque_n_m=_number(info.get("resistive_torque_n_m")),
            final_drive_ratio=_number(info.get("final_drive_ratio")),  # NaN without a mill
            mill_power_w=_number((mill or {}).get("summary", {}).get("power")),
            residual=comp.residual(),
        )
        row["features"] = _features(comp, case)  # indicators of each case, computed once
        row["indicators_wall_s"] = time.perf_counter() - t1
        t1 = time.perf_counter()
        record = {k: v for k, v in row.items() if k != "checksums"}
        sums = store.write_case(Path(root), case.case_id, comp.as_dict(), record)
        row["write_wall_s"] = time.perf_counter() - t1
        row["worker_peak_rss_mb"] = _peak_rss_mb()
        row["checksums"] = sums
        return row


def _number(x: Any) -> float:
    """``x`` as a float; NaN for None (a JSON-ready info turns NaN into None)."""
    return float("nan") if x is None else float(x)


def _features(comp: Any, case: Case) -> str:
    """The indicators of a case (:func:`gearvib.chain.indicators_stage`) as text; "" if refused."""
    try:
        feats = indicators_stage(comp.as_dict(), comp.fs, case.gearbox.gears,
                                 channels=comp.channels)
    except ParameterError:  # a record the indicators refuse (too short …): read as missing
        return ""
    return store.format_features(feats)


def base_row(case: Case, quick: bool) -> dict[str, Any]:
    """The manifest row of a case before it runs: every parameter, seeds, version."""
    return {
        **_param_values(case, quick), "status": "pending", "error": "",
        "code_version": code_version(),
        "mill_key": "", "mill_cached": False, "mill_wall_s": 0.0, "gearbox_wall_s": 0.0,
        "write_wall_s": 0.0, "indicators_wall_s": 0.0, "worker": "", "n_samples": 0,
        "mesh_frequency_hz": float("nan"), "cracked_rotation_hz": float("nan"),
        "no_mill_torque_n_m": float("nan"), "resistive_torque_n_m": float("nan"),
        "final_drive_ratio": float("nan"), "mill_power_w": float("nan"),
        "residual": float("nan"),
        "worker_peak_rss_mb": float("nan"), "checksums": {}, "features": "",
    } | _params_sha(case, quick)


def _params_sha(case: Case, quick: bool) -> dict[str, str]:
    """``params_sha256``: the checksum of the row's parameter columns (verify, readers)."""
    return {"params_sha256": store.params_checksum(_param_values(case, quick))}


def _param_values(case: Case, quick: bool) -> dict[str, Any]:
    v = case.values
    return {
        "case_id": case.case_id, "op_id": case.op_id,
        "tables": ",".join(case.tables), "fill": float(v["fill"]), "speed": float(v["speed"]),
        "ball_diameter": float(v["ball_diameter"]), "engine": v["engine"],
        "crack": float(v["crack"]), "rpm": float(v["rpm"]), "fs": float(v["fs"]),
        "duration": float(v["duration"]), "noise": float(v["noise"]),
        "eccentricity": float(v["eccentricity"]), "seed": int(v["seed"]),
        "noise_seed": int(case.gearbox.run.seed), "quick": bool(quick),
        "channels": ",".join(case.gearbox.channels),
        **case.gearbox.gears.as_dict(),  # teeth_in, teeth_out, cracked, rpm: the GearTrain
        "parameters": _json(plain(v)),
        "mill_settings": _json(plain({"run": case.mill.run, "engine": case.mill.engine})),
    }


def _json(obj: Any) -> str:
    import json

    return json.dumps(obj, sort_keys=True, default=str)


def _row_for_manifest(row: dict[str, Any]) -> dict[str, Any]:
    out = dict(row)
    if isinstance(out.get("checksums"), dict):
        out["checksums"] = _json(out["checksums"])
    return out


def generate(design: Design, out: str | Path, *, scheduler: str | None = None,
             workers: int = 1, progress: Progress = True, repair: bool = False,
             log: Callable[[str], None] = lambda m: None,
             cache: str | Path | None = None) -> dict[str, Any]:
    """Generate ``design`` into the dataset folder ``out`` (resuming what is there).

    Parameters
    ----------
    design : Design
        From :func:`gearvib.dataset.design.load_design`.
    out : path
        Dataset folder (created). A folder holding another design is refused.
    scheduler : str, optional
        Address of a running dask scheduler (``tcp://host:port``); default: a
        LocalCluster of ``workers`` spawned processes on this machine. The
        scheduler is asked before anything is written: an unreachable one
        leaves no folder behind.
    workers : int
        Worker processes of the LocalCluster (each gets cores // workers threads).
    progress : None, bool or callable
        :data:`gearvib.progress.Progress` over the cases: True (default) a bar
        on stderr, None/False silent, a callable receiving the fraction of the
        cases to run that is done.
    repair : bool
        Check every complete case against its checksums (as ``verify``) and
        every cache entry, and regenerate what is damaged (``--repair``).
        Without it a complete case is trusted once its manifest row matches
        the design and its store is present; a damaged cache entry is always
        recomputed when a case needs it.
    log : callable
        Receives one line per notable event.
    cache : path, optional
        Stage cache folder (default ``out/cache``); datasets sharing one share
        their DEM runs (``gearvib study``).

    Returns
    -------
    dict
        ``n_cases``, ``n_complete``, ``n_failed``, ``skipped`` (already complete),
        ``repaired`` (case ids regenerated or whose row was restored),
        ``cache_discarded`` (damaged cache entries removed), ``n_run`` (cases
        run now), ``cases_with_mill`` (of those, the cases on a DEM record),
        ``mill_runs`` (DEM runs they need), ``mill_computed``,
        ``mill_cache_hits`` (runs read from the cache), ``mill_hit_rate``
        (share of the cases run now whose DEM record was not computed for
        them: shared with another case or read from the cache), ``wall_s``,
        ``failures`` (case_id -> reason).
    """
    workers = check_workers(workers, "workers")
    root = Path(out)
    t0 = time.perf_counter()
    _check_folder(root, design)  # read-only: nothing is created yet
    client = None
    if scheduler is not None:
        check_scheduler_address(scheduler)
        client = _connect(scheduler)  # the scheduler answers before any folder exists
    try:
        return _generate(design, root, client, workers, progress, repair, log, t0,
                         None if cache is None else str(cache))
    finally:
        if client is not None:
            client.close()


def _check_folder(root: Path, design: Design) -> None:
    """Refuse ``out`` before any work: a file, or a folder holding something else."""
    if root.exists() and not root.is_dir():
        raise ParameterError("out", str(root), "must be a folder (it is a file)")
    if (root / store.INFO).exists():
        info = store.read_info(root)
        if info.get("design_hash") != design.design_hash:
            raise ParameterError(
                "out", str(root),
                f"holds dataset '{info.get('name')}' of another design"
                + (" (or of the other --quick setting)" if info.get("name") == design.name
                   else "") + "; choose an empty folder")
    elif root.is_dir() and any(p.name != ".lock" for p in root.iterdir()):
        raise ParameterError("out", str(root),
                             "must be an empty or new folder, or a dataset of this design")


def check_scheduler_address(address: str) -> str:
    """``address`` if it reads as a dask scheduler address, else ParameterError ``scheduler``.

    Examples
    --------
    >>> check_scheduler_address("tcp://127.0.0.1:8786")
    'tcp://127.0.0.1:8786'
    >>> check_scheduler_address("not a url")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    gearvib.errors.ParameterError: invalid scheduler = 'not a url': must be ...
    """
    valid = ("must be the address of a dask scheduler, PROTOCOL://HOST:PORT such as "
             "tcp://127.0.0.1:8786")
    if not isinstance(address, str) or not address or any(c.isspace() for c in address):
        raise ParameterError("scheduler", address, valid)
    from distributed.comm import registry
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, loc = parse_address(address, strict=False)
        if scheme not in registry.backends:
            raise ValueError(f"unknown protocol {scheme!r}")
        if scheme in ("tcp", "tls", "ws", "wss"):
            host, port = parse_host_port(loc)
            if not host or not 1 <= int(port) <= 65535:
                raise ValueError("host and a port in [1, 65535] needed")
    except (ValueError, TypeError) as exc:
        raise ParameterError("scheduler", address, f"{valid} ({exc})") from None
    return address


def _connect(scheduler: str):
    from distributed import Client

    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ParameterError("scheduler", scheduler,
                             f"must be the address of a running dask scheduler ({exc})") \
            from None
    try:
        client.wait_for_workers(1, timeout=60)
    except (OSError, TimeoutError) as exc:
        client.close()
        raise ParameterError("scheduler", scheduler,
                             f"must have at least one worker within 60 s ({exc})") from None
    return client


def _generate(design: Design, root: Path, client: Any, workers: int, progress: Progress,
              repair: bool, log: Callable[[str], None], t0: float,
              cache: str | None = None) -> dict[str, Any]:
    repaired: list[str] = []
    discarded: list[str] = []
    with store.generation_lock(root):
        _check_folder(root, design)
        if not (root / store.INFO).exists():
            store.write_info(root, {"name": design.name, "design_hash": design.design_hash,
                                    "quick": design.quick, "n_cases": len(design.cases),
                                    "code_version": code_version(),
                                    "created_unix": time.time()})
        if not (root / "design.toml").is_file() or repair:
            with atomic_path(root / "design.toml") as tmp:
                tmp.write_text(design.text)
        store.clean_temporaries(root)
        try:
            old = store.read_manifest(root)
        except ParameterError as exc:
            if not repair:
                raise
            log(f"manifest unusable ({exc.valid}); rebuilt from the design and the stores")
            old = None
        old_rows = {r["case_id"]: r for r in old.to_dict("records")} if old is not None \
            and len(old) else {}
        if repair:
            discarded = _discard_damaged_cache(root, log)
        rows: dict[str, dict[str, Any]] = {}
        todo: list[Case] = []
        for case in design.cases:
            want = _params_sha(case, design.quick)["params_sha256"]
            prev = old_rows.get(case.case_id)
            stored = store.read_record(root, case.case_id)
            row = None
            if (prev is not None and prev.get("status") == "complete" and stored is not None
                    and _trusted(prev, want)):
                row = prev
            elif (stored is not None and stored.get("status") == "complete"
                  and _trusted(stored, want)):
                # finished, but killed before the manifest was written (or its row was
                # dropped or edited): take the store's own record
                row = _row_for_manifest(stored)
                if prev is not None:
                    repaired.append(case.case_id)
                    log(f"case {case.case_id}: manifest row restored from its store")
            if row is not None and repair:
                why, _ = store.case_damage(root, row)
                if why is not None:
                    log(f"case {case.case_id}: {why}; regenerated")
                    row = None
            if row is None:
                if stored is not None or store.case_path(root, case.case_id).exists():
                    _remove_store(root, case.case_id)
                    if case.case_id not in repaired:
                        repaired.append(case.case_id)
                rows[case.case_id] = _row_for_manifest(base_row(case, design.quick))
                todo.append(case)
            else:
                rows[case.case_id] = row
        skipped = len(design.cases) - len(todo)
        store.write_manifest(root, [rows[c.case_id] for c in design.cases])
        log(f"dataset {design.name}: {len(design.cases)} cases, {skipped} already complete, "
            f"{len(todo)} to run")
        stats = {"mill_runs": 0, "mill_computed": 0, "mill_cache_hits": 0}
        failures: dict[str, str] = {}
        if todo:
            with fraction_progress(progress, desc=f"dataset {design.name}", total=len(todo),
                                   unit="case", leave=True) as update:
                _run_tasks(design, root, todo, rows, client, workers, update, stats,
                           failures, log, cache)
        n_complete = sum(1 for r in rows.values() if r["status"] == "complete")
        n_failed = sum(1 for r in rows.values() if r["status"] == "failed")
        with_mill = [c for c in todo if c.mill.engine != NO_MILL]
        served = len(with_mill) - stats["mill_computed"]
        return {
            "root": str(root), "name": design.name, "quick": design.quick,
            "n_cases": len(design.cases), "n_complete": n_complete, "n_failed": n_failed,
            "skipped": skipped, "n_run": len(todo), "cases_with_mill": len(with_mill),
            **stats, "repaired": repaired, "cache_discarded": discarded,
            "mill_hit_rate": (served / len(with_mill)) if with_mill else None,
            "wall_s": time.perf_counter() - t0, "failures": failures,
        }


def _trusted(row: dict[str, Any], want: str) -> bool:
    """A row whose parameters are the design's (its own checksum and the design's agree)."""
    return row.get("params_sha256") == want and store.params_checksum(row) == want


def _remove_store(root: Path, case_id: str) -> None:
    """Move a damaged or stale case store aside and delete it (the rename is atomic)."""
    import shutil
    import uuid

    p = store.case_path(root, case_id)
    if p.exists():
        trash = p.parent / f".tmp-{case_id}-bad-{uuid.uuid4().hex[:8]}"
        os.rename(p, trash)
        shutil.rmtree(trash, ignore_errors=True)


def _discard_damaged_cache(root: Path, log: Callable[[str], None]) -> list[str]:
    """Delete every cache entry that fails its checksum; their paths."""
    from gearvib.chain import read_cache_entry

    out = []
    for p in sorted((root / "cache").glob("*/*.npz")):
        _, why = read_cache_entry(p)
        if why is not None:
            p.unlink()
            out.append(str(p))
            log(f"cache entry {p}: {why}; discarded (recomputed when needed)")
    return out


def _local_cluster(workers: int):
    import dask
    from distributed import Client, LocalCluster

    threads = max(1, (os.cpu_count() or 1) // workers)
    with dask.config.set({"distributed.worker.multiprocessing-method": "spawn",
                          "distributed.worker.daemon": False}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=threads, processes=True,
                               host="127.0.0.1", dashboard_address=":0",
                               silence_logs=40)
    return Client(cluster), cluster


def _run_tasks(design: Design, root: Path, todo: list[Case], rows: dict[str, dict[str, Any]],
               client: Any, workers: int, update: Callable[[float], None],
               stats: dict[str, int], failures: dict[str, str],
               log: Callable[[str], None], cache: str | None = None) -> None:
    from distributed import as_completed

    cluster = None
    if client is None:
        client, cluster = _local_cluster(workers)
    try:
        mill_futs: dict[str, Any] = {}
        for case in todo:
            if case.mill.engine != NO_MILL and case.op_id not in mill_futs:
                mill_futs[case.op_id] = client.submit(
                    mill_task, case.op_id, case.mill, str(root), cache,
                    key=f"mill-{design.design_hash[:8]}-{case.op_id}", retries=RETRIES,
                    pure=False)
        stats["mill_runs"] = len(mill_futs)
        futs = {}
        for case in todo:
            mf = mill_futs.get(case.op_id)
            futs[client.submit(case_task, case, str(root), mf, design.quick, cache,
                               key=f"case-{case.case_id}", retries=RETRIES, pure=False)] = case
        seen_mills: set[str] = set()
        for n_done, fut in enumerate(as_completed(list(futs)), start=1):
            case = futs[fut]
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 - a task that failed after its retries
                row = base_row(case, design.quick)
                row.update(status="failed", error=f"task: {type(exc).__name__}: {exc}")
            if case.op_id in mill_futs and case.op_id not in seen_mills:
                seen_mills.add(case.op_id)
                if row.get("mill_cached"):
                    stats["mill_cache_hits"] += 1
                else:
                    stats["mill_computed"] += 1
            if row["status"] == "failed":
                failures[case.case_id] = row["error"]
                log(f"case {case.case_id} failed: {row['error']}")
            rows[case.case_id] = _row_for_manifest(row)
            store.write_manifest(root, [rows[c.case_id] for c in design.cases])
            update(n_done / len(futs))
    finally:
        if cluster is not None:  # a scheduler's client is closed by generate()
            client.close()
            cluster.close()
