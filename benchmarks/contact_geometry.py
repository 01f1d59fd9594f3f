"""Benchmark: 301-position contact table for S1002 on UIC60 1:40 (target < 0.5 s)."""

from __future__ import annotations

import time

import numpy as np

from railcli.contact import generate
from railcli.contact.conicity import equivalent_conicity
from railcli.contact.geometry import contact_table


def main() -> None:
    w, r = generate.s1002(), generate.uic60()
    y = np.linspace(-0.015, 0.015, 301)
    kw = dict(r0=0.46, flange_back=1.36, tape_offset=0.07, track_gauge=1.435,
              gauge_height=0.014, rail_inclination=0.025, rail_inclined_in_file=False, y=y)
    contact_table(w, r, **kw)  # warm-up
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        t = contact_table(w, r, **kw)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    equivalent_conicity(t, np.arange(1, 101) * 1e-4)
    tc = time.perf_counter() - t0
    print(f"contact table, 301 positions, S1002/UIC60 1:40: best {min(times):.3f} s, "
          f"median {np.median(times):.3f} s (target < 0.5 s)")
    print(f"equivalent conicity, 100 amplitudes (Annex B): {tc * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
