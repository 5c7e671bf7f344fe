"""The pipeline on the real recorded LLM answers: TT1–TT7, TT7 ≤ TT6, reports, the paper's experiments."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from foonplan.cli import app
from foonplan.evaluation import evaluate_cost_optimization, evaluate_progress_lines
from foonplan.kb import KnowledgeBase, load_knowledge_base
from foonplan.kb.layout import DataLayout
from foonplan.pipeline import recorded_recipe_ids, replay_recorded, result_to_json
from foonplan.search import robot_profile
from foonplan.validate import ValidationContext

runner = CliRunner()


@pytest.fixture(scope="module")
def kb(shared_data: DataLayout) -> KnowledgeBase:
    return load_knowledge_base(shared_data.root)


@pytest.fixture(scope="module")
def context(kb: KnowledgeBase) -> ValidationContext:
    return ValidationContext.from_knowledge_base(kb)


def test_there_are_24_recorded_recipes(kb: KnowledgeBase) -> None:
    ids = recorded_recipe_ids(kb.layout)
    assert len(ids) == 24 and "00a9331933" in ids


@pytest.mark.parametrize("robot", [None, "one-arm"])
def test_tt7_never_costs_more_than_tt6(kb: KnowledgeBase, context: ValidationContext, robot: str | None) -> None:
    costs = robot_profile(robot) if robot else None
    both = 0
    for recipe_id in recorded_recipe_ids(kb.layout):
        _, result = replay_recorded(recipe_id, kb, context=context, costs=costs)
        tt6, tt7 = result.tree_cost(6), result.tree_cost(7)
        if tt6 is not None:
            both += 1
            assert tt7 is not None and tt7 <= tt6 + 1e-9, recipe_id
        for retrieval in (result.tt6, result.tt7):
            if retrieval is not None and retrieval.reachable:
                assert retrieval.proven_optimal
    assert both >= 10


def test_transition_model_sources(context: ValidationContext) -> None:
    transitions = context.transitions
    assert len(transitions.from_subgraphs) == 258 and len(transitions.from_sequences) == 614
    assert ("sliced", "whole") not in transitions.allowed and ("whole", "sliced") in transitions.allowed


def test_replay_report_is_complete(kb: KnowledgeBase, context: ValidationContext) -> None:
    _, result = replay_recorded("0de6cbc2be", kb, context=context)
    report = result_to_json(result)
    assert report["dish"]["label"] == "smoothie" and len(report["samples"]) == 5
    assert report["tt7"]["cost"] <= report["tt6"]["cost"] + 1e-9
    assert set(report["timings_ms"]) == {"validate+mini-foon", "sample costs", "tt6", "super-foon", "tt7"}
    rejected = [r for s in report["samples"] for r in s["rejected"]]
    assert rejected and all(r["codes"] and r["reasons"] for r in rejected)
    assert any("liquidmilk" in c for c in report["super_foon"]["consolidations"])


def test_a_dish_whose_units_were_all_rejected_is_explained(kb: KnowledgeBase, context: ValidationContext) -> None:
    # 033ad64d65 has one sample; its last unit (tossing the salad) holds ingredients from nowhere.
    _, result = replay_recorded("033ad64d65", kb, context=context)
    report = result_to_json(result)
    assert report["dish"]["label"] == "salad"
    for which in ("tt6", "tt7"):
        assert not report[which]["reachable"]
        assert report[which]["reason"] == (
            "no dish to search for: no unit left in the mini-FOON makes 'salad' (its units were rejected)"
        )


def test_replay_cli_writes_the_run(shared_data: DataLayout, tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = runner.invoke(app, ["replay", "0de6cbc2be", "--data", str(shared_data.root), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    for name in (
        "recipe.txt",
        "mini_foon.json",
        "tt6.json",
        "tt6.txt",
        "tt7.json",
        "tt7.txt",
        "report.json",
        "report.md",
        "progress_tt7.png",
        "progress_tt7.svg",
        "trees/tt1.json",
        "trees/tt5.txt",
        "raw/sample-1.txt",
    ):
        assert (out / name).is_file(), name
    assert json.loads(result.stdout) == json.loads((out / "report.json").read_text())


def test_cost_optimization_experiment(kb: KnowledgeBase, context: ValidationContext, tmp_path: Path) -> None:
    report = evaluate_cost_optimization(kb, context=context)
    assert len(report.rows) == 24
    # best-of-k can only improve with k; TT7 beats TT1 at least where TT6 does
    shares = [report.share(f"best_of_{k}") for k in (2, 3, 4, 5)]
    assert shares == sorted(shares)
    assert report.share("tt7") >= report.share("tt6")
    for row in report.rows:
        if row.costs[6] is not None:
            assert row.costs[7] is not None and row.costs[7] <= row.costs[6] + 1e-9
    assert report.counts()["logic.impossible-transition"] > 0
    from foonplan.evaluation import plot_cost_optimization

    plot_cost_optimization(report, tmp_path / "chart.png")
    assert (tmp_path / "chart.png").stat().st_size > 10_000


def test_eval_cli(shared_data: DataLayout, tmp_path: Path) -> None:
    result = runner.invoke(
        app, ["eval", "cost-optimization", "--data", str(shared_data.root), "--json", "--plot", str(tmp_path / "c.svg")]
    )
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["recipes"] == 24 and set(payload["share_cheaper_than_tt1"]) == {
        "best_of_2",
        "best_of_3",
        "best_of_4",
        "best_of_5",
        "tt6",
        "tt7",
    }
    assert (tmp_path / "c.svg").read_text().startswith("<?xml")


def test_progress_lines_against_gold(kb: KnowledgeBase) -> None:
    evaluation = evaluate_progress_lines(kb)
    assert evaluation.recipes == 111
    found = evaluation.total("ingredients_found")
    assert found / evaluation.total("ingredients_gold") > 0.9
    assert evaluation.total("end_products") / found > 0.6


def test_validate_and_merge_cli(shared_data: DataLayout, tmp_path: Path) -> None:
    trees = sorted(str(p) for p in shared_data.recorded_task_trees.glob("*/0de6cbc2be.json"))
    checked = runner.invoke(app, ["validate", trees[0], "--data", str(shared_data.root), "--json"])
    assert checked.exit_code == 1  # the first sample has errors
    assert "syntax.missing-state" in json.loads(checked.stdout)["counts"]
    merged = runner.invoke(
        app, ["merge", *trees, "-o", str(tmp_path / "mini.json"), "--data", str(shared_data.root), "--json"]
    )
    assert merged.exit_code == 0, merged.output
    assert json.loads(merged.stdout)["units"] == len(json.loads((tmp_path / "mini.json").read_text()))
    shown = runner.invoke(
        app,
        ["progress", str(tmp_path / "mini.json"), "--data", str(shared_data.root), "--png", str(tmp_path / "p.png")],
    )
    assert shown.exit_code == 0 and (tmp_path / "p.png").is_file()


def test_every_tt7_compiles_and_plans_at_both_levels(kb: KnowledgeBase, context: ValidationContext) -> None:
    from foonplan.pddl import compile_object_level, compile_primitive_level, solve

    with_tt7 = 0
    for recipe_id in recorded_recipe_ids(kb.layout):
        _, result = replay_recorded(recipe_id, kb, context=context)
        if result.tt7 is None or not result.tt7.reachable:
            continue
        with_tt7 += 1
        tree = result.tt7.tree
        assert solve(compile_object_level(tree, name=recipe_id)).solved, recipe_id
        assert solve(compile_primitive_level(tree, utensils=kb.utensils, name=recipe_id)).solved, recipe_id
    assert with_tt7 == 12


@pytest.mark.parametrize("recipe_id", ["0de6cbc2be", "2645678af9", "19d03d9e2b"])
def test_a_tt7_without_an_essential_unit_has_no_plan(
    kb: KnowledgeBase, context: ValidationContext, recipe_id: str
) -> None:
    from foonplan.model import TaskTree
    from foonplan.pddl import compile_object_level, solve

    _, result = replay_recorded(recipe_id, kb, context=context)
    assert result.tt7 is not None
    tree = result.tt7.tree
    for drop in range(len(tree)):  # every unit of a minimal tree is essential
        broken = TaskTree(tree.units[:drop] + tree.units[drop + 1 :], goal=tree.goal)
        check = solve(compile_object_level(broken, kitchen=tree.starting_objects))
        assert not check.solved, (recipe_id, drop)


def test_replay_with_an_alias_file(shared_data: DataLayout, tmp_path: Path) -> None:
    aliases = tmp_path / "aliases.tsv"
    aliases.write_text("blendermixture\tsmoothie\n")
    result = runner.invoke(
        app, ["replay", "0de6cbc2be", "--data", str(shared_data.root), "--aliases", str(aliases), "--json"]
    )
    assert result.exit_code == 0, result.output
    consolidations = json.loads(result.stdout)["super_foon"]["consolidations"]
    assert "label 'blendermixture' → 'smoothie' (alias)" in consolidations
