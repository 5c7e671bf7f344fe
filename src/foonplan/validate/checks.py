"""Validation of functional units and task trees (syntax, state logic, tree structure, unknown names)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from foonplan.formats import LenientRead
from foonplan.kb import KnowledgeBase
from foonplan.model import FunctionalUnit, ObjectNode, TaskTree
from foonplan.names import NameNormaliser, Vocabulary, state_key
from foonplan.search.costs import motion_key
from foonplan.search.goals import GoalPattern
from foonplan.validate.findings import Finding, ValidationReport, finding_from_format_error
from foonplan.validate.transitions import TransitionModel, same_object_pairs


@dataclass(frozen=True)
class ValidationContext:
    """What validation compares against: utensils, the transition model and FOON's vocabulary."""

    utensils: frozenset[str]  # normaliser keys
    utensil_labels: frozenset[str]
    transitions: TransitionModel
    labels: Vocabulary
    states: frozenset[str]
    motions: frozenset[str]
    normaliser: NameNormaliser

    @classmethod
    def from_knowledge_base(cls, kb: KnowledgeBase, normaliser: NameNormaliser | None = None) -> ValidationContext:
        names = normaliser or NameNormaliser()
        objects = kb.foon.objects()
        transitions = TransitionModel.from_foon_units(kb.foon, utensils=kb.utensils, normaliser=names).combined(
            TransitionModel.from_state_sequences(kb.transitions.physical_state)
        )
        return cls(
            utensils=frozenset(names.key(u) for u in kb.utensils),
            utensil_labels=frozenset(kb.utensils),
            transitions=transitions,
            labels=foon_vocabulary(objects, kb.utensils, names),
            states=frozenset(state_key(s) for n in objects for s in n.states),
            motions=frozenset(motion_key(m) for m in (*kb.foon.motions(), *kb.motion_costs)),
            normaliser=names,
        )

    def is_utensil(self, node: ObjectNode) -> bool:
        return self.normaliser.key(node.label) in self.utensils


def foon_vocabulary(objects: Sequence[ObjectNode], utensils: Iterable[str], names: NameNormaliser) -> Vocabulary:
    """The names a FOON knows (pass its ``objects()``): their labels, their ingredients, the utensils and
    the containers, counted with repeats (the most frequent spelling of a name is its canonical one)."""
    words = [n.label for n in objects] + [i for n in objects for i in n.ingredients] + list(utensils)
    words += [n.container for n in objects if n.container is not None]
    return Vocabulary(words, names)


def _index(unit: FunctionalUnit, position: int) -> int:
    """The unit's index in the document it was read from (its position in the tree if unknown)."""
    if unit.source is not None and unit.source.unit_index is not None:
        return unit.source.unit_index
    return position


def validate_unit(unit: FunctionalUnit, context: ValidationContext, *, index: int = 0) -> list[Finding]:
    """Findings for one unit on its own: missing states, impossible state changes, unknown names."""
    findings: list[Finding] = []

    def add(code: str, message: str) -> None:
        findings.append(Finding(code, message, index, unit.source))

    for side, nodes in (("input", unit.inputs), ("output", unit.outputs)):
        for node in nodes:
            if not node.states and not context.is_utensil(node):
                add("syntax.missing-state", f"{side} {node.label!r} has no state and is not a utensil")
    for before, after in same_object_pairs(unit, context.utensil_labels, context.normaliser):
        unexplained = context.transitions.unexplained(frozenset(before.states), frozenset(after.states))
        if unexplained:
            was = ", ".join(before.states) or "no state"
            add(
                "logic.impossible-transition",
                f"{before.label!r} goes from {was} to {', '.join(unexplained)} under {unit.motion.label!r}, "
                "a change never seen in FOON",
            )
    for node, ingredient in ingredients_from_nowhere(unit, context.normaliser):
        add(
            "logic.ingredient-from-nowhere",
            f"output {node.label!r} holds {ingredient!r}, but no input is or holds it and {unit.motion.label!r} "
            "makes nothing of that name",
        )
    if motion_key(unit.motion.label) not in context.motions:
        add("unknown.motion", f"motion {unit.motion.label!r} is not a FOON motion")
    for node in (*unit.inputs, *unit.outputs):
        for label in (node.label, *node.ingredients, *((node.container,) if node.container else ())):
            if label not in context.labels:
                message = f"{label!r} is not a FOON object"
                if not any(f.code == "unknown.label" and f.message == message for f in findings):
                    add("unknown.label", message)
        for state in node.states:
            if state_key(state) not in context.states:
                message = f"state {state!r} of {node.label!r} is not a FOON state"
                if not any(f.message == message for f in findings):
                    add("unknown.state", message)
    return findings


