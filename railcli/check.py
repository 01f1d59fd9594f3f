"""``railcli check``: run a case and compare its results with its ``[expect]`` table."""

from __future__ import annotations

from pathlib import Path

from rich.markup import escape

from railcli.analyses.base import RunContext, SolverError
from railcli.case.loader import CaseError, LoadedCase
from railcli.runner import AnalysisUnavailable, run_case


def _fmt(v: object) -> str:
    if v is None:
        return "null"
    if isinstance(v, float):
        return f"{v:.5g}"
    return str(v)


def check_case(loaded: LoadedCase, out_root: Path) -> tuple[list[tuple[str, ...]], int]:
    """Rows (case, result, expected, obtained, thesis, status, source) and the failure count."""
    case = loaded.case
    name = case.case.name
    try:
        outcome = run_case(loaded, out_root, RunContext(quiet=True))
    except CaseError:
        raise
    except Exception as exc:  # noqa: BLE001 - a failing analysis fails its expectations
        if not isinstance(exc, (SolverError, AnalysisUnavailable)):
            exc = f"{type(exc).__name__}: {exc}"
        rows = [
            (name, key, _fmt(e.value), escape(f"error: {exc}"), _fmt(e.thesis), "FAIL",
             escape(e.source))
            for key, e in case.expect.items()
        ]
        return rows, len(rows)
    rows, fails = [], 0
    for key, e in case.expect.items():
        if key not in outcome.scalars:
            rows.append((name, key, _fmt(e.value), "missing", _fmt(e.thesis), "FAIL",
                         escape(e.source)))
            fails += 1
            continue
        got = outcome.scalars[key]
        try:
            value = None if got is None else float(got)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            value = float("nan")
        ok = e.holds(value)
        fails += not ok
        tol = []
        if e.abs_tol is not None:
            tol.append(f"±{e.abs_tol:g}")
        if e.rel_tol is not None:
            tol.append(f"±{100 * e.rel_tol:g}%")
        rows.append((
            name, key, f"{_fmt(e.value)} {' / '.join(tol)}".strip(), _fmt(got), _fmt(e.thesis),
            "[green]pass[/]" if ok else "[bold red]FAIL[/]", escape(e.source),
        ))
    return rows, fails
