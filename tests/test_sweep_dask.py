"""The Dask executor on a local cluster of two workers: same results, same checkpoint semantics."""

from __future__ import annotations

import pytest
import sweep_fake

pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed (railcli[dask])")

from railcli.sweep.executors import DaskExecutor  # noqa: E402
from railcli.sweep.study import plan_sweep, run_sweep  # noqa: E402

GRID = ["truck.K_b=1e5:1e7:5:log", "wheel_rail.conicity=0.1,0.2,0.45"]


def test_dask_local_cluster_matches_serial_and_resumes(monkeypatch, tmp_path) -> None:  # noqa: ANN001
    sweep_fake.register(monkeypatch)
    case = sweep_fake.write_case(tmp_path)
    serial = run_sweep(plan_sweep(case, GRID), tmp_path / "serial", jobs=1)

    class Stop(Exception):
        pass

    def progress(total: int, done: int):  # noqa: ANN202
        count = [0]

        def advance(k: int) -> None:
            count[0] += k
            if count[0] >= 6:
                raise Stop
        return advance

    with pytest.raises(Stop):  # interrupted after some tasks came back from the workers
        run_sweep(plan_sweep(case, GRID), tmp_path / "dask", jobs=2, executor="dask",
                  block_size=2, progress=progress)
    out = run_sweep(plan_sweep(case, GRID), tmp_path / "dask", jobs=2, executor="dask",
                    block_size=2, resume=True)
    assert out.resumed >= 6 and out.resumed + out.evaluated == 15
    strip = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in out.rows]
    assert strip == [{k: v for k, v in r.items() if k != "wall_time_s"} for r in serial.rows]
    assert out.counts == {"ok": 10, "solver_error": 5}


def test_dask_executor_reports_two_workers() -> None:
    ex = DaskExecutor(None, jobs=2)
    try:
        assert ex.workers == 2 and ex.describe()["executor"] == "dask"
        outs = sorted(ex.run(abs, [-1, -2, -3]))
        assert outs == [(0, 1, None), (1, 2, None), (2, 3, None)]
    finally:
        ex.close()
