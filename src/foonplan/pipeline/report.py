"""Reports of a pipeline run: JSON for scripts, Markdown for people, and the files of a run directory."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path
from typing import Any

from foonplan.formats import encode_object, write_tree
from foonplan.model import Foon, TaskTree
from foonplan.pipeline.core import PipelineResult
from foonplan.progress import draw_progress_lines, progress_lines, progress_lines_to_json, progress_lines_to_text
from foonplan.render import render
from foonplan.search import Retrieval

K_VALUES = (2, 3, 4, 5)


def rounded(cost: float | None) -> float | None:
    """Costs for reports: sums of costs like 0.1 + 0.2 shown as 0.3, not 0.30000000000000004."""
    return None if cost is None else round(cost, 9)


def _retrieval_json(retrieval: Retrieval | None, why_none: str | None, graph: Foon | None = None) -> dict[str, Any]:
    if retrieval is None:
        return {"reachable": False, "reason": why_none, "cost": None, "units": 0}
    payload: dict[str, Any] = {
        "reachable": retrieval.reachable,
        "cost": rounded(retrieval.cost) if retrieval.reachable else None,
        "units": len(retrieval.tree) if retrieval.reachable else 0,
        "proven_optimal": retrieval.proven_optimal,
        "reason": retrieval.reason,
        "missing": [str(node) for node in retrieval.missing],
        "goal": encode_object(retrieval.tree.goal) if retrieval.reachable and retrieval.tree.goal else None,
        "uncosted_motions": list(retrieval.uncosted_motions),
        "search_ms": round(retrieval.stats.seconds * 1000, 3) if retrieval.stats else None,
    }
    if graph is not None and retrieval.reachable:
        origins = Counter(
            "sample" if any(s.document.startswith("sample") for s in graph.sources(u)) else "foon"
            for u in retrieval.tree.units
        )
        payload["units_from"] = dict(origins)
    return payload


def beats(result: PipelineResult) -> dict[str, bool | None]:
    """Whether each alternative is strictly cheaper than TT1 (None when it does not exist)."""
    tt1 = result.tree_cost(1)
    out: dict[str, bool | None] = {}
    for k in K_VALUES:
        best = result.best_of(k)
        out[f"best_of_{k}"] = None if tt1 is None or best is None else best < tt1 - 1e-9
    for which in (6, 7):
        cost = result.tree_cost(which)
        out[f"tt{which}"] = None if tt1 is None or cost is None else cost < tt1 - 1e-9
    return out


def result_to_json(result: PipelineResult) -> dict[str, Any]:
    support = Counter(result.mini.support(u) for u in result.mini.foon)
    return {
        "name": result.name,
        "cost_model": result.costs.name,
        "dish": {
            "label": result.dish.label,
            "votes": result.dish.votes,
            "objects": [encode_object(n) for n in result.dish.objects],
        },
        "samples": [
            {
                "name": s.name,
                "units": s.units,
                "readable_units": len(s.tree),
                "cost": rounded(s.cost),
                "valid": s.valid,
                "executable": s.executable,
                "findings": dict(s.report.counts()),
                "rejected": [
                    {
                        "unit": r.unit_index,
                        "codes": list(r.codes),
                        "reasons": list(r.reasons),
                    }
                    for r in result.mini.rejected
                    if r.sample == s.name
                ],
            }
            for s in result.samples
        ],
        "mini_foon": {
            "units": len(result.mini.foon),
            "objects": len(result.mini.foon.objects()),
            "units_read": result.mini.read_units,
            "units_rejected": len(result.mini.rejected),
            "rejected_by_code": result.mini.rejected_by_code(),
            "support": {str(k): v for k, v in sorted(support.items())},
        },
        "tt6": _retrieval_json(result.tt6, result.dish.why_no_goal),
        "tt7": _retrieval_json(result.tt7, result.dish.why_no_goal, result.super_foon.foon),
        "costs": {f"tt{i}": rounded(result.tree_cost(i)) for i in range(1, 8)},
        "best_of_k": {
            "all": {str(k): rounded(result.best_of(k)) for k in K_VALUES},
            "valid": {str(k): rounded(result.best_of(k, valid_only=True)) for k in K_VALUES},
        },
        "beats_tt1": beats(result),
        "super_foon": {
            "units": len(result.super_foon.foon),
            "consolidations": [str(c) for c in result.super_foon.consolidations],
            "unmatched": list(result.super_foon.unmatched),
        },
        "timings_ms": {stage: round(seconds * 1000, 3) for stage, seconds in result.timings.items()},
    }


def shown_cost(value: float | None) -> str:
    """A cost for tables: two decimals, or a dash when there is no such tree."""
    return "—" if value is None else f"{value:.2f}"


def result_to_markdown(result: PipelineResult) -> str:
    data = result_to_json(result)
    lines = [
        f"# {result.name}: {result.dish.label or '(no dish)'}",
        "",
        f"Cost model: `{result.costs.name}`. Dish votes: "
        + (", ".join(f"{label} ({n})" for label, n in result.dish.votes.items()) or "none")
        + ".",
        "",
        "| tree | cost | units | valid | executable | rejected units |",
        "| --- | ---: | ---: | --- | --- | ---: |",
    ]
    for index, sample in enumerate(data["samples"], start=1):
        lines.append(
            f"| TT{index} ({sample['name']}) | {shown_cost(sample['cost'])} | {sample['units']} | "
            f"{'yes' if sample['valid'] else 'no'} | {'yes' if sample['executable'] else 'no'} | "
            f"{len(sample['rejected'])} |"
        )
    for which in ("tt6", "tt7"):
        tree = data[which]
        note = "" if tree["reachable"] else f" ({tree['reason']})"
        origin = ""
        if tree.get("units_from"):
            origin = (
                " (units from " + ", ".join(f"{where}: {n}" for where, n in sorted(tree["units_from"].items())) + ")"
            )
        made = "yes" if tree["reachable"] else "no"
        cost = shown_cost(tree["cost"])
        lines.append(f"| {which.upper()}{origin} | {cost} | {tree['units']} | — | {made} | —{note} |")
    lines += [
        "",
        "Best of the first k samples: "
        + ", ".join(f"k={k}: {shown_cost(v)}" for k, v in data["best_of_k"]["all"].items())
        + "; valid samples only: "
        + ", ".join(f"k={k}: {shown_cost(v)}" for k, v in data["best_of_k"]["valid"].items())
        + ".",
        "",
        f"mini-FOON: {data['mini_foon']['units']} units from {data['mini_foon']['units_read']} read, "
        f"{data['mini_foon']['units_rejected']} rejected "
        + (
            "(" + ", ".join(f"{code}: {n}" for code, n in data["mini_foon"]["rejected_by_code"].items()) + ")"
            if data["mini_foon"]["rejected_by_code"]
            else ""
        )
        + f"; support {data['mini_foon']['support']}.",
        "",
    ]
    rejected = [(s["name"], r) for s in data["samples"] for r in s["rejected"]]
    if rejected:
        lines += ["## Rejected units", ""]
        for name, r in rejected:
            reasons = "; ".join(r["reasons"]) or ", ".join(r["codes"])
            lines.append(f"- {name}, unit {r['unit']}: {reasons}")
        lines.append("")
    if data["super_foon"]["consolidations"] or data["super_foon"]["unmatched"]:
        lines += ["## Consolidation", ""]
        lines += [f"- {c}" for c in data["super_foon"]["consolidations"]]
        if data["super_foon"]["unmatched"]:
            lines.append("- unmatched (FOON has no such name): " + ", ".join(data["super_foon"]["unmatched"]))
        lines.append("")
    lines += ["## Timings", ""] + [f"- {stage}: {ms} ms" for stage, ms in data["timings_ms"].items()] + [""]
    return "\n".join(lines)


def _write_tree(tree: TaskTree, stem: Path) -> list[Path]:
    """The tree as FOON JSON and as FOON text, side by side."""
    stem.parent.mkdir(parents=True, exist_ok=True)
    paths = [stem.with_suffix(".json"), stem.with_suffix(".txt")]
    for path in paths:
        write_tree(tree, path)
    return paths


def write_run(
    result: PipelineResult,
    out: str | Path,
    *,
    utensils: frozenset[str] = frozenset(),
    instructions: str | None = None,
    raw_answers: dict[str, str] | None = None,
    prompts: dict[str, str] | None = None,
    report: dict[str, Any] | None = None,
    report_markdown: str | None = None,
) -> list[Path]:
    """Write every artefact of a run into ``out``; returns the files written.

    ``recipe.txt``, ``prompts/``, ``raw/`` (answers as received), ``trees/tt1.json``… (as read,
    + ``.txt``), ``mini_foon.json``, ``tt6.*`` and ``tt7.*`` (JSON, FOON text, pictures),
    ``report.json``, ``report.md`` and ``progress_tt7.txt|json|png|svg``. ``report`` and
    ``report_markdown`` replace the pipeline's own reports (a ``generate`` run adds its LLM stages).
    """
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    if instructions is not None:
        (root / "recipe.txt").write_text(instructions.rstrip() + "\n", encoding="utf-8")
        written.append(root / "recipe.txt")
    for folder, texts in (("prompts", prompts), ("raw", raw_answers)):
        for name, text in (texts or {}).items():
            path = root / folder / f"{name.replace(' ', '-')}.txt"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            written.append(path)
    for index, sample in enumerate(result.samples, start=1):
        written += _write_tree(sample.tree, root / "trees" / f"tt{index}")
    write_tree(result.mini.foon, root / "mini_foon.json")
    written.append(root / "mini_foon.json")
    for which, retrieval in (("tt6", result.tt6), ("tt7", result.tt7)):
        if retrieval is not None and retrieval.reachable:
            written += _write_tree(retrieval.tree, root / which)
    for which, retrieval in (("tt6", result.tt6), ("tt7", result.tt7)):
        if retrieval is not None and retrieval.reachable and retrieval.tree.units:
            for suffix in ("png", "svg"):
                path = root / f"{which}.{suffix}"
                render(retrieval.tree, path, title=f"{result.name}: {which.upper()}, cost {retrieval.cost:.2f}")
                written.append(path)
    if result.tt7 is not None and result.tt7.reachable:
        lines = progress_lines(result.tt7.tree, utensils=utensils)
        (root / "progress_tt7.txt").write_text(progress_lines_to_text(lines) + "\n", encoding="utf-8")
        (root / "progress_tt7.json").write_text(
            json.dumps(progress_lines_to_json(lines), indent=2) + "\n", encoding="utf-8"
        )
        written += [root / "progress_tt7.txt", root / "progress_tt7.json"]
        for suffix in ("png", "svg"):
            path = root / f"progress_tt7.{suffix}"
            draw_progress_lines(lines, path, title=f"{result.name}: progress lines of TT7")
            written.append(path)
    report = report if report is not None else result_to_json(result)
    (root / "report.json").write_text(json.dumps(report, indent=2, default=str) + "\n", encoding="utf-8")
    (root / "report.md").write_text(report_markdown or result_to_markdown(result), encoding="utf-8")
    written += [root / "report.json", root / "report.md"]
    return written
