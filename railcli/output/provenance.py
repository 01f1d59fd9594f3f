"""Provenance: what produced a result, recorded in ``run.json`` and ``sweep.json``."""

from __future__ import annotations

import datetime as _dt
import hashlib
import platform
import subprocess
import sys
from pathlib import Path
from typing import Any

import railcli


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 16), b""):
            h.update(chunk)
    return h.hexdigest()


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def git_commit() -> str | None:
    """Commit of the railcli source tree, with '-dirty' when it has local changes; None if unknown."""
    src = Path(railcli.__file__).resolve().parent.parent
    try:
        out = subprocess.run(
            ["git", "-C", str(src), "rev-parse", "HEAD"],
            capture_output=True, text=True, timeout=5, check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(src), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True, text=True, timeout=5, check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{out}-dirty" if dirty else out


def _version(mod: str) -> str | None:
    try:
        return __import__(mod).__version__
    except Exception:  # noqa: BLE001 - provenance must never fail a run
        return None


_COMMIT: list[str | None] = []


def environment() -> dict[str, Any]:
    """railcli version, git commit, platform and library versions (cached per process)."""
    if not _COMMIT:
        _COMMIT.append(git_commit())
    return {
        "railcli_version": railcli.__version__,
        "git_commit": _COMMIT[0],
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": _version("numpy"),
        "scipy": _version("scipy"),
        "matplotlib": _version("matplotlib"),
        "pydantic": _version("pydantic"),
    }


def utc_now() -> str:
    return _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def command_line() -> list[str]:
    return [Path(sys.argv[0]).name, *sys.argv[1:]]
