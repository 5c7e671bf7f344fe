"""The JSON unit format: a list of ``{"input_nodes": [...], "motion_node": "...", "output_nodes": [...]}``.

Objects are ``{"label": str, "states": [str], "ingredients": [str], "container": str | null}``. This is
the format of the FOON subgraph JSON files and the one LLMs are asked to produce, so the reader also
takes the Python-literal spelling LLMs often write instead (single quotes, ``None``, ``True``).

``states``, ``ingredients`` and ``container`` may be left out (empty, empty, null). Any other key is an
error: an LLM that writes ``"liquid": "water"`` has said something the format cannot hold, and dropping
it silently would hide that.
"""

from __future__ import annotations

import ast
import json
from collections.abc import Iterable
from dataclasses import dataclass
from io import StringIO
from pathlib import Path
from typing import Any, TextIO

from foonplan.errors import FoonFormatError, FoonModelError
from foonplan.formats.common import LenientRead, document_name
from foonplan.formats.state_syntax import StateSyntaxError, parse_state, split_state
from foonplan.model import Foon, FunctionalUnit, Motion, ObjectNode, Source, TaskTree, TextState

UNIT_KEYS = ("input_nodes", "motion_node", "output_nodes")
OBJECT_KEYS = ("label", "states", "ingredients", "container")


