"""The super-FOON: a mini-FOON merged into the universal FOON after consolidating names.

LLM trees name things their own way; before merging, every label, state and motion of the mini-FOON
is mapped onto FOON's vocabulary where a rule finds it, and every mapping is reported:

``alias``        the alias table says so (``scallion`` → ``green onion``);
``spelling``     same name up to case, spaces, hyphens and singular forms
                 (``strawberries`` → ``strawberry``, ``cuttingboard`` → ``cutting board``,
                 ``oliveoil`` → ``olive oil``);
``glued-state``  a FOON state glued to a FOON label (``liquidmilk`` → ``milk`` in state ``liquid``,
                 ``groundpepper`` → ``pepper``, ground); on an object the state joins its states, in
                 an ingredient list it is dropped;
``state``        a state spelled differently from FOON's (``roughlychopped`` → ``roughly chopped``);
``motion``       a motion spelled differently (``pick and place`` → ``pick-and-place``).

Labels no rule maps stay as they are and are reported as unmatched: they cannot connect to FOON.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source, TaskTree
from foonplan.names import AliasTable, NameNormaliser, Vocabulary
from foonplan.names.normalise import space_insensitive_key
from foonplan.search.costs import motion_key
from foonplan.validate import foon_vocabulary


@dataclass(frozen=True)
class Consolidation:
    """One name mapped onto FOON's: what, to what, by which rule (and the state a glued label carried)."""

    kind: str  # "label", "state" or "motion"
    original: str
    canonical: str
    rule: str
    state: str | None = None

    def __str__(self) -> str:
        moved = f" + state {self.state!r}" if self.state else ""
        return f"{self.kind} {self.original!r} → {self.canonical!r}{moved} ({self.rule})"


@dataclass
class Consolidator:
    """Maps names onto FOON's vocabulary, remembering every mapping it made and every label it could not."""

    labels: Vocabulary
    states: Iterable[str]
    motions: Iterable[str]
    aliases: AliasTable = field(default_factory=AliasTable)
    normaliser: NameNormaliser = field(default_factory=NameNormaliser)
    applied: dict[tuple[str, str], Consolidation] = field(default_factory=dict)
    unmatched: dict[str, None] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._states = {space_insensitive_key(s): s for s in self.states}
        self._known_motions = set(self.motions)
        self._motions: dict[str, str] = {}
        # FOON marks some motions with a trailing '*'; a plain spelling is the better target.
        for motion in sorted(self._known_motions, key=lambda m: (m.endswith("*"), m)):
            self._motions.setdefault(motion_key(motion), motion)
        # Longest first, so that 'groundblack pepper' tries 'ground' before anything shorter.
        self._state_prefixes = sorted(self._states, key=len, reverse=True)

    def _record(self, kind: str, original: str, canonical: str, rule: str, state: str | None = None) -> None:
        self.applied.setdefault((kind, original), Consolidation(kind, original, canonical, rule, state))

    def label(self, label: str) -> tuple[str, str | None]:
        """(FOON label, glued state or None) for ``label``; the label itself when no rule applies."""
        if label in self.labels and self.labels.canonical(label) == label:
            return label, None
        aliased = self.aliases.lookup(label) or self.aliases.lookup(self.normaliser.normalise(label))
        if aliased is not None:
            self._record("label", label, aliased, "alias")
            return aliased, None
        known = self.labels.canonical(label)
        if known is not None:
            self._record("label", label, known, "spelling")
            return known, None
        glued = self._glued(label)
        if glued is not None:
            canonical, state = glued
            self._record("label", label, canonical, "glued-state", state)
            return canonical, state
        self.unmatched[label] = None
        return label, None

    def _glued(self, label: str) -> tuple[str, str] | None:
        key = space_insensitive_key(label)
        for prefix in self._state_prefixes:
            if key.startswith(prefix) and len(key) > len(prefix):
                rest = key[len(prefix) :]
                known = self.labels.canonical(rest)
                if known is not None:
                    return known, self._states[prefix]
        return None

    def state(self, state: str) -> str:
        known = self._states.get(space_insensitive_key(state))
        if known is None or known == state:
            return state
        self._record("state", state, known, "state")
        return known

    def motion(self, motion: str) -> str:
        if motion in self._known_motions:
            return motion
        known = self._motions.get(motion_key(motion))
        if known is None or known == motion:
            return motion
        self._record("motion", motion, known, "motion")
        return known

    def object(self, node: ObjectNode) -> ObjectNode:
        label, glued = self.label(node.label)
        states = tuple(self.state(s) for s in node.states)
        if glued is not None and glued not in states:
            states = (glued, *states)
        ingredients = tuple(self.label(i)[0] for i in node.ingredients)
        container = self.label(node.container)[0] if node.container is not None else None
        return ObjectNode(label, states, ingredients, container, in_motion=node.in_motion, category=node.category)

    def unit(self, unit: FunctionalUnit) -> FunctionalUnit:
        return FunctionalUnit(
            tuple(self.object(n) for n in unit.inputs),
            Motion(self.motion(unit.motion.label), time=unit.motion.time),
            tuple(self.object(n) for n in unit.outputs),
            source=unit.source,
        )

    def tree(self, tree: TaskTree) -> TaskTree:
        goal = self.object(tree.goal) if tree.goal is not None else None
        return TaskTree(tuple(self.unit(u) for u in tree.units), goal=goal, cost=tree.cost, name=tree.name)

    @property
    def consolidations(self) -> tuple[Consolidation, ...]:
        return tuple(self.applied.values())


@dataclass(frozen=True)
class SuperFoon:
    """The universal FOON with the consolidated mini-FOON merged in.

    ``mini`` is the consolidated mini-FOON (a subgraph of ``foon``); ``consolidator`` maps any object or
    tree of the original mini-FOON into this graph's names.
    """

    foon: Foon
    mini: Foon
    consolidator: Consolidator

    @property
    def consolidations(self) -> tuple[Consolidation, ...]:
        return self.consolidator.consolidations

    @property
    def unmatched(self) -> tuple[str, ...]:
        return tuple(self.consolidator.unmatched)


def build_super_foon(
    mini: Foon,
    universal: Foon,
    *,
    utensils: Iterable[str] = (),
    aliases: AliasTable | None = None,
    normaliser: NameNormaliser | None = None,
) -> SuperFoon:
    """Consolidate ``mini``'s names onto ``universal``'s and merge the two graphs (provenance kept)."""
    names = normaliser or NameNormaliser()
    objects = universal.objects()
    consolidator = Consolidator(
        labels=foon_vocabulary(objects, utensils, names),
        states={s for n in objects for s in n.states},
        motions=universal.motions(),
        aliases=aliases or AliasTable(),
        normaliser=names,
    )
    consolidated = Foon(name="consolidated mini-FOON")
    for unit in mini:
        renamed = consolidator.unit(unit)
        bare = FunctionalUnit(renamed.inputs, renamed.motion, renamed.outputs)
        consolidated.add(bare, sources=mini.sources(unit) or (Source("mini-FOON"),))
    merged = universal.merge(consolidated, name="super-FOON")
    return SuperFoon(merged, consolidated, consolidator)
