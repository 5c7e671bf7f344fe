"""Readers and writers: FOON text (three dialects) and the JSON unit format, behind one registry.

Each format has ``parse_<format>(path)`` wrapping ``parse_<format>_string(text)`` (strict: raise
:class:`~foonplan.errors.FoonFormatError` at the first malformed unit), ``*_lenient`` twins that keep
every good unit and return the errors, and ``<format>_to_string`` / ``write_<format>`` writers.
:data:`FORMATS` maps file extensions to formats for :func:`read_tree` and :func:`write_tree`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from foonplan.errors import FoonFormatError
from foonplan.formats.common import LenientRead, read_json_file
from foonplan.formats.foon_json import (
    decode_unit,
    encode_object,
    encode_unit,
    foon_json_to_string,
    parse_foon_json,
    parse_foon_json_lenient,
    parse_foon_json_string,
    parse_foon_json_string_lenient,
    write_foon_json,
)
from foonplan.formats.foon_text import (
    TextDialect,
    detect_text_dialect,
    foon_text_to_string,
    parse_foon_text,
    parse_foon_text_lenient,
    parse_foon_text_string,
    parse_foon_text_string_lenient,
    write_foon_text,
)
from foonplan.model import Foon, FunctionalUnit, TaskTree

Units = TaskTree | Foon | Iterable[FunctionalUnit]


@dataclass(frozen=True)
class Format:
    """One file format: its name and its string reader, lenient reader and writer."""

    name: str
    parse_string: Callable[..., TaskTree]
    parse_string_lenient: Callable[..., LenientRead]
    to_string: Callable[..., str]


def _text_to_string(units: Units, **options: object) -> str:
    dialect = options.get("dialect", TextDialect.SUBGRAPH)
    return foon_text_to_string(units, dialect=TextDialect(str(dialect)))


def _json_to_string(units: Units, **options: object) -> str:
    return foon_json_to_string(units)


FOON_TEXT = Format("foon-text", parse_foon_text_string, parse_foon_text_string_lenient, _text_to_string)
FOON_JSON = Format("foon-json", parse_foon_json_string, parse_foon_json_string_lenient, _json_to_string)

#: File extension → format, for :func:`read_tree`, :func:`write_tree` and the CLI.
FORMATS: dict[str, Format] = {".txt": FOON_TEXT, ".foon": FOON_TEXT, ".json": FOON_JSON}


def format_for(path: str | Path) -> Format:
    """The format of ``path``, from its extension."""
    suffix = Path(path).suffix.lower()
    try:
        return FORMATS[suffix]
    except KeyError:
        known = ", ".join(sorted(FORMATS))
        raise FoonFormatError(
            f"unknown file extension {suffix or '(none)'!r}; expected one of {known}",
            code="format.unknown-extension",
            source=str(path),
        ) from None


def read_tree(path: str | Path) -> TaskTree:
    """Read a task tree (or any list of units) from a file, the format chosen by its extension."""
    fmt = format_for(path)
    return fmt.parse_string(Path(path).read_text(encoding="utf-8"), source=str(path))


def read_tree_lenient(path: str | Path) -> LenientRead:
    """Read leniently: every good unit, and one error per unit that could not be read."""
    fmt = format_for(path)
    return fmt.parse_string_lenient(Path(path).read_text(encoding="utf-8"), source=str(path))


def write_tree(units: Units, path: str | Path, *, dialect: TextDialect | str = TextDialect.SUBGRAPH) -> None:
    """Write units to a file, the format chosen by its extension (``dialect`` applies to text)."""
    fmt = format_for(path)
    Path(path).write_text(fmt.to_string(units, dialect=dialect), encoding="utf-8")


__all__ = [
    "FOON_JSON",
    "FOON_TEXT",
    "FORMATS",
    "Format",
    "LenientRead",
    "TextDialect",
    "decode_unit",
    "detect_text_dialect",
    "encode_object",
    "encode_unit",
    "foon_json_to_string",
    "foon_text_to_string",
    "format_for",
    "parse_foon_json",
    "parse_foon_json_lenient",
    "parse_foon_json_string",
    "parse_foon_json_string_lenient",
    "parse_foon_text",
    "parse_foon_text_lenient",
    "parse_foon_text_string",
    "parse_foon_text_string_lenient",
    "read_json_file",
    "read_tree",
    "read_tree_lenient",
    "write_foon_json",
    "write_foon_text",
]
