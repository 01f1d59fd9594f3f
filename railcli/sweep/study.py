"""A whole sweep: load and validate, execute with a checkpoint, write ``OUT/<name>_sweep/``.

Output (written atomically, like a run): ``sweep.csv`` (one row per point: swept parameters with
their units, every scalar result, ``status``, ``message``, ``wall_time_s``), ``sweep.json``
(provenance as ``run.json``, grid definition, timing) and the plots.  The checkpoint lives in
``OUT/.sweep-<name>/checkpoint.jsonl`` so it survives a kill and ``--resume`` finds it.
"""

from __future__ import annotations

import os
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from railcli.analyses.base import Table
from railcli.case.loader import LoadedCase, load_case
from railcli.case.schema import Case
from railcli.citations import CITATIONS
from railcli.output import provenance as prov
from railcli.output.writer import save_figure, staging_dir, write_csv, write_json
from railcli.sweep.engine import LOST, TIMING_COLUMNS, Checkpoint, execute
from railcli.sweep.executors import make_executor
from railcli.sweep.grid import Grid, Mode, grid_for, sweep_sha256, validate_points
from railcli.sweep.plots import sweep_figures


@dataclass
class SweepPlan:
    """A validated sweep, ready to run."""

    loaded: LoadedCase
    grid: Grid
    overrides: list[str]
    sweep_id: str
    #: the validated case of every point
    cases: list[Case] = field(default_factory=list, repr=False)

    @property
    def case(self) -> Case:
        return self.loaded.case


@dataclass
class SweepOutcome:
    directory: Path
    n_points: int
    counts: dict[str, int]
    wall_time_s: float
    evaluated: int
    resumed: int
    rows: list[dict[str, Any]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def plan_sweep(
    case_path: str | Path, grid: Sequence[str] = (), overrides: Sequence[str] = (),
    mode: Mode | None = None,
) -> SweepPlan:
    """Load the case with ``overrides``, build the grid and validate every point (CaseError)."""
    loaded = load_case(case_path, list(overrides))
    g = grid_for(loaded.case, list(grid), mode)
    cases = validate_points(loaded.case, g.points, str(case_path))
    return SweepPlan(loaded, g, list(overrides),
                     sweep_sha256(loaded.case, g, loaded.case.case.analysis), cases)


def sweep_rows(grid: Grid, records: Sequence[dict[str, Any] | None]) -> tuple[list[dict], list[str]]:
    """Rows of sweep.csv in point order, and the scalar result names (first-seen order)."""
    names: dict[str, None] = {}
    for rec in records:
        if rec is not None:
            names.update(dict.fromkeys(rec["scalars"]))
    rows = []
    for p, rec in zip(grid.points, records, strict=True):
        rec = rec or {"status": LOST, "message": "not evaluated", "scalars": {}, "wall_time_s": 0.0}
        row: dict[str, Any] = {c: p[path] for c, path in zip(grid.columns, grid.paths, strict=True)}
        row.update({n: rec["scalars"].get(n) for n in names})
        row.update(status=rec["status"], message=rec["message"], wall_time_s=rec["wall_time_s"])
        rows.append(row)
    return rows, list(names)


def _table(rows: list[dict[str, Any]]) -> Table:
    cols = list(rows[0]) if rows else []
    return Table("sweep", {c: [r[c] for r in rows] for c in cols})


def run_sweep(
    plan: SweepPlan,
    out_root: str | Path | None = None,
    *,
    jobs: int | None = None,
    executor: str = "local",
    scheduler: str | None = None,
    resume: bool = False,
    contour: Sequence[str] = (),
    block_size: int | None = None,
    progress: Callable[[int, int], Callable[[int], None]] | None = None,
) -> SweepOutcome:
    """Execute ``plan`` and write ``OUT/<case name>_sweep/``.

    ``progress(total, already_done)`` may return a callback advanced by each finished count.
    """
    case = plan.case
    root = Path(out_root) if out_root is not None else Path(case.output.directory)
    name = case.case.name
    final = root / f"{name}_sweep"
    ckpt_path = root / f".sweep-{name}" / "checkpoint.jsonl"
    n = len(plan.grid)
    ex = make_executor(executor, jobs, scheduler)  # before any progress thread (fork safety)
    t0 = time.perf_counter()
    try:
        ckpt = Checkpoint(ckpt_path, plan.sweep_id, n, resume)
        resumed = sum(1 for i in ckpt.done if 0 <= i < n)
        advance = progress(n, resumed) if progress else None
        try:
            records = execute(
                case, plan.grid.points, ex, checkpoint=ckpt, block_size=block_size,
                on_records=(lambda recs: advance(len(recs))) if advance else None,
                cases=plan.cases or None,
            )
        finally:
            ckpt.close()
        ex_info = ex.describe()
    finally:
        ex.close()
    wall = time.perf_counter() - t0
    rows, result_names = sweep_rows(plan.grid, records)
    counts = dict(sorted(Counter(r["status"] for r in rows).items()))
    evaluated = n - resumed

    figures, warnings = [], []
    chosen = list(contour) or list(case.sweep.contour if case.sweep else [])
    if case.output.plots:
        figures, warnings = sweep_figures(plan.grid, rows, result_names, chosen,
                                          title=f"{name}: sweep of {n} points")
    env = prov.environment()
    meta = {"title": f"railcli sweep {name}",
            "description": f"sweep {name}; sweep sha256 {plan.sweep_id}; "
                           f"railcli {env['railcli_version']}",
            "software": f"railcli {env['railcli_version']}"}
    loaded = plan.loaded
    with staging_dir(final) as tmp:
        write_csv(tmp / "sweep.csv", _table(rows))
        written = [tmp / "sweep.csv"]
        for fig in figures:
            written.extend(save_figure(fig, tmp, case.output.formats, meta))
        from railcli.runner import resolved_toml

        resolved = resolved_toml(case)
        (tmp / "case.resolved.toml").write_text(resolved, encoding="utf-8")
        written.append(tmp / "case.resolved.toml")
        doc = {
            "case": name,
            "analyses": list(case.case.analysis),
            "grid": plan.grid.definition(),
            "results": result_names,
            "columns": {"parameters": plan.grid.columns, "results": result_names,
                        "status": ["status", "message"], "timing": list(TIMING_COLUMNS)},
            "summary": {"n_points": n, "status": counts},
            "timing": {
                "wall_time_s": wall,
                "evaluated_points": evaluated,
                "resumed_points": resumed,
                "points_per_s": evaluated / wall if wall > 0 and evaluated else None,
                **ex_info,
            },
            "plots": [{"file": f.name, "data": f"{f.data}.csv"} for f in figures],
            "warnings": warnings,
            "citations": {"narayanaswamy1998": CITATIONS.get("narayanaswamy1998",
                                                             "narayanaswamy1998")},
            "checkpoint": str(ckpt_path.resolve()),
            "provenance": {
                **env,
                "command_line": prov.command_line(),
                "timestamp_utc": prov.utc_now(),
                "case_file": str(loaded.path),
                "case_sha256": prov.sha256_file(loaded.path),
                "extends": [{"file": str(p), "sha256": prov.sha256_file(p)}
                            for p in loaded.sources],
                "overrides": plan.overrides,
                "resolved_case_sha256": prov.sha256_text(resolved),
                "sweep_sha256": plan.sweep_id,
                "pid": os.getpid(),
            },
            "files": [{"file": p.name, "sha256": prov.sha256_file(p)} for p in sorted(written)],
        }
        write_json(tmp / "sweep.json", doc)
    return SweepOutcome(final, n, counts, wall, evaluated, resumed, rows, warnings)
