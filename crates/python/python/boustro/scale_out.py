"""Plan many maps on a Dask cluster (``dask.distributed``): one task per map file.

Each task reads its map on the worker (:func:`boustro.load_map`) and plans it
(:func:`boustro.plan`), so only paths travel to the workers and :class:`boustro.Plan`
objects (pickled) travel back. The workers must see the map files at the same paths
(a shared file system, or the same checkout on every machine). Plans are deterministic:
the same map and options give the same plan on any worker, in any order, as in one
process. See docs/scale-out.md.

This module needs no Dask to import; :func:`plan_files` and :func:`plan_folder` take a
``distributed.Client`` (``pip install 'boustro[dask]'``).
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Union

import boustro

PathLike = Union[str, Path]


def plan_file(
    path: PathLike,
    load: Optional[Mapping[str, Any]] = None,
    errors: str = "raise",
    **options: Any,
) -> Union["boustro.Plan", Exception]:
    """Read one map and plan it: ``boustro.plan(boustro.load_map(path, **load), **options)``.

    With ``errors="return"`` a map that cannot be read or planned gives its exception
    (``ValueError`` or ``OSError``, with the command line's message) instead of raising,
    so one bad map does not stop a run over thousands.
    """
    if errors not in ("raise", "return"):
        raise ValueError(f"errors={errors!r} (expected 'raise' or 'return')")
    try:
        return boustro.plan(boustro.load_map(path, **dict(load or {})), **options)
    except (ValueError, OSError) as e:
        if errors == "return":
            return e
        raise


def plan_files(
    client: Any,
    paths: List[PathLike],
    load: Optional[Mapping[str, Any]] = None,
    errors: str = "raise",
    **options: Any,
) -> List[Union["boustro.Plan", Exception]]:
    """Plan every map of ``paths`` on the cluster of ``client``, one task per map; the
    plans in the order of ``paths``.

    ``load`` holds the keyword arguments of :func:`boustro.load_map` (``tool_size``, ...),
    ``options`` those of :func:`boustro.plan` (``planner``, ``effort``, ...).
    """
    task = functools.partial(plan_file, load=dict(load or {}), errors=errors, **options)
    # pure=False: every map is planned once, even if two paths name one file
    futures = client.map(task, [str(p) for p in paths], pure=False)
    return client.gather(futures)


def plan_folder(
    client: Any,
    folder: PathLike,
    pattern: str = "*.map",
    load: Optional[Mapping[str, Any]] = None,
    errors: str = "raise",
    **options: Any,
) -> Dict[str, Union["boustro.Plan", Exception]]:
    """Plan every map in ``folder`` matching ``pattern`` (``glob``: ``"*.map"``,
    ``"**/*.yaml"``) on the cluster of ``client``: ``{path: plan}``, in sorted path order.
    """
    paths = sorted(str(p) for p in Path(folder).glob(pattern) if p.is_file())
    return dict(zip(paths, plan_files(client, paths, load=load, errors=errors, **options)))
