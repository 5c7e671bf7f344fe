"""Progress lines on the examples: content, gold-format round trip, pictures."""

from __future__ import annotations

import json
from pathlib import Path

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.progress import (
    compare_progress_lines,
    draw_progress_lines,
    parse_progress_lines,
    progress_lines,
    progress_lines_to_json,
    progress_lines_to_text,
)

UTENSILS = {"knife", "bowl", "cutting board", "spoon", "bottle"}


def test_lines_of_the_cucumber_salad() -> None:
    lines = {line.ingredient: line for line in progress_lines(CUCUMBER_SALAD.tree(), utensils=UTENSILS)}
    assert list(lines) == ["cucumber", "olive oil"]
    cucumber = lines["cucumber"]
    assert cucumber.motions == ("dice", "pour", "mix")
    assert cucumber.states == ("whole", "diced", "") and cucumber.locations == (None, None, "bowl")
    assert cucumber.steps[-1].inside and cucumber.end_product == "salad"  # mixing the bowl makes the salad
    oil = lines["olive oil"]
    assert [s.label for s in oil.steps] == ["liquid @ bottle", "in bowl"] and oil.end_product == "salad"


def test_the_dish_ends_a_line() -> None:
    lines = progress_lines(SLICED_TOMATO.tree(), utensils=UTENSILS)
    assert progress_lines_to_text(lines) == ("tomato: whole --pick-and-place--> whole @ cutting board --slice--> done")


def test_gold_format_round_trip(tmp_path: Path) -> None:
    lines = progress_lines(CUCUMBER_SALAD.tree(), utensils=UTENSILS)
    path = tmp_path / "lines.json"
    path.write_text(json.dumps(progress_lines_to_json(lines)))
    again = parse_progress_lines(path)
    assert [(line.ingredient, line.states, line.locations, line.motions) for line in again] == [
        (line.ingredient, line.states, line.locations, line.motions) for line in lines
    ]
    comparison = compare_progress_lines(lines, again)
    assert comparison.exact == comparison.ingredients_gold == 2
    assert json.loads(path.read_text())[0]["state"][0] == {"physical_state": "whole", "location": []}


def test_pictures(tmp_path: Path) -> None:
    lines = progress_lines(CUCUMBER_SALAD.tree(), utensils=UTENSILS)
    draw_progress_lines(lines, tmp_path / "lines.png", title="salad")
    draw_progress_lines(lines, tmp_path / "lines.svg")
    assert (tmp_path / "lines.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = (tmp_path / "lines.svg").read_text()
    assert "<svg" in svg and "cucumber" in svg
