"""FOON text: the three dialects, round trips, and every malformed input, with its line."""

from __future__ import annotations

import pytest

from examples import BARE_TOAST, EXAMPLES, FOON_API_OMELETTE, SLICED_TOMATO, Example
from foonplan.errors import FoonFormatError
from foonplan.formats import (
    TextDialect,
    detect_text_dialect,
    foon_text_to_string,
    parse_foon_text,
    parse_foon_text_string,
    parse_foon_text_string_lenient,
)
from foonplan.model import TaskTree, TextState
from foonplan.model.objects import text_states_from_fields


def fidelity(tree: TaskTree) -> list[object]:
    """Everything a text file says about a tree, annotations included."""
    return [
        (
            unit.key,
            unit.motion.time,
            [(n.key, n.in_motion, n.category, text_states_from_fields(n)) for n in unit.inputs],
            [(n.key, n.in_motion, n.category, text_states_from_fields(n)) for n in unit.outputs],
        )
        for unit in tree.units
    ] + [tree.comments]


@pytest.mark.parametrize("example", EXAMPLES.values(), ids=EXAMPLES)
def test_examples_read_as_expected(example: Example) -> None:
    tree = example.tree()
    assert len(tree) == example.units
    assert tuple(unit.motion.label for unit in tree.units) == example.motions
    assert tree.final_outputs[-1].label == example.dish


def test_subgraph_dialect_details_are_understood() -> None:
    tree = SLICED_TOMATO.tree()
    placed = tree.units[0].outputs
    assert placed[0].container == "cutting board" and placed[0].in_motion
    assert placed[1].ingredients == ("tomato",) and not placed[1].in_motion
    assert tree.units[1].outputs[0].category == 15
    assert tree.units[0].motion.time == "0:01-0:03"
    assert tree.comments == (" Source:\ttest fixture",)
    assert tree.units[0].source is not None and tree.units[0].source.line == 3


def test_foon_api_dialect_ids_and_two_field_times() -> None:
    tree = FOON_API_OMELETTE.tree()
    assert detect_text_dialect(FOON_API_OMELETTE.text) is TextDialect.FOON_API
    assert tree.units[0].motion.time == "0:10-0:14"
    assert tree.units[0].outputs[0].ingredients == ("egg",)


def test_bare_dialect_has_no_flags() -> None:
    tree = BARE_TOAST.tree()
    assert detect_text_dialect(BARE_TOAST.text) is TextDialect.BARE
    assert not any(node.in_motion for unit in tree.units for node in unit.inputs)


def test_space_instead_of_tab_before_the_argument() -> None:
    tree = parse_foon_text_string("O\tstove\t0\nS\tunder [cooking pan]\nM\tturn on\nO\tstove\t0\nS\ton\n")
    assert tree.units[0].inputs[0].text_states == (TextState("under", relative="cooking pan"),)


def test_time_stamp_spellings() -> None:
    def time_of(field: str) -> str | None:
        return parse_foon_text_string(f"O\ta\t0\nS\tx\nM\tstir\t{field}\nO\ta\t0\nS\ty\n").units[0].motion.time

    assert time_of("<1:07-1:14>") == "1:07-1:14"
    assert time_of("<Assumed>") == time_of("Assumed") == time_of("Assumed\tAssumed") == "Assumed"
    assert time_of("<Assumed") == "Assumed"  # an unclosed bracket seen in the data: time stamps are annotation
    assert time_of("0:24\t0:27") == "0:24-0:27"


def test_flag_written_with_leading_zero() -> None:
    tree = parse_foon_text_string("O\ttray\t00\nM\tlift\nO\ttray\t01\n")
    assert not tree.units[0].inputs[0].in_motion and tree.units[0].outputs[0].in_motion


@pytest.mark.parametrize("example", EXAMPLES.values(), ids=EXAMPLES)
@pytest.mark.parametrize("dialect", list(TextDialect))
def test_round_trip_in_every_dialect(example: Example, dialect: TextDialect) -> None:
    tree = example.tree()
    written = foon_text_to_string(tree, dialect=dialect)
    again = parse_foon_text_string(written)
    assert again == tree
    assert foon_text_to_string(again, dialect=dialect) == written
    if dialect is TextDialect.SUBGRAPH:
        assert fidelity(again) == fidelity(tree)


