"""The paper's experiments, re-run: cost optimisation on the recorded LLM trees, and progress lines
against the gold files."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from foonplan.kb import KnowledgeBase
from foonplan.merge import DROP_PREFIXES
from foonplan.pipeline import PipelineResult, beats, recorded_recipe_ids, replay_recorded
from foonplan.pipeline.report import K_VALUES, rounded
from foonplan.progress import ProgressComparison, compare_progress_lines, parse_progress_lines, progress_lines
from foonplan.search import CostModel
from foonplan.validate import ValidationContext

ALTERNATIVES = (*(f"best_of_{k}" for k in K_VALUES), "tt6", "tt7")


@dataclass(frozen=True)
class CostRow:
    """One recipe of the cost experiment."""

    recipe: str
    dish: str
    units: tuple[int, ...]  # units per sampled tree
    rejected: tuple[int, ...]  # units kept out of the mini-FOON, per sample
    rejected_by_code: dict[str, int]
    mini_units: int
    costs: dict[int, float | None]  # TT1..TT7
    best_of_k: dict[int, float | None]
    best_of_k_valid: dict[int, float | None]
    beats_tt1: dict[str, bool | None]


@dataclass(frozen=True)
class CostOptimizationReport:
    rows: tuple[CostRow, ...]
    cost_model: str
    results: tuple[PipelineResult, ...] = field(default=(), repr=False)

    def share(self, alternative: str) -> float:
        """Share of all recipes where ``alternative`` is strictly cheaper than TT1."""
        return sum(bool(r.beats_tt1[alternative]) for r in self.rows) / len(self.rows) if self.rows else 0.0

    def share_valid(self, k: int) -> float:
        """Share of recipes where the best *valid* sample among the first k is cheaper than TT1."""
        wins = 0
        for row in self.rows:
            tt1, best = row.costs[1], row.best_of_k_valid[k]
            wins += tt1 is not None and best is not None and best < tt1 - 1e-9
        return wins / len(self.rows) if self.rows else 0.0

    def counts(self) -> Counter[str]:
        total: Counter[str] = Counter()
        for row in self.rows:
            total.update(row.rejected_by_code)
        return total


def evaluate_cost_optimization(
    kb: KnowledgeBase,
    *,
    recipe_ids: Sequence[str] | None = None,
    costs: CostModel | None = None,
    context: ValidationContext | None = None,
    drop: tuple[str, ...] = DROP_PREFIXES,
) -> CostOptimizationReport:
    """Replay every recorded recipe (or ``recipe_ids``) and tabulate the costs of TT1–TT7.

    ``drop`` chooses the checks that keep units out of the mini-FOON (see
    :func:`~foonplan.pipeline.run_samples`).
    """
    context = context or ValidationContext.from_knowledge_base(kb)
    rows, results = [], []
    for recipe_id in recipe_ids if recipe_ids is not None else recorded_recipe_ids(kb.layout):
        _, result = replay_recorded(recipe_id, kb, context=context, costs=costs, drop=drop)
        results.append(result)
        by_sample = Counter(r.sample for r in result.mini.rejected)
        rows.append(
            CostRow(
                recipe=recipe_id,
                dish=result.dish.label,
                units=tuple(s.units for s in result.samples),
                rejected=tuple(by_sample[s.name] for s in result.samples),
                rejected_by_code=result.mini.rejected_by_code(),
                mini_units=len(result.mini.foon),
                costs={i: rounded(result.tree_cost(i)) for i in range(1, 8)},
                best_of_k={k: rounded(result.best_of(k)) for k in K_VALUES},
                best_of_k_valid={k: rounded(result.best_of(k, valid_only=True)) for k in K_VALUES},
                beats_tt1=beats(result),
            )
        )
    model = results[0].costs.name if results else (costs.name if costs else "motion_cost.json")
    return CostOptimizationReport(tuple(rows), model, tuple(results))


def plot_cost_optimization(report: CostOptimizationReport, path: str | Path) -> None:
    """The paper's bar chart: the share of recipes where each alternative is cheaper than TT1."""
    from matplotlib.figure import Figure

    labels = [f"best of {k}" for k in K_VALUES] + ["TT6\n(mini-FOON)", "TT7\n(super-FOON)"]
    shares = [100 * report.share(a) for a in ALTERNATIVES]
    valid = [100 * report.share_valid(k) for k in K_VALUES] + [float("nan"), float("nan")]
    figure = Figure(figsize=(7, 4))
    axes = figure.subplots()
    positions = range(len(labels))
    axes.bar([p - 0.2 for p in positions], shares, width=0.4, color="#4c72b0", label="any sample")
    axes.bar([p + 0.2 for p in positions], valid, width=0.4, color="#dd8452", label="valid samples only")
    for p, value in zip(positions, shares, strict=True):
        axes.text(p - 0.2, value + 1, f"{value:.0f}%", ha="center", fontsize=8)
    axes.set_xticks(list(positions), labels, fontsize=8)
    axes.set_ylabel("recipes cheaper than TT1 (%)")
    axes.set_ylim(0, 100)
    axes.set_title(f"Cost optimisation on {len(report.rows)} recorded recipes ({report.cost_model})", fontsize=10)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path)


@dataclass(frozen=True)
class ProgressEvaluation:
    """Progress lines extracted from the FOON subgraphs against the gold files, summed over recipes."""

    recipes: int
    per_recipe: dict[str, ProgressComparison]

    def total(self, field_name: str) -> int:
        return sum(getattr(c, field_name) for c in self.per_recipe.values())


def evaluate_progress_lines(kb: KnowledgeBase) -> ProgressEvaluation:
    """Compare :func:`~foonplan.progress.progress_lines` of every recipe with its gold progress lines."""
    per_recipe = {}
    for name, tree in kb.recipes.items():
        gold_path = kb.layout.progress_lines / f"{name}.json"
        if gold_path.is_file():
            per_recipe[name] = compare_progress_lines(
                progress_lines(tree, utensils=kb.utensils), parse_progress_lines(gold_path)
            )
    return ProgressEvaluation(len(per_recipe), per_recipe)
