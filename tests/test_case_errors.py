"""Bad case files: exit code 2, one clear message naming file and key, no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from railcli.cli import app

BAD = sorted((Path(__file__).parent / "data" / "bad").glob("*.toml"))


def expected_text(path: Path) -> str:
    for line in path.read_text().splitlines():
        if line.startswith("# expect:"):
            return line.split(":", 1)[1].strip()
    raise AssertionError(f"{path} has no '# expect:' line")


def test_corpus_is_large_and_distinct() -> None:
    assert len(BAD) >= 15
    assert len({expected_text(p) for p in BAD}) >= 15


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_bad_case_exits_2_with_message(path: Path) -> None:
    res = CliRunner().invoke(app, ["validate", str(path)])
    text = res.output
    assert res.exit_code == 2, text
    assert "Traceback" not in text
    assert path.name in text, "the message names the file"
    assert expected_text(path) in text, text


@pytest.mark.parametrize("path", BAD[:5], ids=[p.stem for p in BAD[:5]])
def test_bad_case_run_writes_nothing(path: Path, tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path)])
    assert res.exit_code == 2
    assert list(tmp_path.iterdir()) == []


def test_bad_override_is_reported(repo: Path) -> None:
    res = CliRunner().invoke(
        app, ["validate", str(repo / "cases/usd_80.toml"), "--set", "truck.K_b=-5"]
    )
    assert res.exit_code == 2
    assert "truck.K_b" in res.output and "greater than 0" in res.output


def test_unknown_override_key_suggests(repo: Path) -> None:
    res = CliRunner().invoke(
        app, ["validate", str(repo / "cases/usd_80.toml"), "--set", "truck.Kb=5"]
    )
    assert res.exit_code == 2
    assert "did you mean 'K_b'" in res.output
