"""What the readers share: the lenient result type and the unit source naming."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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


def read_json_file(path: str | Path) -> Any:
    """Decoded JSON of a data file (kitchen, costs, progress lines); bad JSON is a :class:`FoonFormatError`
    naming the file, line and column."""
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise FoonFormatError(
            f"invalid JSON: {error.msg}", code="json.syntax", source=str(path), line=error.lineno, column=error.colno
        ) from error
