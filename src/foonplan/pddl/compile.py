"""Task trees compiled to PDDL with unified-planning, at object level and at primitive level.

Object level
    Facts are ``(in-state x s)``, ``(in x c)`` (x is in or on c) and ``(holds c i)`` (c holds i), over
    item labels and states. Each functional unit is an action: its preconditions are the facts of its
    inputs, its effects add the facts of its outputs and delete the input facts it changes (the facts
    of an input label that its outputs give differently). The initial state is the kitchen (a kitchen
    file's objects, else the tree's leaves: what its steps use but none makes, plus utensils); the
    goal is the dish's facts.

Primitive level (beyond the paper)
    Each unit becomes a short chain of robot primitives (grasp, move-to, release, pour-from, cut-with,
    stir-with, hold, operate, …) chosen by the motion's class (see :data:`PRIMITIVES`), with the robot's
    own facts: which hands are free, what each holds, which containers stand upright. What the task tree
    leaves implicit becomes a precondition (a hand must be free to grasp; a container poured into must
    stand upright), so the planner itself inserts steps the tree never states, such as putting down the
    knife before grasping the bowl, or setting a tilted bowl upright again. Motions of no known class
    are one macro action needing a free hand. A one-armed robot cannot do bimanual motions (cracking an
    egg, squeezing a lemon): the planner then says no plan exists.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from unified_planning.model import Fluent, InstantaneousAction, Object, Problem
from unified_planning.model.fnode import FNode
from unified_planning.shortcuts import BoolType, UserType, get_environment

from foonplan.errors import PlanningError
from foonplan.model import FunctionalUnit, ObjectNode, TaskTree
from foonplan.pddl.names import NameMap
from foonplan.search import motion_classes

# unified-planning prints a credits banner on first use of an engine: off, libraries do not print.
get_environment().credits_stream = None

Fact = tuple[str, str, str]  # (predicate, item, state-or-item)


def facts_of(node: ObjectNode) -> set[Fact]:
    """The facts an object node states.

    Examples
    --------
    >>> sorted(facts_of(ObjectNode("tomato", ("sliced",), container="bowl")))
    [('in', 'tomato', 'bowl'), ('in-state', 'tomato', 'sliced')]
    """
    facts: set[Fact] = {("in-state", node.label, s) for s in node.states}
    facts |= {("holds", node.label, i) for i in node.ingredients}
    if node.container is not None:
        facts.add(("in", node.label, node.container))
    return facts


def facts_of_all(nodes: Iterable[ObjectNode]) -> set[Fact]:
    """The facts a group of objects states together (a unit's inputs, a kitchen)."""
    return set().union(*(facts_of(n) for n in nodes))


def unit_effects(unit: FunctionalUnit) -> tuple[set[Fact], set[Fact]]:
    """(facts added, facts deleted) by a unit: outputs added; inputs' facts the outputs change, deleted."""
    pre, post = facts_of_all(unit.inputs), facts_of_all(unit.outputs)
    output_labels = {n.label for n in unit.outputs}
    deleted = {f for f in pre - post if f[1] in output_labels}
    return post, deleted


@dataclass
class CompiledTask:
    """A unified-planning problem with what is needed to read its plans as units."""

    problem: Problem
    level: str
    names: NameMap
    unit_of_action: dict[str, int]  # action name -> index of the unit in the compiled tree
    units: tuple[FunctionalUnit, ...]
    initial: frozenset[Fact]
    goal: frozenset[Fact]
    hands: int = 0
    inserted: frozenset[str] = frozenset()  # action names that belong to no unit (release, set upright)
    fact_fluents: dict[Fact, FNode] = field(default_factory=dict)


class _Builder:
    def __init__(self, name: str) -> None:
        self.names = NameMap()
        self.item = UserType("item")
        self.state = UserType("state")
        self.hand = UserType("hand")
        self.problem = Problem(self.names(name))
        self.fluents = {
            "in-state": Fluent("in_state", BoolType(), x=self.item, s=self.state),
            "in": Fluent("inside", BoolType(), x=self.item, c=self.item),
            "holds": Fluent("holds", BoolType(), c=self.item, i=self.item),
        }
        for fluent in self.fluents.values():
            self.problem.add_fluent(fluent, default_initial_value=False)
        self.objects: dict[tuple[str, str], Object] = {}
        self.fact_fluents: dict[Fact, FNode] = {}

    def obj(self, kind: str, text: str) -> Object:
        key = (kind, text)
        found = self.objects.get(key)
        if found is None:
            typename = {"item": self.item, "state": self.state, "hand": self.hand}[kind]
            found = Object(self.names(f"{kind}:{text}") if kind == "state" else self.names(text), typename)
            self.objects[key] = found
            self.problem.add_object(found)
        return found

    def fact(self, fact: Fact) -> FNode:
        node = self.fact_fluents.get(fact)
        if node is None:
            predicate, first, second = fact
            second_kind = "state" if predicate == "in-state" else "item"
            node = self.fluents[predicate](self.obj("item", first), self.obj(second_kind, second))
            self.fact_fluents[fact] = node
        return node

    def action(self, name: str) -> InstantaneousAction:
        action = InstantaneousAction(self.names(name))
        self.problem.add_action(action)
        return action


def initial_facts(tree: TaskTree, kitchen: Sequence[ObjectNode] | None) -> set[Fact]:
    return facts_of_all(kitchen if kitchen is not None else tree.starting_objects)


def goal_facts(tree: TaskTree, goal: ObjectNode | None) -> set[Fact]:
    target = goal or tree.goal or (tree.final_outputs[-1] if tree.final_outputs else None)
    if target is None:
        raise PlanningError("the tree has no goal and no final output to aim for")
    facts = facts_of(target)
    if not facts:
        raise PlanningError(f"the goal {target} states no fact (no state, ingredient or container)")
    return facts


def compile_object_level(
    tree: TaskTree, *, kitchen: Sequence[ObjectNode] | None = None, goal: ObjectNode | None = None, name: str = "task"
) -> CompiledTask:
    """One action per unit (see the module docstring); ``kitchen`` is the initial state (else the leaves)."""
    builder = _Builder(name)
    initial = initial_facts(tree, kitchen)
    target = goal_facts(tree, goal)
    unit_of_action: dict[str, int] = {}
    for index, unit in enumerate(tree.units):
        action = builder.action(f"u{index:03d} {unit.motion.label}")
        for fact in sorted(facts_of_all(unit.inputs)):
            action.add_precondition(builder.fact(fact))
        added, deleted = unit_effects(unit)
        for fact in sorted(deleted):
            action.add_effect(builder.fact(fact), False)
        for fact in sorted(added):
            action.add_effect(builder.fact(fact), True)
        unit_of_action[action.name] = index
    for fact in sorted(initial):
        builder.problem.set_initial_value(builder.fact(fact), True)
    for fact in sorted(target):
        builder.problem.add_goal(builder.fact(fact))
    return CompiledTask(
        builder.problem,
        "object",
        builder.names,
        unit_of_action,
        tree.units,
        frozenset(initial),
        frozenset(target),
        fact_fluents=builder.fact_fluents,
    )


# -- primitive level -----------------------------------------------------------------------------


def _moved(unit: FunctionalUnit, utensils: frozenset[str]) -> ObjectNode | None:
    """The object the motion moves: flagged as such in FOON text, else the first non-utensil input."""
    flagged = [n for n in unit.inputs if n.in_motion and n.label not in utensils]
    if flagged:
        return flagged[0]
    others = [n for n in unit.inputs if n.label not in utensils]
    return others[0] if others else (unit.inputs[0] if unit.inputs else None)


def _tool(unit: FunctionalUnit, utensils: frozenset[str]) -> str | None:
    tools = [n.label for n in unit.inputs if n.label in utensils and not n.ingredients]
    return tools[0] if tools else None


def _receiver(unit: FunctionalUnit, moved: ObjectNode | None) -> str | None:
    """The container the moved object ends in."""
    if moved is None:
        return None
    for node in unit.outputs:
        if node.label == moved.label and node.container is not None:
            return node.container
    holders = [n.label for n in unit.outputs if moved.label in n.ingredients]
    return holders[0] if holders else None


# Primitives that act through the unit's tool (the knife, the spoon) when it has one.
_TOOL_STEPS = frozenset({"grasp-tool", "stir-with", "cut-with", "work-surface", "flip-with"})

#: Motion class -> the primitives a unit of that class expands to, in order. ``grasp``/``release``
#: take a hand; ``both`` means two free hands are needed at once.
PRIMITIVES: dict[str, tuple[str, ...]] = {
    "transfer": ("grasp", "move-to", "release"),  # pick it up, carry it, put it down where it goes
    "pour": ("grasp", "pour-from", "release"),  # lift the source, tilt it over the upright receiver
    "mix": ("grasp-tool", "stir-with"),  # the spoon stays in hand: the planner puts it down when needed
    "cut": ("grasp-tool", "cut-with"),  # the knife stays in hand, likewise
    "bimanual": ("hold", "work-with-both"),  # one hand holds, the other works: two free hands
    "surface": ("grasp-tool", "work-surface"),
    "flip": ("grasp-tool", "flip-with"),
    "appliance": ("operate",),  # press a button: a free hand, nothing held afterwards
    "wait": ("wait",),  # heating, chilling, resting: the robot does nothing
    "consume": ("wait",),
}


@dataclass
class _Chain:
    """The actions of one unit's primitives, linked in order by stage facts: the first needs the
    unit's input facts, the last makes its output facts."""

    builder: _Builder
    unit_of_action: dict[str, int]
    index: int
    unit: FunctionalUnit
    length: int
    stages: list[FNode]

    def action(self, step: int, primitive: str, suffix: str = "") -> InstantaneousAction:
        builder, unit = self.builder, self.unit
        action = builder.action(f"u{self.index:03d} {primitive} {unit.motion.label}{suffix}")
        self.unit_of_action[action.name] = self.index
        if step == 0:
            for fact in sorted(facts_of_all(unit.inputs)):
                action.add_precondition(builder.fact(fact))
        else:
            action.add_precondition(self.stages[step - 1])
            action.add_effect(self.stages[step - 1], False)
        if step < self.length - 1:
            action.add_effect(self.stages[step], True)
        else:
            added, deleted = unit_effects(unit)
            for fact in sorted(deleted):
                action.add_effect(builder.fact(fact), False)
            for fact in sorted(added):
                action.add_effect(builder.fact(fact), True)
        return action


def compile_primitive_level(
    tree: TaskTree,
    *,
    hands: int = 2,
    utensils: Iterable[str] = (),
    kitchen: Sequence[ObjectNode] | None = None,
    goal: ObjectNode | None = None,
    name: str = "task",
) -> CompiledTask:
    """Each unit as a chain of primitives with the robot's own facts (see the module docstring).

    A chain's steps are linked by stage facts (the first needs the unit's input facts, the last makes
    its output facts), and each primitive adds its own conditions on the hands and containers.
    """
    if hands < 1:
        raise PlanningError(f"a robot needs at least one hand, got {hands}")
    builder = _Builder(f"{name} primitive")
    tools = frozenset(utensils)
    classes = motion_classes()
    problem = builder.problem
    free = Fluent("free", BoolType(), h=builder.hand)
    holding = Fluent("holding", BoolType(), h=builder.hand, x=builder.item)
    upright = Fluent("upright", BoolType(), x=builder.item)
    for fluent in (free, holding, upright):
        problem.add_fluent(fluent, default_initial_value=False)
    hand_objects = [builder.obj("hand", f"hand {i + 1}") for i in range(hands)]
    initial = initial_facts(tree, kitchen)
    target = goal_facts(tree, goal)
    containers = sorted(
        {f[2] for f in initial if f[0] == "in"}
        | {f[1] for f in initial if f[0] == "holds"}
        | {n.container for u in tree.units for n in (*u.inputs, *u.outputs) if n.container}
        | {n.label for u in tree.units for n in (*u.inputs, *u.outputs) if n.ingredients}
    )
    container_set = set(containers)
    unit_of_action: dict[str, int] = {}
    held: set[str] = set()

    for index, unit in enumerate(tree.units):
        chain = PRIMITIVES.get(classes.get(unit.motion.label.rstrip("*"), ""), ("macro",))
        moved = _moved(unit, tools)
        moved_label = moved.label if moved is not None else None
        tool = _tool(unit, tools)
        receiver = _receiver(unit, moved)
        if "pour-from" in chain:
            # What the hand lifts to pour is the container the contents come from, when there is one.
            source = next((n.label for n in unit.inputs if n.ingredients and n.label != receiver), None)
            moved_label = source or moved_label
        stages = []
        for k in range(1, len(chain)):
            stage = Fluent(builder.names(f"stage u{index:03d} {k}"), BoolType())
            problem.add_fluent(stage, default_initial_value=False)
            stages.append(stage())
        links = _Chain(builder, unit_of_action, index, unit, len(chain), stages)
        new_action = links.action
        for step, primitive in enumerate(chain):
            item = tool if primitive in _TOOL_STEPS and tool else moved_label
            if primitive == "wait" or (item is None and primitive not in {"operate", "macro"}):
                new_action(step, primitive)  # nothing for the hands to do
                continue
            for hand in hand_objects:
                suffix = f" {hand.name}" if hands > 1 else ""
                if primitive == "work-with-both":
                    for other in hand_objects:
                        if other is hand:
                            continue
                        action = new_action(step, primitive, f" {hand.name} {other.name}")
                        thing = builder.obj("item", str(item))
                        action.add_precondition(holding(hand, thing))
                        action.add_precondition(free(other))
                        action.add_effect(holding(hand, thing), False)
                        action.add_effect(free(hand), True)
                    continue
                if primitive in {"operate", "macro"}:
                    new_action(step, primitive, suffix).add_precondition(free(hand))
                    continue
                thing = builder.obj("item", str(item))
                if primitive in {"grasp", "grasp-tool", "hold"}:
                    held.add(str(item))
                    action = new_action(step, primitive, suffix)
                    action.add_precondition(free(hand))
                    action.add_effect(free(hand), False)
                    action.add_effect(holding(hand, thing), True)
                    if primitive == "grasp-tool":  # or go on with the tool already in this hand
                        new_action(step, "keep-tool", suffix).add_precondition(holding(hand, thing))
                    continue
                action = new_action(step, primitive, suffix)
                action.add_precondition(holding(hand, thing))
                if primitive == "release":
                    action.add_effect(holding(hand, thing), False)
                    action.add_effect(free(hand), True)
                if primitive != "release" and receiver is not None and receiver in container_set:
                    action.add_precondition(upright(builder.obj("item", receiver)))
                if primitive == "pour-from" and item in container_set:
                    action.add_effect(upright(thing), False)  # the container poured from is left tilted
    inserted: set[str] = set()
    # Moves the tree never states, left for the planner to insert where needed.
    for item in sorted(held):
        for hand in hand_objects:
            action = builder.action(f"put down {item} {hand.name}")
            action.add_precondition(holding(hand, builder.obj("item", item)))
            action.add_effect(holding(hand, builder.obj("item", item)), False)
            action.add_effect(free(hand), True)
            inserted.add(action.name)
    for container in containers:
        for hand in hand_objects:
            action = builder.action(f"set upright {container} {hand.name}")
            action.add_precondition(free(hand))
            action.add_effect(upright(builder.obj("item", container)), True)
            inserted.add(action.name)
    for fact in sorted(initial):
        problem.set_initial_value(builder.fact(fact), True)
    for hand in hand_objects:
        problem.set_initial_value(free(hand), True)
    for container in containers:
        problem.set_initial_value(upright(builder.obj("item", container)), True)
    for fact in sorted(target):
        problem.add_goal(builder.fact(fact))
    return CompiledTask(
        problem,
        "primitive",
        builder.names,
        unit_of_action,
        tree.units,
        frozenset(initial),
        frozenset(target),
        hands,
        frozenset(inserted),
        builder.fact_fluents,
    )


CompileFunction = Callable[..., CompiledTask]

#: Compilation levels by name (the CLI's ``--level`` choices).
LEVELS: dict[str, CompileFunction] = {"object": compile_object_level, "primitive": compile_primitive_level}
