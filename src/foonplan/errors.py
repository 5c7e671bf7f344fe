"""The exceptions foonplan raises, under one root.

Every error the library raises on purpose is a :class:`FoonplanError`, so a caller can catch the family
without catching programming errors. The branches say which stage failed::

    FoonplanError
    ├── FoonModelError          a model object was built with values that break its invariants
    ├── FoonFormatError         a file or string could not be read (file, line, column or JSON path)
    ├── DataNotFoundError       no data directory with the FOON material was found
    ├── DataFetchError          downloading or checking the FOON material failed
    ├── SearchError             a search was asked something it cannot answer
    │   └── GoalNotFoundError   no object in the graph matches the goal pattern
    ├── LLMError                talking to a language model failed (the API key is never in the message)
    └── PlanningError           PDDL compilation or a planner failed

This module imports nothing from foonplan: every layer, the model included, may import it.
"""

from __future__ import annotations

from dataclasses import dataclass


class FoonplanError(Exception):
    """Root of every exception foonplan raises on purpose."""


class FoonModelError(FoonplanError, ValueError):
    """A model object was constructed with values that break its invariants (e.g. an empty label)."""

    def __init__(self, message: str, *, code: str = "model.invalid") -> None:
        super().__init__(message)
        self.message = message
        self.code = code

    def __reduce__(self) -> tuple[object, ...]:
        return (_rebuild, (type(self), (self.message,), {"code": self.code}))


@dataclass(frozen=True)
class Location:
    """Where in a source something was found: any of file, line, column, JSON path and unit index."""

    source: str | None = None
    line: int | None = None
    column: int | None = None
    json_path: str | None = None
    unit_index: int | None = None

    def __str__(self) -> str:
        parts: list[str] = []
        head = self.source or "<string>"
        if self.line is not None:
            head += f":{self.line}"
            if self.column is not None:
                head += f":{self.column}"
        parts.append(head)
        if self.json_path:
            parts.append(self.json_path)
        if self.unit_index is not None:
            parts.append(f"unit {self.unit_index}")
        return ", ".join(parts)


class FoonFormatError(FoonplanError):
    """A FOON file or string is malformed.

    The message starts with the location (``file:line[:column]``, the JSON path and the index of the
    functional unit when known), then says what was expected. ``code`` is a stable identifier of the
    kind of problem (e.g. ``text.state-before-object``), usable by validation reports and tests.
    """

    def __init__(
        self,
        message: str,
        *,
        code: str,
        source: str | None = None,
        line: int | None = None,
        column: int | None = None,
        json_path: str | None = None,
        unit_index: int | None = None,
    ) -> None:
        self.message = message
        self.code = code
        self.location = Location(source, line, column, json_path, unit_index)
        super().__init__(f"{self.location}: {message}")

    def __reduce__(self) -> tuple[object, ...]:
        # Keyword-only arguments: the default exception pickling would lose them.
        where = self.location
        options = {
            "code": self.code,
            "source": where.source,
            "line": where.line,
            "column": where.column,
            "json_path": where.json_path,
            "unit_index": where.unit_index,
        }
        return (_rebuild, (type(self), (self.message,), options))

    @property
    def source(self) -> str | None:
        return self.location.source

    @property
    def line(self) -> int | None:
        return self.location.line

    @property
    def column(self) -> int | None:
        return self.location.column

    @property
    def json_path(self) -> str | None:
        return self.location.json_path

    @property
    def unit_index(self) -> int | None:
        return self.location.unit_index


def _rebuild(cls: type[Exception], args: tuple[object, ...], options: dict[str, object]) -> Exception:
    return cls(*args, **options)


class DataNotFoundError(FoonplanError):
    """No data directory holding the FOON material was found; the message says how to get one."""


class DataFetchError(FoonplanError):
    """Downloading, checking or unpacking the public FOON material failed."""


class SearchError(FoonplanError):
    """A search was given inputs it cannot work with (e.g. a negative k, a malformed goal)."""


class GoalNotFoundError(SearchError):
    """No object of the graph matches the goal pattern."""


class LLMError(FoonplanError):
    """A language-model call failed for good (after retries). Messages never contain the API key."""


class PlanningError(FoonplanError):
    """Compiling a task tree to PDDL or running a planner failed."""
