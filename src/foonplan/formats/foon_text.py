"""The FOON text format, in its three dialects.

A file is a sequence of functional units separated by ``//`` lines. Within a unit, ``O`` lines start
objects, the ``S`` lines after an ``O`` line are that object's states, and the one ``M`` line names the
motion: objects before it are inputs, objects after it outputs. ``#`` lines are comments.

Dialects (the reader detects them line by line; the writer is told which to write):

``subgraph`` (the default; the files of the FOON subgraph collection)
    ``O\\ttomato\\t1`` (label, then 1 if the motion moves or uses the object, then optionally the dish
    category index of a goal object), ``S\\ton\\t[cutting board]``, ``M\\tslice\\t<1:07-1:14>``.
``foon_api``
    numeric ids after the tags, time stamps as two fields: ``O143\\tcutting board\\t0``,
    ``S23\\tcontains\\t{tomato}``, ``M79\\tslice\\t1:07\\t1:14``.
``bare``
    no motion flag: ``O\\tonion``.

A state's argument is either a related object in brackets (``in [bowl]``) or an ingredient set in
braces (``contains {salt,sugar}``); both are parsed into the model, not kept as text.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from io import StringIO
from pathlib import Path
from typing import TextIO

from foonplan.errors import FoonFormatError, FoonModelError
from foonplan.formats.common import LenientRead, document_name
from foonplan.formats.state_syntax import StateSyntaxError, parse_state, split_state
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source, TaskTree, TextState
from foonplan.model.objects import text_states_from_fields


class TextDialect(enum.StrEnum):
    SUBGRAPH = "subgraph"
    FOON_API = "foon_api"
    BARE = "bare"


# -- reading ------------------------------------------------------------------------------------


@dataclass
class _PendingObject:
    label: str
    in_motion: bool
    category: int | None
    line: int
    states: list[TextState] = field(default_factory=list)


@dataclass
class _PendingUnit:
    index: int
    start_line: int
    inputs: list[_PendingObject] = field(default_factory=list)
    outputs: list[_PendingObject] = field(default_factory=list)
    motion: Motion | None = None
    motion_line: int | None = None

    @property
    def current(self) -> _PendingObject | None:
        side = self.outputs if self.motion is not None else self.inputs
        return side[-1] if side else None

    def is_empty(self) -> bool:
        return not self.inputs and self.motion is None


class _UnitError(Exception):
    """Internal: the unit being read is broken; carries the error to record."""

    def __init__(self, error: FoonFormatError) -> None:
        super().__init__(str(error))
        self.error = error


class _TextReader:
    def __init__(self, text: str, source: str | None, lenient: bool) -> None:
        self.lines = text.splitlines()
        self.source = source
        self.lenient = lenient
        self.units: list[FunctionalUnit] = []
        self.errors: list[FoonFormatError] = []
        self.comments: list[str] = []
        self.unit_count = 0

    def error(
        self, message: str, code: str, line: int, *, column: int | None = None, unit: int | None = None
    ) -> FoonFormatError:
        return FoonFormatError(message, code=code, source=self.source, line=line, column=column, unit_index=unit)

    def read(self) -> None:
        unit: _PendingUnit | None = None
        skipping = False  # lenient mode: ignore the rest of a broken unit, up to the next '//'
        for number, raw in enumerate(self.lines, start=1):
            line = raw.rstrip("\r\n")
            stripped = line.strip()
            if not stripped:
                continue
            if stripped.startswith("#"):
                self.comments.append(line.lstrip()[1:])
                continue
            if stripped == "//":
                if unit is not None and not skipping:
                    self._finish(unit, number, at_end=False)
                unit, skipping = None, False
                continue
            if skipping:
                continue
            if unit is None:
                unit = _PendingUnit(index=self.unit_count, start_line=number)
                self.unit_count += 1
            try:
                self._read_line(unit, line, number)
            except _UnitError as rejected:
                self._reject(rejected.error)
                skipping = True
        if unit is not None and not skipping:
            self._finish(unit, len(self.lines), at_end=True)

    def _reject(self, error: FoonFormatError) -> None:
        if not self.lenient:
            raise error
        self.errors.append(error)

    def _finish(self, unit: _PendingUnit, line: int, *, at_end: bool) -> None:
        try:
            if unit.is_empty():
                return
            where = f"unit starting at line {unit.start_line}"
            if unit.motion is None:
                ending = "the file ended" if at_end else f"'//' at line {line}"
                raise _UnitError(
                    self.error(
                        f"{where} has no 'M' (motion) line before {ending}; expected "
                        "input objects, one motion line, then output objects",
                        "text.no-motion",
                        line,
                        unit=unit.index,
                    )
                )
            if not unit.outputs:
                raise _UnitError(
                    self.error(
                        f"{where} has no output object after its motion line {unit.motion_line}"
                        + (" (the file ended: truncated unit?)" if at_end else ""),
                        "text.no-outputs",
                        line,
                        unit=unit.index,
                    )
                )
            self.units.append(self._build(unit))
        except _UnitError as rejected:
            self._reject(rejected.error)

    def _build(self, unit: _PendingUnit) -> FunctionalUnit:
        try:
            inputs = tuple(self._build_object(o) for o in unit.inputs)
            outputs = tuple(self._build_object(o) for o in unit.outputs)
            assert unit.motion is not None
            return FunctionalUnit(
                inputs,
                unit.motion,
                outputs,
                source=Source(document_name(self.source), unit.index, unit.start_line),
            )
        except FoonModelError as error:
            raise _UnitError(
                self.error(error.message, "text." + error.code, unit.start_line, unit=unit.index)
            ) from error

    def _build_object(self, pending: _PendingObject) -> ObjectNode:
        try:
            return ObjectNode.from_text_states(
                pending.label,
                tuple(pending.states),
                in_motion=pending.in_motion,
                category=pending.category,
            )
        except FoonModelError as error:
            raise _UnitError(self.error(error.message, "text." + error.code, pending.line)) from error

    def _read_line(self, unit: _PendingUnit, line: str, number: int) -> None:
        fields = line.split("\t")
        while fields and not fields[-1].strip():
            fields.pop()
        tag = fields[0].strip()
        kind, ident = tag[:1], tag[1:]
        if kind not in {"O", "S", "M"} or (ident and not ident.isdigit()):
            raise _UnitError(
                self.error(
                    f"unknown line tag {tag!r}; expected 'O' (object), 'S' (state), 'M' (motion), "
                    "'//' (end of unit) or '#' (comment)",
                    "text.unknown-tag",
                    number,
                    column=1,
                    unit=unit.index,
                )
            )
        values = [value.strip() for value in fields[1:]]
        if kind == "O":
            self._read_object(unit, values, number)
        elif kind == "S":
            self._read_state(unit, values, number, line)
        else:
            self._read_motion(unit, values, number)

    def _read_object(self, unit: _PendingUnit, values: list[str], number: int) -> None:
        if not values or not values[0]:
            raise _UnitError(self.error("object line has no label", "text.empty-label", number, unit=unit.index))
        if len(values) > 3:
            raise _UnitError(
                self.error(
                    f"object line has {len(values)} fields after the tag; expected label, "
                    "optional 0/1 motion flag and optional category number",
                    "text.object-fields",
                    number,
                    unit=unit.index,
                )
            )
        in_motion = False
        if len(values) >= 2:
            if not values[1].isdigit() or int(values[1]) not in {0, 1}:
                raise _UnitError(
                    self.error(
                        f"motion flag of object {values[0]!r} must be 0 or 1, got {values[1]!r}",
                        "text.bad-flag",
                        number,
                        unit=unit.index,
                    )
                )
            in_motion = int(values[1]) == 1
        category: int | None = None
        if len(values) == 3:
            if not values[2].isdigit():
                raise _UnitError(
                    self.error(
                        f"category of object {values[0]!r} must be a number, got {values[2]!r}",
                        "text.bad-category",
                        number,
                        unit=unit.index,
                    )
                )
            category = int(values[2])
        pending = _PendingObject(values[0], in_motion, category, number)
        (unit.outputs if unit.motion is not None else unit.inputs).append(pending)

    def _read_state(self, unit: _PendingUnit, values: list[str], number: int, line: str) -> None:
        current = unit.current
        if current is None:
            after = "the motion line" if unit.motion is not None else "the start of the unit"
            raise _UnitError(
                self.error(
                    f"state line comes before any object line (after {after}); expected an 'O' line first",
                    "text.state-before-object",
                    number,
                    column=1,
                    unit=unit.index,
                )
            )
        if not values or not values[0]:
            raise _UnitError(self.error("state line has no state", "text.empty-state", number, unit=unit.index))
        name, argument = values[0], " ".join(values[1:]).strip()
        if not argument:
            # Some files put the argument after a space instead of a tab: 'under [cooking pan]'.
            name, argument = split_state(name)
        column = line.find(argument) + 1 if argument else None
        try:
            state = parse_state(name, argument)
        except StateSyntaxError as error:
            at = column + error.offset if column is not None and error.offset is not None else column
            raise _UnitError(
                self.error(error.message, "text." + error.code, number, column=at, unit=unit.index)
            ) from error
        current.states.append(state)

    def _read_motion(self, unit: _PendingUnit, values: list[str], number: int) -> None:
        if unit.motion is not None:
            raise _UnitError(
                self.error(
                    f"second motion line in one unit (the first is at line {unit.motion_line}); "
                    "expected '//' between units",
                    "text.two-motions",
                    number,
                    column=1,
                    unit=unit.index,
                )
            )
        if not unit.inputs:
            raise _UnitError(
                self.error(
                    "motion line comes before any input object; expected 'O' lines first",
                    "text.no-inputs",
                    number,
                    column=1,
                    unit=unit.index,
                )
            )
        if not values or not values[0]:
            raise _UnitError(self.error("motion line has no motion name", "text.empty-motion", number, unit=unit.index))
        try:
            unit.motion = Motion(values[0], time=_parse_time(values[1:]))
        except FoonModelError as error:
            raise _UnitError(self.error(error.message, "text." + error.code, number, unit=unit.index)) from error
        unit.motion_line = number


def _parse_time(fields: list[str]) -> str | None:
    """The time stamp of a motion line: ``<1:07-1:14>``, ``<Assumed>`` or the two fields of foon_api."""
    parts = [part.strip().lstrip("<").rstrip(">").strip() for part in fields if part.strip()]
    parts = [part for part in parts if part]
    if not parts:
        return None
    if len(set(parts)) == 1:
        return parts[0]
    return "-".join(parts)


def _read(text: str, source: str | None, lenient: bool) -> _TextReader:
    reader = _TextReader(text, source, lenient)
    reader.read()
    return reader


def _tree(reader: _TextReader, source: str | None) -> TaskTree:
    name = Path(source).stem if source is not None else None
    return TaskTree(tuple(reader.units), name=name, comments=tuple(reader.comments))


def parse_foon_text_string(text: str, *, source: str | None = None) -> TaskTree:
    """Read FOON text (any dialect); raise :class:`FoonFormatError` at the first malformed line.

    Examples
    --------
    >>> tree = parse_foon_text_string("O\\ttomato\\t1\\nS\\twhole\\nM\\tslice\\t<0:01-0:05>\\n"
    ...                               "O\\ttomato\\t1\\nS\\tsliced\\n//\\n")
    >>> print(tree.units[0])
    tomato (whole) --slice--> tomato (sliced)
    >>> parse_foon_text_string("S\\twhole\\n", source="bad.txt")
    Traceback (most recent call last):
    ...
    foonplan.errors.FoonFormatError: bad.txt:1:1, unit 0: state line comes before any object line \
