"""EN 15302 reference wheels A, B, H, I on rail A: Δr and tan γe curves for the README.

Needs ../shared/reference/en15302 beside the repository; writes docs/img/en15302_*.png and
prints tan γe at 2, 3, 4 and 6 mm.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from railcli.contact.conicity import equivalent_conicity  # noqa: E402
from railcli.contact.geometry import contact_table  # noqa: E402
from railcli.contact.profile import read_profile  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
REF = ROOT.parent / "shared" / "reference" / "en15302"


def main() -> None:
    rail = read_profile(REF / "rail_A.dat", "rail")
    y = np.round(np.arange(-150, 151) * 0.1, 1) * 1e-3
    amp = np.arange(1, 101) * 1e-4
    fig1, ax1 = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    fig2, ax2 = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for name in "ABHI":
        w = read_profile(REF / f"wheel_{name}.dat", "wheel")
        t = contact_table(w, rail, r0=0.46, flange_back=1.36, tape_offset=0.07,
                          track_gauge=1.435, gauge_height=0.014, rail_inclination=0.025,
                          rail_inclined_in_file=True, y=y)
        tg = equivalent_conicity(t, amp)
        ax1.plot(y * 1e3, t.delta_r * 1e3, label=f"wheel {name}")
        ax2.plot(amp * 1e3, tg, label=f"wheel {name}")
        pick = {a: float(np.interp(a * 1e-3, amp, tg)) for a in (2, 3, 4, 6)}
        print(f"wheel {name}: " + ", ".join(f"tanγe({a} mm) = {v:.3f}" for a, v in pick.items()))
    ref = np.loadtxt(REF / "E1_conicity.dat")
    ax2.fill_between(ref[:, 0], ref[:, 3], ref[:, 2], color="0.85", label="E1 Annex F band")
    dr = np.loadtxt(REF / "E1_delta_r.dat")
    ax1.plot(np.arange(-68, 69) * 0.1, dr, "k:", label="E1 reference")
    ax1.set_xlabel("wheelset lateral displacement y (mm)")
    ax1.set_ylabel("Δr = r_l − r_r (mm)")
    ax1.set_title("EN 15302 wheels on rail A (1435 / 1360 mm, 920 mm wheels)")
    ax2.set_xlabel("amplitude ŷ (mm)")
    ax2.set_ylabel("tan γe (Annex B)")
    ax2.set_ylim(0, 0.8)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend()
    out = ROOT / "docs" / "img"
    out.mkdir(parents=True, exist_ok=True)
    fig1.savefig(out / "en15302_delta_r.png", dpi=100)
    fig2.savefig(out / "en15302_conicity.png", dpi=100)
    print(out / "en15302_delta_r.png", out / "en15302_conicity.png")


if __name__ == "__main__":
    main()
