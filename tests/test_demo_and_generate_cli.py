"""``foonplan demo`` (real data and packaged demo data) and ``foonplan generate`` from the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from foonplan.cli import app
from foonplan.kb.layout import DataLayout
from foonplan.llm import RecordedAnswers, RecordedLLMServer

runner = CliRunner()


def test_demo_with_the_packaged_demo_data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FOONPLAN_DATA", "")
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "no-data"))
    result = runner.invoke(app, ["demo", "--out", str(tmp_path / "demo")])
    assert result.exit_code == 0, result.output
    assert "DEMO DATA" in result.stdout
    report = json.loads((tmp_path / "demo" / "report.json").read_text())
    assert report["tt7"]["reachable"] and report["tt7"]["cost"] <= report["tt6"]["cost"] + 1e-9
    assert (tmp_path / "demo" / "DEMO-DATA.txt").is_file()
    reasons = [r for s in report["samples"] for r in s["rejected"]]
    assert any("logic.impossible-transition" in r["codes"] for r in reasons)  # the demo's sample 3


def test_demo_with_the_real_data(shared_data: DataLayout, tmp_path: Path) -> None:
    result = runner.invoke(app, ["demo", "--out", str(tmp_path / "demo"), "--data", str(shared_data.root)])
    assert result.exit_code == 0, result.output
    assert "DEMO DATA" not in result.stdout
    report = json.loads((tmp_path / "demo" / "report.json").read_text())
    assert report["dish"]["label"] == "smoothie" and len(report["samples"]) == 5


def test_a_failure_inside_the_demo_is_not_taken_for_missing_data(
    shared_data: DataLayout, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The demo falls back to its packaged data only when no data is found, never on an error of the run.
    import foonplan.demo
    from foonplan.errors import DataNotFoundError

    def failing_generate(*args: object, **kwargs: object) -> None:
        raise DataNotFoundError("a file the run needs is gone")

    monkeypatch.setenv("FOONPLAN_DATA", str(shared_data.root))
    monkeypatch.setattr(foonplan.demo, "generate", failing_generate)
    with pytest.raises(DataNotFoundError, match="a file the run needs is gone"):
        foonplan.demo.run_demo(tmp_path / "demo")


def test_generate_cli_against_a_local_server(
    shared_data: DataLayout, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("OPENAI_API_KEY", "sk-cli-secret-000")
    with RecordedLLMServer(RecordedAnswers.from_data_dir(shared_data.root)) as server:
        args = [
            "generate",
            "smoothie",
            "--include",
            "spinach",
            "--include",
            "banana",
            "--exclude",
            "peanut",
            "--diet",
            "vegetarian",
            "--samples",
            "3",
            "--model",
            "recorded",
            "--base-url",
            server.url,
            "--data",
            str(shared_data.root),
            "--cache-dir",
            str(tmp_path / "cache"),
            "--out",
            str(tmp_path / "run"),
            "--json",
        ]
        first = runner.invoke(app, args)
        assert first.exit_code == 0, first.output
        requests = len(server.requests)
        again = runner.invoke(app, args)
        assert len(server.requests) == requests  # all from the cache
    report = json.loads(first.stdout)
    assert report["request"] == {
        "dish": "smoothie",
        "include": ["spinach", "banana"],
        "exclude": ["peanut"],
        "diets": ["vegetarian"],
    }
    assert len(report["samples"]) == 3 and report["model"] == "recorded"
    assert json.loads(again.stdout)["tt7"] == report["tt7"] | {
        "search_ms": json.loads(again.stdout)["tt7"]["search_ms"]
    }
    assert "sk-cli-secret-000" not in first.stdout + first.output
    assert (tmp_path / "run" / "report.md").is_file()


def test_generate_needs_a_model(shared_data: DataLayout, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FOONPLAN_LLM_MODEL", raising=False)
    result = runner.invoke(app, ["generate", "soup", "--data", str(shared_data.root)])
    assert result.exit_code != 0 and "no model given" in str(result.exception)
