"""Goal patterns: which objects of a graph a request for "salad" (in some state) means."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from foonplan.errors import GoalNotFoundError, SearchError
from foonplan.model import ObjectNode, describe_object
from foonplan.names import NameNormaliser, state_key


@dataclass(frozen=True)
class GoalPattern:
    """An object pattern: a label and, optionally, states, ingredients and a container.

    An object matches when its label names the same thing (through the name normaliser), it has every
    state of the pattern and every ingredient of the pattern (subset match), and, when the pattern
    names a container, the same container.

    Examples
    --------
    >>> pattern = GoalPattern("Tomatoes", states=("sliced",))
    >>> pattern.matches(ObjectNode("tomato", ("sliced", "fresh"), container="plate"))
    True
    >>> pattern.matches(ObjectNode("tomato", ("whole",)))
    False
    """

    label: str
    states: tuple[str, ...] = ()
    ingredients: tuple[str, ...] = ()
    container: str | None = None
    normaliser: NameNormaliser = field(default_factory=NameNormaliser, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.label, str) or not self.label.strip():
            raise SearchError(f"a goal needs a non-empty label, got {self.label!r}")
        for name in ("states", "ingredients"):
            if not isinstance(getattr(self, name), tuple):
                object.__setattr__(self, name, tuple(getattr(self, name)))

    @classmethod
    def for_object(cls, node: ObjectNode, normaliser: NameNormaliser | None = None) -> GoalPattern:
        """A pattern matching ``node`` (and any object with at least its states and ingredients)."""
        return cls(node.label, node.states, node.ingredients, node.container, normaliser or NameNormaliser())

    def matches(self, node: ObjectNode) -> bool:
        names = self.normaliser
        if not names.same(node.label, self.label):
            return False
        have_states = {state_key(s) for s in node.states}
        if any(state_key(s) not in have_states for s in self.states):
            return False
        if self.ingredients:
            have = [names.keys(i) for i in node.ingredients]
            for wanted in self.ingredients:
                keys = names.keys(wanted)
                if not any(keys & k for k in have):
                    return False
        return self.container is None or (node.container is not None and names.same(node.container, self.container))

    def __str__(self) -> str:
        return describe_object(self.label, self.states, self.ingredients, self.container or None)


@dataclass(frozen=True)
class AnyOf(GoalPattern):
    """A goal met by any of some exact objects (e.g. the dish as each LLM sample ended it).

    ``label`` is the first object's; matching is by object equality, not by pattern.
    """

    objects: tuple[ObjectNode, ...] = ()

    @classmethod
    def of(cls, objects: Iterable[ObjectNode]) -> AnyOf:
        nodes = tuple(dict.fromkeys(objects))
        if not nodes:
            raise SearchError("AnyOf needs at least one object")
        return cls(nodes[0].label, objects=nodes)

    def matches(self, node: ObjectNode) -> bool:
        return node in self.objects

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(n.label for n in self.objects))

    def __str__(self) -> str:
        return " | ".join(str(n) for n in self.objects)


def as_goal(goal: GoalPattern | ObjectNode | str, normaliser: NameNormaliser | None = None) -> GoalPattern:
    if isinstance(goal, GoalPattern):
        return goal
    if isinstance(goal, ObjectNode):
        return GoalPattern.for_object(goal, normaliser)
    if isinstance(goal, str):
        return GoalPattern(goal, normaliser=normaliser or NameNormaliser())
    raise SearchError(f"a goal must be a GoalPattern, an ObjectNode or a label, got {goal!r}")


def match_goal_objects(objects: Iterable[ObjectNode], goal: GoalPattern) -> list[ObjectNode]:
    """The objects matching ``goal``, in the given order; raises :class:`GoalNotFoundError` when none does.

    The error lists the objects with the right label (when the states or container ruled them out) or
    labels that look alike, so a typo or a wrong state is easy to see.
    """
    candidates = list(objects)
    found = [node for node in candidates if goal.matches(node)]
    if found:
        return found
    same_label = [node for node in candidates if goal.normaliser.same(node.label, goal.label)]
    if same_label:
        shown = "; ".join(str(node) for node in same_label[:8])
        more = f" and {len(same_label) - 8} more" if len(same_label) > 8 else ""
        raise GoalNotFoundError(f"no object matches goal {goal}; objects labelled {goal.label!r}: {shown}{more}")
    import difflib

    labels = sorted({node.label for node in candidates})
    close = difflib.get_close_matches(goal.normaliser.normalise(goal.label), labels, n=5, cutoff=0.6)
    hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
    raise GoalNotFoundError(f"no object labelled {goal.label!r} in the graph{hint}")
