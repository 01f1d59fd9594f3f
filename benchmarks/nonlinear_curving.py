"""Benchmark: nonlinear steady-state curving of one truck over 30 curvatures (target < 2 s).

Prints the wall time of the continuation solve (0.5°..15°, 30 curvatures) for each truck of the
80 m/s comparison, with and without building the profile contact table, and the solver's work.
Run: ``python benchmarks/nonlinear_curving.py``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from railcli.case.loader import load_case
from railcli.curving.nonlinear import build_model, curving_table, solve_curving

CASES = Path(__file__).resolve().parents[1] / "cases"
FILES = ["c_80.toml", "r_80.toml", "cd_80.toml", "curving_nl/usd_80_half.toml",
         "curving_nl/usd_80_full.toml", "usd_80.toml"]


def main() -> None:
    D = np.linspace(0.5, 15.0, 30)
    print(f"{'case':28s} {'geometry':14s} {'table s':>8s} {'solve s':>8s} {'total s':>8s} "
          f"{'newton it':>9s} {'halvings':>8s}")
    worst = 0.0
    for rel in FILES:
        path = CASES / rel
        if not path.is_file():
            continue
        lc = load_case(path)
        t0 = time.perf_counter()
        model, _ = build_model(lc.case, lc.path.parent)
        t1 = time.perf_counter()
        best = np.inf
        for _ in range(3):
            t2 = time.perf_counter()
            sol = solve_curving(model, D)
            curving_table(model, sol)
            best = min(best, time.perf_counter() - t2)
        total = (t1 - t0) + best
        worst = max(worst, total)
        print(f"{lc.case.case.name:28s} {model.geom.describe()['geometry']:14s} {t1 - t0:8.3f} "
              f"{best:8.3f} {total:8.3f} {int(np.sum(sol.iterations)):9d} "
              f"{sol.stats['step_halvings']:8d}")
    print(f"slowest truck, 30 curvatures incl. contact table: {worst:.3f} s (target < 2 s)")


if __name__ == "__main__":
    main()
