"""The command line, through typer's test runner."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from examples import SLICED_TOMATO
from foonplan.cli import app
from foonplan.formats import parse_foon_json, parse_foon_text
from foonplan.kb.layout import DataLayout

runner = CliRunner()


def test_kb_stats_json(shared_data: DataLayout) -> None:
    result = runner.invoke(app, ["kb", "stats", "--data", str(shared_data.root), "--json"])
    assert result.exit_code == 0, result.output
    stats = json.loads(result.stdout)
    assert (stats["recipes"], stats["units"], stats["objects"], stats["motions"]) == (111, 2372, 4296, 137)
    assert stats["states"] == 156 and stats["utensils"] == 109 and len(stats["rejected"]) == 3


def test_kb_stats_table(shared_data: DataLayout) -> None:
    result = runner.invoke(app, ["kb", "stats", "--data", str(shared_data.root)])
    assert result.exit_code == 0 and "2,372" in result.stdout and "could not be read" in result.stdout


def test_kb_check_lists_the_disagreements(shared_data: DataLayout) -> None:
    result = runner.invoke(app, ["kb", "check", "--data", str(shared_data.root), "--json"])
    report = json.loads(result.stdout)
    assert sum(not r["same"] for r in report) == 4


def test_missing_data_tells_how_to_fetch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from foonplan.cli import main

    monkeypatch.setenv("FOONPLAN_DATA", str(tmp_path / "none"))
    monkeypatch.setattr("sys.argv", ["foonplan", "kb", "stats"])
    with pytest.raises(SystemExit) as exited:
        main()
    assert exited.value.code == 1


def test_convert_between_formats_and_dialects(tmp_path: Path) -> None:
    source = tmp_path / "tomato.txt"
    source.write_text(SLICED_TOMATO.text)
    assert runner.invoke(app, ["convert", str(source), str(tmp_path / "t.json")]).exit_code == 0
    assert parse_foon_json(tmp_path / "t.json") == SLICED_TOMATO.tree()
    result = runner.invoke(
        app, ["convert", str(tmp_path / "t.json"), str(tmp_path / "api.txt"), "--dialect", "foon_api"]
    )
    assert result.exit_code == 0
    assert (tmp_path / "api.txt").read_text().splitlines()[1].startswith("O0\ttomato")
    assert parse_foon_text(tmp_path / "api.txt") == SLICED_TOMATO.tree()


def test_convert_reports_the_bad_line_and_lenient_skips_it(tmp_path: Path) -> None:
    source = tmp_path / "bad.txt"
    source.write_text(SLICED_TOMATO.text + "O\tegg\t1\nS\twhole\n//\n")
    failed = runner.invoke(app, ["convert", str(source), str(tmp_path / "out.json")])
    assert failed.exit_code == 1 and isinstance(failed.exception, Exception)
    assert "bad.txt:25" in str(failed.exception)
    lenient = runner.invoke(app, ["convert", "--lenient", str(source), str(tmp_path / "out.json")])
    assert lenient.exit_code == 0 and "skipped" in lenient.output
    assert len(parse_foon_json(tmp_path / "out.json")) == SLICED_TOMATO.units


def test_unknown_extension(tmp_path: Path) -> None:
    source = tmp_path / "tomato.txt"
    source.write_text(SLICED_TOMATO.text)
    result = runner.invoke(app, ["convert", str(source), str(tmp_path / "t.yaml")])
    assert "unknown file extension '.yaml'" in str(result.exception)


def test_show(tmp_path: Path) -> None:
    source = tmp_path / "tomato.txt"
    source.write_text(SLICED_TOMATO.text)
    result = runner.invoke(app, ["show", str(source)])
    assert result.exit_code == 0
    assert "[cutting board]" in result.stdout and "slice" in result.stdout  # brackets are not eaten as markup
    listing = json.loads(runner.invoke(app, ["show", str(source), "--json"]).stdout)
    assert listing["depends_on"] == [[], [0]] and len(listing["units"]) == 2


def test_retrieve_json_on_the_knowledge_base(shared_data: DataLayout) -> None:
    result = runner.invoke(app, ["retrieve", "--goal", "greek salad", "--data", str(shared_data.root), "--json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    tree = payload["trees"][0]
    assert payload["reachable"] and payload["proven_optimal"] and tree["cost"] > 0
    assert len(tree["units"]) == len(tree["order"]) == len(tree["depends_on"])
    assert all(dep < step for step, deps in enumerate(tree["depends_on"]) for dep in deps)


def test_retrieve_k_and_robot_profile(shared_data: DataLayout) -> None:
    args = ["retrieve", "--goal", "garlic rice", "--data", str(shared_data.root), "--k", "3", "--json"]
    data_costs = json.loads(runner.invoke(app, args).stdout)
    assert len(data_costs["trees"]) == 3
    assert [t["cost"] for t in data_costs["trees"]] == sorted(t["cost"] for t in data_costs["trees"])
    salad = ["retrieve", "--goal", "blood orange salad", "--data", str(shared_data.root), "--json"]
    one_arm = json.loads(runner.invoke(app, [*salad, "--robot", "one-arm"]).stdout)
    two_arms = json.loads(runner.invoke(app, [*salad, "--robot", "two-arms"]).stdout)
    assert one_arm["cost_model"] == "one-arm" and one_arm["trees"][0]["cost"] > two_arms["trees"][0]["cost"]


def test_retrieve_from_a_graph_file_unreachable_with_a_kitchen(tmp_path: Path) -> None:
    graph = tmp_path / "salad.txt"
    graph.write_text(SLICED_TOMATO.text)
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_text(json.dumps({"objects": [{"label": "cutting board", "states": ["empty"]}]}))
    ok = runner.invoke(app, ["retrieve", "--goal", "tomato", "--state", "sliced", "--graph", str(graph), "--json"])
    assert ok.exit_code == 0 and len(json.loads(ok.stdout)["trees"][0]["units"]) == 2
    blocked = runner.invoke(
        app,
        [
            "retrieve",
            "--goal",
            "tomato",
            "--state",
            "sliced",
            "--graph",
            str(graph),
            "--kitchen",
            str(kitchen),
            "--json",
        ],
    )
    assert blocked.exit_code == 1
    assert {m["label"] for m in json.loads(blocked.stdout)["missing"]} == {"tomato", "knife"}
    text = runner.invoke(
        app, ["retrieve", "--goal", "tomato", "--state", "sliced", "--graph", str(graph), "--kitchen", str(kitchen)]
    )
    assert "cannot be made" in text.stdout and "missing: knife" in text.stdout


def test_retrieve_greedy_method(tmp_path: Path) -> None:
    graph = tmp_path / "salad.txt"
    graph.write_text(SLICED_TOMATO.text)
    result = runner.invoke(
        app, ["retrieve", "--goal", "tomato", "--state", "sliced", "--graph", str(graph), "--method", "greedy"]
    )
    assert result.exit_code == 0 and "greedy tree 1" in result.stdout


def test_pddl_and_render_commands(tmp_path: Path) -> None:
    from examples import CUCUMBER_SALAD

    tree = tmp_path / "salad.txt"
    tree.write_text(CUCUMBER_SALAD.text)
    result = runner.invoke(app, ["pddl", str(tree), "--solve", "--out", str(tmp_path / "pddl"), "--json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["planner"]["name"] == "fast-downward" and payload["planner"]["status"] == "SOLVED_SATISFICING"
    assert payload["tree_order"]["valid"] and (tmp_path / "pddl" / "domain.pddl").is_file()
    primitive = runner.invoke(app, ["pddl", str(tree), "--level", "primitive", "--hands", "1", "--solve", "--json"])
    assert primitive.exit_code == 0 and json.loads(primitive.stdout)["level"] == "primitive"
    drawn = runner.invoke(app, ["render", str(tree), "-o", str(tmp_path / "salad.svg")])
    assert drawn.exit_code == 0 and (tmp_path / "salad.svg").read_text().lstrip().startswith("<?xml")
    bad = runner.invoke(app, ["pddl", str(tree), "--level", "molecular"])
    assert bad.exit_code == 2