def _line_of(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, column


class _Elements:
    """The top-level array of a document as (line, value) pairs, plus the error that stopped reading."""

    def __init__(self) -> None:
        self.items: list[tuple[int | None, Any]] = []
        self.error: FoonFormatError | None = None

    def fail(self, message: str, source: str | None, line: int | None, column: int | None) -> _Elements:
        self.error = FoonFormatError(
            message,
            code="json.syntax",
            source=source,
            line=line,
            column=column,
            json_path=f"$[{len(self.items)}]",
        )
        return self


def _skip_blanks(text: str, position: int) -> int:
    while position < len(text) and text[position] in " \t\r\n":
        position += 1
    return position


def _scan_json_array(text: str, source: str | None) -> _Elements:
    """Decode a JSON array element by element, to know each element's line.

    An element that fails to decode ends the scan with an error; the elements before it are kept, so a
    truncated document keeps its complete units.
    """
    decoder = json.JSONDecoder()
    result = _Elements()

    def fail(message: str, at: int) -> _Elements:
        return result.fail(message, source, *_line_of(text, at))

    position = _skip_blanks(text, _skip_blanks(text, 0) + 1)  # just after '['
    if text.startswith("]", position):
        position += 1
    else:
        while True:
            position = _skip_blanks(text, position)
            if position >= len(text):
                return fail("the array is not closed (truncated?)", position)
            try:
                value, end = decoder.raw_decode(text, position)
            except json.JSONDecodeError as error:
                return fail(f"invalid JSON: {error.msg}", error.pos)
            result.items.append((_line_of(text, position)[0], value))
            position = _skip_blanks(text, end)
            if position >= len(text):
                return fail("the array is not closed (truncated?)", position)
            if text[position] == "]":
                position += 1
                break
            if text[position] != ",":
                return fail("expected ',' or ']' after an array element", position)
            position += 1
    rest = _skip_blanks(text, position)
    if rest < len(text):
        return fail(f"unexpected text after the array: {text[rest : rest + 30]!r}", rest)
    return result


def _scan_python_literal(text: str, source: str | None) -> _Elements:
    """Read the Python-literal spelling of a list (single quotes, None), element by element."""
    result = _Elements()
    try:
        body = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as error:
        return result.fail(f"not a Python literal either: {error.msg}", source, error.lineno, error.offset)
    elements = body.elts if isinstance(body, ast.List) else [body]
    for element in elements:
        try:
            result.items.append((element.lineno, ast.literal_eval(element)))
        except ValueError as error:
            return result.fail(f"not a literal value: {error}", source, element.lineno, element.col_offset + 1)
    return result


def _elements(text: str, source: str | None) -> tuple[_Elements, bool]:
    """The top-level elements of a document and whether it was a list."""
    if text.lstrip().startswith("["):
        scanned = _scan_json_array(text, source)
        if scanned.error is None:
            return scanned, True
        literal = _scan_python_literal(text, source)
        # Whichever reading got further is the one the author meant.
        return (literal if literal.error is None or len(literal.items) > len(scanned.items) else scanned), True
    single = _Elements()
    try:
        single.items.append((1, json.loads(text)))
    except json.JSONDecodeError as error:
        single.error = FoonFormatError(
            f"invalid JSON: {error.msg}", code="json.syntax", source=source, line=error.lineno, column=error.colno
        )
    return single, False


@dataclass(frozen=True)
class _Where:
    """The document, line and unit an object or unit being decoded belongs to."""

    source: str | None = None
    line: int | None = None
    unit: int | None = None

    def error(self, message: str, code: str, path: str) -> FoonFormatError:
        return FoonFormatError(
            message, code=code, source=self.source, line=self.line, json_path=path, unit_index=self.unit
        )


def _describe(value: Any) -> str:
    return f"{type(value).__name__} {json.dumps(value, default=str)[:60]}"


def _string_field(value: Any, path: str, what: str, where: _Where) -> str:
    if not isinstance(value, str):
        raise where.error(f"{what} must be a string, got {_describe(value)}", "json.type", path)
    text = value.strip()
    if not text:
        raise where.error(f"{what} is empty", "json.empty", path)
    return text


def _string_list(value: Any, path: str, what: str, where: _Where) -> tuple[str, ...]:
    if value is None:
        return ()
    if not isinstance(value, list):
        raise where.error(f"{what} must be a list of strings, got {_describe(value)}", "json.type", path)
    return tuple(_string_field(item, f"{path}[{i}]", f"entry of {what}", where) for i, item in enumerate(value))


def _model_code(error: FoonModelError) -> str:
    return "json." + error.code.removeprefix("model.")


def _decode_object(data: Any, path: str, where: _Where) -> ObjectNode:
    if not isinstance(data, dict):
        raise where.error(f"an object must be a JSON object, got {_describe(data)}", "json.type", path)
    unknown = [key for key in data if key not in OBJECT_KEYS]
    if unknown:
        raise where.error(
            f"unexpected key(s) {', '.join(map(repr, unknown))} in object; expected only " + ", ".join(OBJECT_KEYS),
            "json.unknown-key",
            path,
        )
    if "label" not in data:
        raise where.error("object has no 'label'", "json.missing-label", path)
    label = _string_field(data["label"], f"{path}.label", "label", where)
    states = _string_list(data.get("states"), f"{path}.states", "states", where)
    ingredients = _string_list(data.get("ingredients"), f"{path}.ingredients", "ingredients", where)
    container_value = data.get("container")
    container: str | None = None
    if container_value is not None and not (isinstance(container_value, str) and not container_value.strip()):
        container = _string_field(container_value, f"{path}.container", "container", where)
    try:
        if any(split_state(state)[1] for state in states):
            return _object_with_state_arguments(label, states, ingredients, container, path, where)
        return ObjectNode(label, states=states, ingredients=ingredients, container=container)
    except FoonModelError as error:
        raise where.error(error.message, _model_code(error), path) from error


def decode_object(data: Any, *, json_path: str = "$", source: str | None = None) -> ObjectNode:
    """Build one object node from decoded JSON, raising :class:`FoonFormatError` naming ``json_path``."""
    return _decode_object(data, json_path, _Where(source))


def _object_with_state_arguments(
    label: str,
    states: tuple[str, ...],
    ingredients: tuple[str, ...],
    container: str | None,
    path: str,
    where: _Where,
) -> ObjectNode:
    """An object whose JSON states carry text-format arguments (``"under [cooking pan]"``).

    The arguments are understood as in the text format; the explicit ``container`` comes last, so it
    stays the object's container.
    """
    lines: list[TextState] = []
    for i, state in enumerate(states):
        try:
            lines.append(parse_state(*split_state(state)))
        except StateSyntaxError as error:
            raise where.error(error.message, "json." + error.code, f"{path}.states[{i}]") from error
    if ingredients:
        lines.append(TextState("contains", ingredients=ingredients))
    if container is not None:
        lines.append(TextState("in", relative=container))
    return ObjectNode.from_text_states(label, tuple(lines))


def decode_unit(data: Any, *, index: int, source: str | None = None, line: int | None = None) -> FunctionalUnit:
    """Build one functional unit from decoded JSON (a dict), raising :class:`FoonFormatError`.

    This is the single door through which units from JSON files and from LLM answers enter the model.
    """
    path = f"$[{index}]"
    where = _Where(source, line, index)
    if not isinstance(data, dict):
        raise where.error(f"a unit must be a JSON object, got {_describe(data)}", "json.type", path)
    unknown = [key for key in data if key not in UNIT_KEYS]
    if unknown:
        raise where.error(
            f"unexpected key(s) {', '.join(map(repr, unknown))} in unit; expected {', '.join(UNIT_KEYS)}",
            "json.unknown-key",
            path,
        )
    for key, code in (("input_nodes", "no-inputs"), ("output_nodes", "no-outputs")):
        if not data.get(key):
            raise where.error(
                f"unit has no {key.removesuffix('_nodes')} objects ('{key}' missing or empty)",
                f"json.{code}",
                f"{path}.{key}",
            )
        if not isinstance(data[key], list):
            raise where.error(f"'{key}' must be a list, got {_describe(data[key])}", "json.type", f"{path}.{key}")
    if data.get("motion_node") in (None, ""):
        raise where.error(
            "unit has no motion ('motion_node' missing or empty)", "json.no-motion", f"{path}.motion_node"
        )
    motion = _string_field(data["motion_node"], f"{path}.motion_node", "motion_node", where)
    inputs = tuple(_decode_object(obj, f"{path}.input_nodes[{i}]", where) for i, obj in enumerate(data["input_nodes"]))
    outputs = tuple(
        _decode_object(obj, f"{path}.output_nodes[{i}]", where) for i, obj in enumerate(data["output_nodes"])
    )
    try:
        return FunctionalUnit(inputs, Motion(motion), outputs, source=Source(document_name(source), index, line))
    except FoonModelError as error:
        raise where.error(error.message, _model_code(error), path) from error


def _read(text: str, source: str | None, lenient: bool) -> tuple[list[FunctionalUnit], list[FoonFormatError]]:
    elements, is_list = _elements(text, source)
    units: list[FunctionalUnit] = []
    errors: list[FoonFormatError] = []
    if not is_list and elements.error is None:
        error = FoonFormatError(
            "expected a JSON list of functional units, got "
            + (type(elements.items[0][1]).__name__ if elements.items else "nothing"),
            code="json.not-a-list",
            source=source,
            line=1,
            json_path="$",
        )
        if not lenient:
            raise error
        return units, [error]
    for index, (line, data) in enumerate(elements.items):
        try:
            units.append(decode_unit(data, index=index, source=source, line=line))
        except FoonFormatError as error:
            if not lenient:
                raise
            errors.append(error)
    if elements.error is not None:
        if not lenient:
            raise elements.error
        errors.append(elements.error)
    return units, errors


def _tree(units: list[FunctionalUnit], source: str | None) -> TaskTree:
    return TaskTree(tuple(units), name=Path(source).stem if source is not None else None)


def parse_foon_json_string(text: str, *, source: str | None = None) -> TaskTree:
    """Read the JSON unit format (or its Python-literal spelling); raise at the first bad unit.

    Examples
    --------
    >>> tree = parse_foon_json_string("[{'input_nodes': [{'label': 'egg', 'states': ['whole'], "
    ...     "'ingredients': [], 'container': None}], 'motion_node': 'crack', "
    ...     "'output_nodes': [{'label': 'egg', 'states': ['cracked']}]}]")
    >>> print(tree.units[0])
    egg (whole) --crack--> egg (cracked)
    >>> parse_foon_json_string('[{"input_nodes": [], "motion_node": "crack", "output_nodes": []}]')
    Traceback (most recent call last):
    ...
    foonplan.errors.FoonFormatError: <string>:1, $[0].input_nodes, unit 0: unit has no input objects \
('input_nodes' missing or empty)
    """
    units, _ = _read(text, source, lenient=False)
    return _tree(units, source)


def parse_foon_json(path: str | Path) -> TaskTree:
    path = Path(path)
    return parse_foon_json_string(path.read_text(encoding="utf-8"), source=str(path))


def parse_foon_json_string_lenient(text: str, *, source: str | None = None) -> LenientRead:
    """Read JSON units, keeping every good unit and one error per bad unit (and for a truncated tail)."""
    units, errors = _read(text, source, lenient=True)
    return LenientRead(_tree(units, source), tuple(errors))


def parse_foon_json_lenient(path: str | Path) -> LenientRead:
    path = Path(path)
    return parse_foon_json_string_lenient(path.read_text(encoding="utf-8"), source=str(path))


def encode_object(node: ObjectNode) -> dict[str, Any]:
    return {
        "label": node.label,
        "states": list(node.states),
        "ingredients": list(node.ingredients),
        "container": node.container,
    }


def encode_unit(unit: FunctionalUnit) -> dict[str, Any]:
    return {
        "input_nodes": [encode_object(node) for node in unit.inputs],
        "motion_node": unit.motion.label,
        "output_nodes": [encode_object(node) for node in unit.outputs],
    }


def _units_of(graph: TaskTree | Foon | Iterable[FunctionalUnit]) -> Iterable[FunctionalUnit]:
    return graph.units if isinstance(graph, TaskTree) else graph


def _write(units: Iterable[FunctionalUnit], out: TextIO, indent: int | None) -> None:
    json.dump([encode_unit(unit) for unit in units], out, indent=indent, ensure_ascii=False)
    out.write("\n")


def foon_json_to_string(graph: TaskTree | Foon | Iterable[FunctionalUnit], *, indent: int | None = 4) -> str:
    """The JSON unit format for a tree, a graph or any units (4-space indent, like the FOON data)."""
    out = StringIO()
    _write(_units_of(graph), out, indent)
    return out.getvalue()


def write_foon_json(
    graph: TaskTree | Foon | Iterable[FunctionalUnit], path: str | Path, *, indent: int | None = 4
) -> None:
    with Path(path).open("w", encoding="utf-8") as out:
        _write(_units_of(graph), out, indent)
