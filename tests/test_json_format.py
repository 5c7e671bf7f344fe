"""The JSON unit format, its Python-literal spelling, and its malformed inputs (named by JSON path)."""

from __future__ import annotations

import json

import pytest

from examples import EXAMPLES, Example
from foonplan.errors import FoonFormatError
from foonplan.formats import (
    foon_json_to_string,
    parse_foon_json_string,
    parse_foon_json_string_lenient,
)

UNIT = {
    "input_nodes": [
        {"label": "banana", "states": ["whole"], "ingredients": [], "container": None},
        {"label": "knife", "states": [], "ingredients": [], "container": None},
    ],
    "motion_node": "peel",
    "output_nodes": [{"label": "banana", "states": ["peeled"], "ingredients": [], "container": None}],
}


def document(*units: object) -> str:
    return json.dumps(list(units), indent=4)


def test_reads_the_unit_format() -> None:
    tree = parse_foon_json_string(document(UNIT))
    assert str(tree.units[0]) == "banana (whole); knife --peel--> banana (peeled)"


def test_reads_python_literals() -> None:
    text = repr([UNIT])  # single quotes, None
    assert "None" in text and "'" in text
    assert parse_foon_json_string(text) == parse_foon_json_string(document(UNIT))


def test_optional_object_keys_default() -> None:
    unit = {
        "input_nodes": [{"label": "egg"}],
        "motion_node": "crack",
        "output_nodes": [{"label": "egg", "states": ["cracked"]}],
    }
    node = parse_foon_json_string(document(unit)).units[0].inputs[0]
    assert (node.states, node.ingredients, node.container) == ((), (), None)


def test_state_strings_with_arguments_are_understood() -> None:
    unit = {
        "input_nodes": [{"label": "stove", "states": ["off", "under [cooking pan]"], "container": None}],
        "motion_node": "turn on",
        "output_nodes": [{"label": "stove", "states": ["on"]}],
    }
    node = parse_foon_json_string(document(unit)).units[0].inputs[0]
    assert node.states == ("off",) and node.container == "cooking pan"


@pytest.mark.parametrize("example", EXAMPLES.values(), ids=EXAMPLES)
def test_json_round_trip(example: Example) -> None:
    tree = example.tree()
    written = foon_json_to_string(tree)
    again = parse_foon_json_string(written)
    assert again == tree
    assert foon_json_to_string(again) == written


def _with(path: list[object], value: object) -> dict[str, object]:
    unit = json.loads(json.dumps(UNIT))
    target = unit
    for key in path[:-1]:
        target = target[key]
    if value is KeyError:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return unit


MALFORMED = {
    "no inputs": (_with(["input_nodes"], []), "json.no-inputs", r"\$\[1\]\.input_nodes"),
    "no outputs key": (_with(["output_nodes"], KeyError), "json.no-outputs", r"\$\[1\]\.output_nodes"),
    "no motion": (_with(["motion_node"], None), "json.no-motion", r"\$\[1\]\.motion_node"),
    "motion not a string": (_with(["motion_node"], ["peel"]), "json.type", r"motion_node must be a string"),
    "object without label": (_with(["input_nodes", 0, "label"], KeyError), "json.missing-label", r"input_nodes\[0\]"),
    "empty label": (_with(["input_nodes", 1, "label"], " "), "json.empty", r"input_nodes\[1\]\.label"),
    "states not a list": (_with(["output_nodes", 0, "states"], "peeled"), "json.type", r"output_nodes\[0\]\.states"),
    "unknown object key": (_with(["input_nodes", 0, "liquid"], "water"), "json.unknown-key", r"'liquid'"),
    "unknown unit key": (_with(["actions"], ["peel"]), "json.unknown-key", r"'actions'"),
    "bad state syntax": (_with(["input_nodes", 0, "states"], ["in [bowl"]), "json.unbalanced", r"states\[0\]"),
    "unit not an object": ("peel the banana", "json.type", r"a unit must be a JSON object"),
}


@pytest.mark.parametrize(("unit", "code", "match"), MALFORMED.values(), ids=MALFORMED)
def test_malformed_units_name_their_json_path(unit: object, code: str, match: str) -> None:
    text = document(UNIT, unit)
    with pytest.raises(FoonFormatError, match=match) as caught:
        parse_foon_json_string(text, source="tree.json")
    assert caught.value.code == code
    assert caught.value.unit_index == 1
    assert caught.value.json_path is not None and caught.value.json_path.startswith("$[1]")
    assert caught.value.line == text.splitlines().index("    },") + 2  # the line the second unit starts on
    lenient = parse_foon_json_string_lenient(text, source="tree.json")
    assert len(lenient.tree) == 1 and [e.code for e in lenient.errors] == [code]


def test_syntax_error_gives_line_and_column() -> None:
    text = '[\n  {"input_nodes": [}\n]'
    with pytest.raises(FoonFormatError, match=r"<string>:2:") as caught:
        parse_foon_json_string(text)
    assert caught.value.code == "json.syntax" and caught.value.line == 2


def test_not_a_list() -> None:
    with pytest.raises(FoonFormatError, match="expected a JSON list of functional units, got dict"):
        parse_foon_json_string(json.dumps(UNIT))


def test_truncated_document_keeps_its_complete_units() -> None:
    text = document(UNIT, UNIT, UNIT)
    cut = text[: text.rindex('"motion_node"')]
    result = parse_foon_json_string_lenient(cut, source="cut.json")
    assert len(result.tree) == 2
    assert result.errors[0].code == "json.syntax" and result.errors[0].json_path == "$[2]"
    with pytest.raises(FoonFormatError, match=r"cut\.json:\d+:\d+, \$\[2\]"):
        parse_foon_json_string(cut, source="cut.json")