(after the start of the unit); expected an 'O' line first
    """
    return _tree(_read(text, source, lenient=False), source)


def parse_foon_text(path: str | Path) -> TaskTree:
    """Read a FOON text file; see :func:`parse_foon_text_string`."""
    path = Path(path)
    return parse_foon_text_string(path.read_text(encoding="utf-8"), source=str(path))


def parse_foon_text_string_lenient(text: str, *, source: str | None = None) -> LenientRead:
    """Read FOON text, keeping every well-formed unit and one error per broken unit."""
    reader = _read(text, source, lenient=True)
    return LenientRead(_tree(reader, source), tuple(reader.errors))


def parse_foon_text_lenient(path: str | Path) -> LenientRead:
    path = Path(path)
    return parse_foon_text_string_lenient(path.read_text(encoding="utf-8"), source=str(path))


def detect_text_dialect(text: str) -> TextDialect:
    """The dialect most object and motion lines of ``text`` are written in."""
    votes = {dialect: 0 for dialect in TextDialect}
    for line in text.splitlines():
        fields = [f for f in line.rstrip().split("\t") if f.strip()]
        if not fields or fields[0][:1] not in {"O", "M"}:
            continue
        if fields[0][1:].isdigit():
            votes[TextDialect.FOON_API] += 1
        elif fields[0] == "O":
            votes[TextDialect.SUBGRAPH if len(fields) >= 3 else TextDialect.BARE] += 1
    best = max(votes.values())
    if best == 0:
        return TextDialect.SUBGRAPH
    return next(d for d in TextDialect if votes[d] == best)


# -- writing ------------------------------------------------------------------------------------


class _Ids:
    """foon_api numbering: one id per distinct object label, state name and motion, by first use."""

    def __init__(self) -> None:
        self.tables: dict[str, dict[str, int]] = {"O": {}, "S": {}, "M": {}}

    def __call__(self, kind: str, name: str) -> int:
        table = self.tables[kind]
        return table.setdefault(name, len(table))


def _state_text(state: TextState) -> str:
    if state.relative is not None:
        return f"{state.name}\t[{state.relative}]"
    if state.ingredients:
        return f"{state.name}\t{{{','.join(state.ingredients)}}}"
    return state.name


def _time_fields(time: str | None, dialect: TextDialect) -> str:
    if time is None:
        return ""
    if dialect is TextDialect.FOON_API:
        # foon_api has separate start and end fields; split a single 'start-end' or 'start,end'.
        for separator in "-,":
            start, found, end = time.partition(separator)
            if found and start and end and separator not in end and "-" not in end and "," not in end:
                return f"\t{start}\t{end}"
        return f"\t{time}\t{time}"
    return f"\t<{time}>"


def _write(units: Iterable[FunctionalUnit], out: TextIO, dialect: TextDialect, comments: Iterable[str]) -> None:
    ids = _Ids()

    def tag(kind: str, name: str) -> str:
        return f"{kind}{ids(kind, name)}" if dialect is TextDialect.FOON_API else kind

    for comment in comments:
        out.write(f"#{comment}\n")
    out.write("//\n")
    for unit in units:
        for node in unit.inputs:
            _write_object(node, out, dialect, tag)
        out.write(f"{tag('M', unit.motion.label)}\t{unit.motion.label}{_time_fields(unit.motion.time, dialect)}\n")
        for node in unit.outputs:
            _write_object(node, out, dialect, tag)
        out.write("//\n")


def _write_object(node: ObjectNode, out: TextIO, dialect: TextDialect, tag: Callable[[str, str], str]) -> None:
    line = f"{tag('O', node.label)}\t{node.label}"
    if dialect is not TextDialect.BARE:
        line += f"\t{int(node.in_motion)}"
        if node.category is not None:
            line += f"\t{node.category}"
    out.write(line + "\n")
    for state in text_states_from_fields(node):
        out.write(f"{tag('S', state.name)}\t{_state_text(state)}\n")


def _units_of(graph: TaskTree | Foon | Iterable[FunctionalUnit]) -> Iterator[FunctionalUnit]:
    if isinstance(graph, TaskTree):
        return iter(graph.units)
    return iter(graph)


def foon_text_to_string(
    graph: TaskTree | Foon | Iterable[FunctionalUnit], *, dialect: TextDialect | str = TextDialect.SUBGRAPH
) -> str:
    """FOON text for a tree, a graph or any units, in ``dialect``; a tree's comments are written first."""
    out = StringIO()
    comments = graph.comments if isinstance(graph, TaskTree) else ()
    _write(_units_of(graph), out, TextDialect(dialect), comments)
    return out.getvalue()


def write_foon_text(
    graph: TaskTree | Foon | Iterable[FunctionalUnit],
    path: str | Path,
    *,
    dialect: TextDialect | str = TextDialect.SUBGRAPH,
) -> None:
    """Write FOON text to ``path``; see :func:`foon_text_to_string`."""
    comments = graph.comments if isinstance(graph, TaskTree) else ()
    with Path(path).open("w", encoding="utf-8") as out:
        _write(_units_of(graph), out, TextDialect(dialect), comments)
