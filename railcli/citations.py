"""Papers and documents a run may rely on; analyses name them by key in their results."""

from __future__ import annotations

CITATIONS: dict[str, str] = {
    "narayanaswamy1998": (
        "S. Narayanaswamy, A Comparative Study of Modified Passenger Railway Vehicle Trucks, "
        "PhD thesis, Concordia University, Montreal, 1998."
    ),
    "wickens1965": (
        "A.H. Wickens, The dynamic stability of railway vehicle wheelsets and bogies having "
        "profiled wheels, Int. J. Solids Structures 1 (1965) 319-341."
    ),
    "wormley1984": (
        "D.N. Wormley, J.K. Hedrick, N.K. Cooperrider et al., design methodology for passenger "
        "railway trucks (thesis ref. [7]; source of Appendix E)."
    ),
    "iwnicki1998": (
        "S. Iwnicki (ed.), The Manchester Benchmarks for Rail Vehicle Simulation, Vehicle System "
        "Dynamics 30 (1998) 295-313."
    ),
}
