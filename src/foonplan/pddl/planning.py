"""Checking compiled tasks with real planners, and replaying a tree's own order."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

from unified_planning.engines import PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import FNode, Problem
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import OneshotPlanner, PlanValidator, get_environment

from foonplan.errors import PlanningError
from foonplan.pddl.compile import CompiledTask, Fact, facts_of_all, unit_effects

logger = logging.getLogger(__name__)

#: Planners in order of preference; the first one installed runs.
PLANNERS: tuple[str, ...] = ("fast-downward", "pyperplan")


def available_planners() -> list[str]:
    installed = set(get_environment().factory.engines)
    return [name for name in PLANNERS if name in installed]


@dataclass(frozen=True)
class PlanStep:
    action: str
    unit: int | None  # index of the unit in the compiled tree; None for a step the planner inserted

    def describe(self, task: CompiledTask) -> str:
        if self.unit is None:
            return f"{self.action} (inserted)"
        return f"{self.action} = unit {self.unit}: {task.units[self.unit]}"


@dataclass(frozen=True)
class PlanCheck:
    """What a planner found: a plan (its steps, read back as units), or none and the unreachable goal facts."""

    planner: str
    level: str
    status: str
    steps: tuple[PlanStep, ...]
    unreachable: tuple[str, ...]  # goal facts no sequence of actions reaches even ignoring deletions
    seconds: float | None = None

    @property
    def solved(self) -> bool:
        return self.status in {"SOLVED_SATISFICING", "SOLVED_OPTIMALLY"}

    @property
    def inserted(self) -> tuple[PlanStep, ...]:
        return tuple(step for step in self.steps if step.unit is None)


def _relaxed_closure(problem: Problem) -> set[FNode]:
    """Every fact some sequence of actions can make true, deletions ignored (all preconditions are atoms)."""
    true = {fluent for fluent, value in problem.initial_values.items() if value.is_true()}
    actions = list(problem.actions)
    changed = True
    while changed:
        changed = False
        for action in actions:
            if all(p in true for p in action.preconditions):
                for effect in action.effects:
                    if effect.value.is_true() and effect.fluent not in true:
                        true.add(effect.fluent)
                        changed = True
    return true


_PREDICATES = {"in_state": "in-state", "inside": "in"}


def _fact_text(fluent: FNode, task: CompiledTask) -> str:
    """A fact in foonplan's words (``(in-state tomato sliced)``), names mapped back to the tree's."""
    names = task.names
    parts = [names.original(str(arg)) if str(arg) in names.backward else str(arg) for arg in fluent.args]
    predicate = fluent.fluent().name
    return f"({_PREDICATES.get(predicate, predicate)} {' '.join(p.removeprefix('state:') for p in parts)})"


def solve(task: CompiledTask, *, planner: str | None = None, timeout: float | None = 60.0) -> PlanCheck:
    """Run a planner (the first of :data:`PLANNERS` installed, unless ``planner`` names one).

    This checks that the dish can be made from the initial state without trusting the tree's order.
    ``timeout`` (seconds) applies to Fast Downward; pyperplan runs to the end.
    """
    names = available_planners() if planner is None else [planner]
    if not names:
        raise PlanningError(
            f"no planner installed: install one of {', '.join(PLANNERS)} (up-fast-downward, up-pyperplan)"
        )
    chosen = names[0]
    started = time.perf_counter()
    with OneshotPlanner(name=chosen) as engine:
        # pyperplan has no time limit of its own (and warns when given one).
        result = engine.solve(task.problem, timeout=None if chosen == "pyperplan" else timeout)
    seconds = time.perf_counter() - started
    status = result.status.name
    steps: tuple[PlanStep, ...] = ()
    if result.status in (PlanGenerationResultStatus.SOLVED_SATISFICING, PlanGenerationResultStatus.SOLVED_OPTIMALLY):
        assert isinstance(result.plan, SequentialPlan)
        steps = tuple(PlanStep(a.action.name, task.unit_of_action.get(a.action.name)) for a in result.plan.actions)
    reachable = _relaxed_closure(task.problem)
    unreachable = tuple(sorted(_fact_text(g, task) for g in _goal_atoms(task.problem) if g not in reachable))
    return PlanCheck(chosen, task.level, status, steps, unreachable, seconds)


def _goal_atoms(problem: Problem) -> list[FNode]:
    atoms: list[FNode] = []
    for goal in problem.goals:
        atoms.extend(goal.args if goal.is_and() else [goal])
    return atoms


@dataclass(frozen=True)
class OrderCheck:
    """The tree's own order replayed as a plan: valid, or the first step that cannot run and why."""

    valid: bool
    first_failing_step: int | None
    missing: tuple[str, ...]  # facts the failing step needs that do not hold when it comes
    unmet_goals: tuple[str, ...]


def _show(fact: Fact) -> str:
    return f"({fact[0]} {fact[1]} {fact[2]})"


def check_order(task: CompiledTask) -> OrderCheck:
    """Replay the units in the tree's order through unified-planning's plan validator (object level)."""
    if task.level != "object":
        raise PlanningError("the tree's own order is replayed on the object-level task")
    by_unit = {index: name for name, index in task.unit_of_action.items()}
    actions = {a.name: a for a in task.problem.actions}
    plan = SequentialPlan([ActionInstance(actions[by_unit[i]]) for i in range(len(task.units))])
    with PlanValidator(name="sequential_plan_validator") as validator:
        verdict = validator.validate(task.problem, plan)
    if verdict.status is ValidationResultStatus.VALID:
        return OrderCheck(True, None, (), ())
    # Say which facts are missing, replaying the facts ourselves (the validator only names the action).
    state = set(task.initial)
    for index, unit in enumerate(task.units):
        needed = facts_of_all(unit.inputs)
        if not needed <= state:
            return OrderCheck(False, index, tuple(_show(f) for f in sorted(needed - state)), ())
        added, deleted = unit_effects(unit)
        state = (state - deleted) | added
    return OrderCheck(False, None, (), tuple(_show(f) for f in sorted(task.goal - state)))


def write_pddl(task: CompiledTask, directory: str | Path) -> tuple[Path, Path]:
    """``domain.pddl`` and ``problem.pddl`` in ``directory``, written by unified-planning's writer."""
    root = Path(directory)
    root.mkdir(parents=True, exist_ok=True)
    writer = PDDLWriter(task.problem)
    domain, problem = root / "domain.pddl", root / "problem.pddl"
    writer.write_domain(str(domain))
    writer.write_problem(str(problem))
    return domain, problem


def read_pddl(domain: str | Path, problem: str | Path) -> Problem:
    """A problem back from PDDL files, with unified-planning's reader."""
    return PDDLReader().parse_problem(str(domain), str(problem))