# -- malformed input: each case names its line (and column where it helps) -----------------------

MALFORMED = {
    "state before any object": ("//\nS\twhole\n", "text.state-before-object", 2, r"state line comes before any object"),
    "state right after the motion": (
        "O\ta\t0\nS\tx\nM\tcut\nS\ty\n",
        "text.state-before-object",
        4,
        r"after the motion line",
    ),
    "two motion lines": ("O\ta\t0\nM\tcut\nO\ta\t0\nM\tdice\nO\ta\t0\n", "text.two-motions", 4, r"second motion"),
    "unknown tag": ("O\ta\t0\nX\tsomething\n", "text.unknown-tag", 2, r"unknown line tag 'X'"),
    "tag with letters after it": ("O\ta\t0\nOx\tb\t0\n", "text.unknown-tag", 2, r"unknown line tag 'Ox'"),
    "unbalanced bracket": ("O\ta\t0\nS\tin\t[bowl\nM\tcut\nO\ta\t0\n", "text.unbalanced", 2, r"unbalanced '\['"),
    "unbalanced brace": ("O\ta\t0\nS\tcontains\t{salt,sugar\n", "text.unbalanced", 2, r"unbalanced '\{'"),
    "brace closed by bracket": ("O\ta\t0\nS\tcontains\t{salt]\n", "text.unbalanced", 2, r"found '\]'"),
    "text after the bracket": ("O\ta\t0\nS\tin\t[bowl] extra\n", "text.unbalanced", 2, r"unexpected text"),
    "empty ingredient": ("O\ta\t0\nS\tcontains\t{salt,,sugar}\n", "text.empty-ingredient", 2, r"empty entry"),
    "truncated unit: no motion": ("O\ta\t0\nS\tx\n", "text.no-motion", 2, r"no 'M' \(motion\) line before the file"),
    "truncated unit: no outputs": ("O\ta\t0\nS\tx\nM\tcut\n", "text.no-outputs", 3, r"truncated unit"),
    "motion before inputs": ("//\nM\tcut\nO\ta\t0\n", "text.no-inputs", 2, r"before any input object"),
    "bad flag": ("O\ta\tyes\n", "text.bad-flag", 1, r"must be 0 or 1"),
    "bad category": ("O\ta\t0\tdish\n", "text.bad-category", 1, r"must be a number"),
    "too many fields": ("O\ta\t0\t1\t2\n", "text.object-fields", 1, r"4 fields"),
    "object without label": ("O\t\t0\n", "text.empty-label", 1, r"no label"),
    "motion without name": ("O\ta\t0\nM\n", "text.empty-motion", 2, r"no motion name"),
}


@pytest.mark.parametrize(("text", "code", "line", "match"), MALFORMED.values(), ids=MALFORMED)
def test_malformed_input_names_the_line(text: str, code: str, line: int, match: str) -> None:
    with pytest.raises(FoonFormatError, match=match) as caught:
        parse_foon_text_string(text, source="broken.txt")
    assert caught.value.code == code
    assert caught.value.line == line
    assert str(caught.value).startswith(f"broken.txt:{line}")


def test_column_points_at_the_problem() -> None:
    with pytest.raises(FoonFormatError) as caught:
        parse_foon_text_string("O\ta\t0\nS\tcontains\t{salt]\n")
    assert caught.value.column == len("S\tcontains\t{salt") + 1


def test_lenient_reading_keeps_every_other_unit() -> None:
    good = SLICED_TOMATO.text
    broken = good + "O\tegg\t1\nS\twhole\nM\tcrack\nM\tcrack again\nO\tegg\t0\n//\n" + good.split("//\n", 1)[1]
    result = parse_foon_text_string_lenient(broken, source="mixed.txt")
    assert len(result.tree) == 2 * SLICED_TOMATO.units
    assert [error.code for error in result.errors] == ["text.two-motions"]
    assert result.errors[0].unit_index == 2
    with pytest.raises(FoonFormatError, match="second motion"):
        parse_foon_text_string(broken)


def test_reading_a_file_names_it(tmp_path: pytest.TempPathFactory) -> None:
    path = tmp_path / "bad.txt"  # type: ignore[operator]
    path.write_text("O\ta\t0\nQ\n")
    with pytest.raises(FoonFormatError, match=r"bad\.txt:2:1"):
        parse_foon_text(path)
