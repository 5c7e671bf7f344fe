"""The syntax of one state shared by both formats: ``name``, ``name [object]`` or ``name {a,b}``.

The text format separates the argument with a tab, but files also use a space (``under [cooking
pan]``), and JSON files converted from text carry such states as single strings; both are read the
same way, so brackets and braces are always understood, never kept as opaque text.
"""

from __future__ import annotations

from foonplan.errors import FoonModelError
from foonplan.model import TextState


class StateSyntaxError(Exception):
    """A state could not be read. ``offset`` is the 0-based position in the argument, when known."""

    def __init__(self, message: str, code: str, offset: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.code = code
        self.offset = offset


def split_state(text: str) -> tuple[str, str]:
    """Split ``'under [cooking pan]'`` into ``('under', '[cooking pan]')``; a plain state has no argument.

    Examples
    --------
    >>> split_state("under [cooking pan]"), split_state("sliced")
    (('under', '[cooking pan]'), ('sliced', ''))
    """
    positions = [at for at in (text.find("["), text.find("{")) if at > 0]
    if not positions:
        return text.strip(), ""
    at = min(positions)
    return text[:at].strip(), text[at:].strip()


def parse_state(name: str, argument: str = "") -> TextState:
    """Build a :class:`TextState` from a state name and its argument (``[object]``, ``{a,b}`` or empty).

    Examples
    --------
    >>> parse_state("contains", "{salt, sugar}")
    TextState(name='contains', relative=None, ingredients=('salt', 'sugar'))
    >>> parse_state("in", "[bowl")
    Traceback (most recent call last):
    ...
    foonplan.formats.state_syntax.StateSyntaxError: unbalanced '[' in state 'in': expected ']' before \
the end of the line
    """
    stray = next((i for i, ch in enumerate(name) if ch in "[]{}"), None)
    if stray is not None:
        raise StateSyntaxError(
            f"state name {name!r} contains {name[stray]!r}; expected 'state<TAB>[object]' "
            "or 'state<TAB>{ingredient,...}'",
            "unbalanced",
        )
    try:
        if not argument:
            return TextState(name)
        closer = {"[": "]", "{": "}"}.get(argument[0])
        if closer is None:
            raise StateSyntaxError(
                f"argument of state {name!r} must be '[object]' or '{{ingredient,...}}', got {argument!r}",
                "state-argument",
                0,
            )
        # The argument is one bracketed group and nothing else: find the first character that breaks it.
        for offset, char in enumerate(argument[1:], start=1):
            if char == closer:
                if offset != len(argument) - 1:
                    raise StateSyntaxError(
                        f"unexpected text after {closer!r} in state {name!r}: {argument[offset + 1 :]!r}",
                        "unbalanced",
                        offset + 1,
                    )
                break
            if char in "[]{}":
                raise StateSyntaxError(
                    f"unbalanced {argument[0]!r} in state {name!r}: found {char!r} before the closing {closer!r}",
                    "unbalanced",
                    offset,
                )
        else:
            raise StateSyntaxError(
                f"unbalanced {argument[0]!r} in state {name!r}: expected {closer!r} before the end of the line",
                "unbalanced",
                len(argument),
            )
        body = argument[1:-1].strip()
        if not body:
            raise StateSyntaxError(f"state {name!r} has an empty {argument[0]}{closer}", "empty-argument", 0)
        if closer == "]":
            return TextState(name, relative=body)
        ingredients = tuple(part.strip() for part in body.split(","))
        if not all(ingredients):
            raise StateSyntaxError(
                f"ingredient set {argument!r} of state {name!r} has an empty entry", "empty-ingredient", 0
            )
        return TextState(name, ingredients=ingredients)
    except FoonModelError as error:
        raise StateSyntaxError(error.message, error.code.removeprefix("model.")) from error
