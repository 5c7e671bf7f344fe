"""What the readers share: the lenient result type and the unit source naming."""

from __future__ import annotations

from dataclasses import dataclass

from foonplan.errors import FoonFormatError
from foonplan.model import TaskTree


@dataclass(frozen=True)
class LenientRead:
    """The result of a lenient read: every unit that could be read, and an error for each one that could not.

    ``errors`` holds one :class:`~foonplan.errors.FoonFormatError` per rejected unit (or per problem
    outside any unit); ``tree`` holds all the other units, in file order.
    """

    tree: TaskTree
    errors: tuple[FoonFormatError, ...]

    @property
    def ok(self) -> bool:
        return not self.errors


def document_name(source: str | None) -> str:
    return source if source is not None else "<string>"