def ingredients_from_nowhere(unit: FunctionalUnit, names: NameNormaliser) -> list[tuple[ObjectNode, str]]:
    """(output, ingredient) pairs where the ingredient has no origin in the unit.

    An ingredient of an output is explained when an input is it or holds it, or when another output
    of the same unit is it (the unit makes it, as a mix makes "flour mixture" in the bowl). Names
    are compared by normaliser key, and one key containing the other counts (``liquidmilk`` explains
    ``milk``): naming is consolidation's business, this check is about substance. The FOON subgraphs
    themselves break this rule in 87 of 2,372 units (ingredient lists copied forward by annotators).
    """
    have = {names.key(n.label) for n in unit.inputs} | {names.key(i) for n in unit.inputs for i in n.ingredients}
    have |= {names.key(n.label) for n in unit.outputs}

    def explained(key: str) -> bool:
        return key in have or any(len(k) >= 3 and len(key) >= 3 and (key in k or k in key) for k in have)

    return [
        (node, ingredient)
        for node in unit.outputs
        for ingredient in node.ingredients
        if not explained(names.key(ingredient))
    ]


def validate_tree(
    tree: TaskTree,
    context: ValidationContext,
    *,
    goal: GoalPattern | None = None,
    is_available: Callable[[ObjectNode], bool] | None = None,
) -> ValidationReport:
    """Findings for every unit, then for the tree as a whole.

    Tree checks: an input must be available or made by an earlier step (``tree.input-made-later`` when
    only a later step makes it; ``tree.unavailable-input`` when ``is_available`` says the kitchen lacks
    it and no step makes it; without ``is_available`` whatever no step makes counts as available);
    outputs no later step uses and that are not the goal are reported (warnings); with a ``goal``,
    some step must make it.
    """
    findings: list[Finding] = []
    for position, unit in enumerate(tree.units):
        findings.extend(validate_unit(unit, context, index=_index(unit, position)))
    made_by: dict[ObjectNode, list[int]] = {}
    for position, unit in enumerate(tree.units):
        for node in unit.outputs:
            made_by.setdefault(node, []).append(position)
    made: set[ObjectNode] = set()
    for position, unit in enumerate(tree.units):
        for node in unit.inputs:
            if node in made:
                continue
            later = [p for p in made_by.get(node, ()) if p > position]
            if later and not (is_available is not None and is_available(node)):
                findings.append(
                    Finding(
                        "tree.input-made-later",
                        f"input {node} is only made by step {later[0]}, after this one",
                        _index(unit, position),
                        unit.source,
                    )
                )
            elif is_available is not None and not later and not is_available(node) and node not in made_by:
                findings.append(
                    Finding(
                        "tree.unavailable-input",
                        f"input {node} is not in the kitchen and no step makes it",
                        _index(unit, position),
                        unit.source,
                    )
                )
        made.update(unit.outputs)
    goal_nodes = {n for unit in tree.units for n in unit.outputs if goal is not None and goal.matches(n)}
    final = set(tree.units[-1].outputs) if tree.units else set()
    used_later: set[ObjectNode] = set()
    for position in range(len(tree.units) - 1, -1, -1):
        unit = tree.units[position]
        for node in unit.outputs:
            if node not in used_later and node not in goal_nodes and node not in final and not context.is_utensil(node):
                findings.append(
                    Finding(
                        "tree.unused-output",
                        f"output {node} is not used by any later step",
                        _index(unit, position),
                        unit.source,
                    )
                )
        used_later.update(unit.inputs)
    if goal is not None and not goal_nodes:
        findings.append(Finding("tree.goal-not-made", f"no step makes {goal}"))
    findings.sort(key=lambda f: f.unit_index if f.unit_index is not None else 1 << 30)
    return ValidationReport(tuple(findings), len(tree.units))


def validate_answer(
    read: LenientRead,
    context: ValidationContext,
    *,
    goal: GoalPattern | None = None,
    is_available: Callable[[ObjectNode], bool] | None = None,
) -> ValidationReport:
    """Validation of a leniently read document: the units it could not read, then :func:`validate_tree`."""
    unread = ValidationReport(tuple(finding_from_format_error(e) for e in read.errors), 0)
    report = validate_tree(read.tree, context, goal=goal, is_available=is_available)
    merged = unread.merged(report)
    units = len(read.tree) + sum(1 for e in read.errors if e.unit_index is not None)
    return ValidationReport(merged.findings, units)
