"""Write a run's results atomically: CSV tables, plots, ``case.resolved.toml``, ``run.json``.

Everything goes into a temporary sibling directory that replaces ``OUT/<case name>/`` only when
complete, so a failed run leaves earlier results untouched and no partial directory behind.
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from railcli.analyses.base import AnalysisResult, Figure, Table


def _cell(v: Any) -> Any:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return "" if math.isnan(f) else repr(f)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def write_csv(path: Path, table: Table) -> None:
    names = list(table.columns)
    cols = [table.columns[n] for n in names]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for row in zip(*cols, strict=True):
            w.writerow([_cell(v) for v in row])


def json_safe(v: Any) -> Any:
    """Convert numpy scalars/arrays and non-finite floats for JSON (NaN/inf -> null)."""
    if isinstance(v, dict):
        return {str(k): json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    if isinstance(v, np.ndarray):
        return json_safe(v.tolist())
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, Path):
        return str(v)
    return v


def save_figure(fig: Figure, directory: Path, formats: list[str], meta: dict[str, str]) -> list[Path]:
    """Save one figure in each format with case name, hash and version in its metadata."""
    import matplotlib.pyplot as plt

    paths = []
    for fmt in formats:
        path = directory / f"{fig.name}.{fmt}"
        if fmt == "png":
            md = {"Title": meta["title"], "Description": meta["description"],
                  "Software": meta["software"]}
        elif fmt == "pdf":
            md = {"Title": meta["title"], "Subject": meta["description"],
                  "Creator": meta["software"]}
        else:  # svg
            md = {"Title": meta["title"], "Description": meta["description"],
                  "Creator": meta["software"]}
        fig.figure.savefig(path, format=fmt, metadata=md, dpi=120)
        paths.append(path)
    plt.close(fig.figure)
    return paths


@contextlib.contextmanager
def staging_dir(final: Path) -> Iterator[Path]:
    """A temporary directory beside ``final`` that replaces it on success, vanishes on failure."""
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.tmp-", dir=final.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes 0700; results are for everyone to read
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if final.exists():
        old = final.parent / f".{final.name}.old-{os.getpid()}"
        if old.exists():
            shutil.rmtree(old)
        os.replace(final, old)
    os.replace(tmp, final)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_results(
    directory: Path, results: list[AnalysisResult], figures: list[Figure], formats: list[str],
    meta: dict[str, str],
) -> list[Path]:
    """Write every table and figure into ``directory``; return the files written."""
    written: list[Path] = []
    names: set[str] = set()
    for res in results:
        for t in res.tables:
            if t.name in names:
                raise ValueError(f"two tables are named {t.name!r}")
            names.add(t.name)
            p = directory / f"{t.name}.csv"
            write_csv(p, t)
            written.append(p)
    for fig in figures:
        if fig.data not in names:
            raise ValueError(f"plot {fig.name!r} names data table {fig.data!r}, which was not written")
        written.extend(save_figure(fig, directory, formats, meta))
    return written


def write_json(path: Path, data: dict[str, Any]) -> None:
    path.write_text(json.dumps(json_safe(data), indent=2, sort_keys=False) + "\n", encoding="utf-8")
