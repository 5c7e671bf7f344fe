"""Object nodes: the things a robot works with, in the states it finds or leaves them."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from foonplan.errors import FoonModelError

# Characters that would break the FOON text format (tab-separated fields, [relative], {a,b}) or a line
# (every character str.splitlines() breaks at).
LINE_BREAKS = frozenset("\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029")
_FORBIDDEN_IN_NAMES = frozenset("\t[]{}") | LINE_BREAKS
_FORBIDDEN_IN_INGREDIENTS = _FORBIDDEN_IN_NAMES | {","}

ObjectKey = tuple[str, tuple[str, ...], tuple[str, ...], str | None]


def check_name(value: object, what: str, forbidden: frozenset[str] = _FORBIDDEN_IN_NAMES) -> str:
    if not isinstance(value, str):
        raise FoonModelError(f"{what} must be a string, got {type(value).__name__} {value!r}", code="model.type")
    if not value or value != value.strip():
        raise FoonModelError(
            f"{what} must be a non-empty string without surrounding spaces, got {value!r}",
            code="model.empty-name" if not value.strip() else "model.untrimmed-name",
        )
    if not forbidden.isdisjoint(value):
        bad = sorted(set(value) & forbidden)
        raise FoonModelError(f"{what} {value!r} contains {''.join(bad)!r}", code="model.bad-character")
    return value


def _restore(cls: type[FastPickle], state: tuple[object, ...]) -> FastPickle:
    restored = object.__new__(cls)
    for name, value in zip(cls.__slots__, state, strict=True):
        object.__setattr__(restored, name, value)
    if "_hash" in cls.__slots__:
        # String hashes differ between processes: a cached hash is recomputed, never unpickled.
        object.__setattr__(restored, "_hash", hash(restored._key))  # type: ignore[attr-defined]
    return restored


class FastPickle:
    """Pickle support for frozen slotted dataclasses that skips the generic (slow) dataclass path.

    The knowledge-base cache unpickles tens of thousands of nodes; the stock ``__setstate__`` of a
    frozen slotted dataclass looks up its fields on every call and dominated a warm load. (The
    ``dataclass`` decorator installs its own ``__getstate__``/``__setstate__`` on each class, so the
    override has to be ``__reduce__``.)
    """

    __slots__: tuple[str, ...] = ()

    def __reduce__(self) -> tuple[object, ...]:
        state = tuple(getattr(self, name) if name != "_hash" else 0 for name in self.__slots__)
        return (_restore, (type(self), state))


@dataclass(frozen=True, slots=True)
class TextState(FastPickle):
    """One ``S`` line of the FOON text format, kept so that text files are rewritten faithfully.

    ``relative`` is the object in brackets (``in [bowl]``, ``attached to [mixer]``), ``ingredients`` the
    set in braces (``contains {salt,sugar}``, ``greased {butter}``); a plain state has neither.

    Examples
    --------
    >>> TextState("in", relative="bowl").is_plain
    False
    >>> TextState("sliced").is_plain
    True
    """

    name: str
    relative: str | None = None
    ingredients: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_name(self.name, "state name")
        if self.relative is not None:
            check_name(self.relative, "related object")
        if not isinstance(self.ingredients, tuple):
            object.__setattr__(self, "ingredients", tuple(self.ingredients))
        for ingredient in self.ingredients:
            check_name(ingredient, "ingredient", _FORBIDDEN_IN_INGREDIENTS)
        if self.relative is not None and self.ingredients:
            raise FoonModelError(
                f"state {self.name!r} has both a related object and ingredients", code="model.state-both"
            )

    @property
    def is_plain(self) -> bool:
        return self.relative is None and not self.ingredients


def _dedupe(items: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(items))


@dataclass(frozen=True, eq=False, slots=True)
class ObjectNode(FastPickle):
    """An object in FOON: a label, its states, what it contains and what it is in.

    Two nodes are equal when they mean the same object: same label, same *set* of states, same *set*
    of ingredients and same container. Everything else is annotation and does not take part in
    equality or hashing: ``in_motion`` (the text format's 0/1 flag: the object is moved or used by the
    motion), ``category`` (the text format's goal marker, a dish category index) and ``text_states``
    (the state lines exactly as a text file wrote them, relation words included).

    Labels are compared as given; name normalisation is a policy of :mod:`foonplan.names`.

    Examples
    --------
    >>> a = ObjectNode("onion", states=("whole", "unpeeled"))
    >>> b = ObjectNode("onion", states=("unpeeled", "whole"), in_motion=True)
    >>> a == b, hash(a) == hash(b)
    (True, True)
    >>> print(ObjectNode("tomato", states=("sliced",), container="cutting board"))
    tomato (sliced) in [cutting board]
    """

    label: str
    states: tuple[str, ...] = ()
    ingredients: tuple[str, ...] = ()
    container: str | None = None
    in_motion: bool = field(default=False, compare=False)
    category: int | None = field(default=None, compare=False)
    text_states: tuple[TextState, ...] | None = field(default=None, compare=False)
    _key: ObjectKey = field(init=False, repr=False, compare=False)
    _hash: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_name(self.label, "object label")
        if not isinstance(self.states, tuple):
            object.__setattr__(self, "states", tuple(self.states))
        if not isinstance(self.ingredients, tuple):
            object.__setattr__(self, "ingredients", tuple(self.ingredients))
        states = _dedupe(self.states)
        ingredients = _dedupe(self.ingredients)
        object.__setattr__(self, "states", states)
        object.__setattr__(self, "ingredients", ingredients)
        for state in states:
            check_name(state, f"state of {self.label!r}")
        for ingredient in ingredients:
            check_name(ingredient, f"ingredient of {self.label!r}", _FORBIDDEN_IN_INGREDIENTS)
        if self.container is not None:
            check_name(self.container, f"container of {self.label!r}")
        if not isinstance(self.in_motion, bool):
            raise FoonModelError(f"in_motion of {self.label!r} must be a bool", code="model.type")
        if self.category is not None and (not isinstance(self.category, int) or self.category < 0):
            raise FoonModelError(
                f"category of {self.label!r} must be a non-negative int, got {self.category!r}",
                code="model.type",
            )
        if self.text_states is not None:
            if not isinstance(self.text_states, tuple):
                object.__setattr__(self, "text_states", tuple(self.text_states))
            assert self.text_states is not None
            view = fields_from_text_states(self.text_states)
            if (frozenset(view[0]), frozenset(view[1]), view[2]) != (
                frozenset(states),
                frozenset(ingredients),
                self.container,
            ):
                raise FoonModelError(
                    f"text_states of {self.label!r} disagree with its states, ingredients and container; "
                    "pass text_states=None when changing those fields",
                    code="model.text-states-mismatch",
                )
        key = (self.label, tuple(sorted(states)), tuple(sorted(ingredients)), self.container)
        object.__setattr__(self, "_key", key)
        object.__setattr__(self, "_hash", hash(key))

    @classmethod
    def from_text_states(
        cls,
        label: str,
        text_states: tuple[TextState, ...],
        *,
        in_motion: bool = False,
        category: int | None = None,
    ) -> ObjectNode:
        """Build a node from text-format state lines, deriving states, ingredients and container.

        The derivation is the one the FOON data uses to turn its text files into JSON: plain states
        stay states, the last ``{..}`` set is the ingredients and the last ``[..]`` object is the
        container. (So ``covered {blender lid}`` followed by ``contains {basil}`` gives ingredients
        ``basil``; the full lines stay in :attr:`text_states`.)

        Examples
        --------
        >>> node = ObjectNode.from_text_states(
        ...     "pot", (TextState("greased", ingredients=("butter",)), TextState("on", relative="stove")))
        >>> node.states, node.ingredients, node.container
        ((), ('butter',), 'stove')
        """
        states, ingredients, container = fields_from_text_states(text_states)
        return cls(
            label,
            states=states,
            ingredients=ingredients,
            container=container,
            in_motion=in_motion,
            category=category,
            text_states=text_states,
        )

    @property
    def key(self) -> ObjectKey:
        """The canonical identity: label, sorted states, sorted ingredients, container."""
        return self._key

    @property
    def relations(self) -> tuple[tuple[str, str], ...]:
        """(relation word, related object) pairs, e.g. ``("in", "bowl")``; from text when known."""
        if self.text_states is not None:
            return tuple((s.name, s.relative) for s in self.text_states if s.relative is not None)
        return (("in", self.container),) if self.container is not None else ()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ObjectNode):
            return NotImplemented
        return self._key == other._key

    def __hash__(self) -> int:
        return self._hash

    def __str__(self) -> str:
        return describe_object(self.label, self.states, self.ingredients, self.container)


def describe_object(
    label: str, states: Sequence[str] = (), ingredients: Sequence[str] = (), container: str | None = None
) -> str:
    """One line for an object (or a pattern of one): ``tomato (sliced) {salt} in [bowl]``."""
    text = label
    if states:
        text += f" ({', '.join(states)})"
    if ingredients:
        text += f" {{{', '.join(ingredients)}}}"
    if container is not None:
        text += f" in [{container}]"
    return text


def fields_from_text_states(
    text_states: tuple[TextState, ...],
) -> tuple[tuple[str, ...], tuple[str, ...], str | None]:
    """(states, ingredients, container) of an object described by text-format state lines."""
    states: list[str] = []
    ingredients: list[str] = []
    container: str | None = None
    for state in text_states:
        if state.relative is not None:
            container = state.relative
        elif state.ingredients:
            ingredients = list(state.ingredients)
        else:
            states.append(state.name)
    return _dedupe(tuple(states)), _dedupe(tuple(ingredients)), container


def text_states_from_fields(node: ObjectNode) -> tuple[TextState, ...]:
    """The state lines to write for ``node``: its own if it was read from text, else synthesised.

    Synthesised lines put the container first (``in [bowl]``), then the plain states, then
    ``contains {..}``, which is how the FOON subgraphs order them.
    """
    if node.text_states is not None:
        return node.text_states
    lines: list[TextState] = []
    if node.container is not None:
        lines.append(TextState("in", relative=node.container))
    lines.extend(TextState(state) for state in node.states)
    if node.ingredients:
        lines.append(TextState("contains", ingredients=node.ingredients))
    return tuple(lines)
