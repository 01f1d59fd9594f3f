"""Linear stability: eigenvalues, modes and critical speeds (thesis §3.7, Chapter 5)."""

from railcli.stability.critical import CriticalSpeeds, build_system, critical_speeds
from railcli.stability.modes import ModeTracks, damping_ratio, frequency_hz, label_mode, track_modes

__all__ = [
    "CriticalSpeeds",
    "ModeTracks",
    "build_system",
    "critical_speeds",
    "damping_ratio",
    "frequency_hz",
    "label_mode",
    "track_modes",
]
