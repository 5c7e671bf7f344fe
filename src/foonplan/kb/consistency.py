"""Do the text and JSON versions of each recipe subgraph describe the same units?"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from pathlib import Path

from foonplan.errors import FoonFormatError
from foonplan.formats import parse_foon_json_lenient, parse_foon_text_lenient
from foonplan.kb.layout import DataLayout, resolve_data_dir
from foonplan.model import FunctionalUnit


@dataclass(frozen=True)
class UnitDifference:
    """One stretch where the two versions disagree: units ``text[i1:i2]`` versus ``json[j1:j2]``."""

    kind: str  # "replace", "only-text" or "only-json"
    text_range: tuple[int, int]
    json_range: tuple[int, int]
    text_units: tuple[FunctionalUnit, ...]
    json_units: tuple[FunctionalUnit, ...]


@dataclass(frozen=True)
class RecipeComparison:
    recipe: str
    text_units: int
    json_units: int
    text_errors: tuple[FoonFormatError, ...]
    json_errors: tuple[FoonFormatError, ...]
    differences: tuple[UnitDifference, ...]

    @property
    def same(self) -> bool:
        return not self.differences and not self.text_errors and not self.json_errors


def compare_recipe_formats(text_path: Path, json_path: Path) -> RecipeComparison:
    """Compare one recipe's two files unit by unit (in the model's sense of equal units)."""
    text = parse_foon_text_lenient(text_path)
    data = parse_foon_json_lenient(json_path)
    a, b = text.tree.units, data.tree.units
    matcher = difflib.SequenceMatcher(a=[u.key for u in a], b=[u.key for u in b], autojunk=False)
    kinds = {"replace": "replace", "delete": "only-text", "insert": "only-json"}
    differences = tuple(
        UnitDifference(kinds[op], (i1, i2), (j1, j2), a[i1:i2], b[j1:j2])
        for op, i1, i2, j1, j2 in matcher.get_opcodes()
        if op != "equal"
    )
    return RecipeComparison(text_path.stem, len(a), len(b), text.errors, data.errors, differences)


def compare_subgraph_formats(data_dir: str | Path | None = None) -> list[RecipeComparison]:
    """Compare the text and JSON subgraph of every recipe that has both."""
    layout = DataLayout(resolve_data_dir(data_dir))
    results = []
    for text_path in sorted(layout.subgraphs_txt.glob("*.txt")):
        json_path = layout.subgraphs_json / f"{text_path.stem}.json"
        if json_path.is_file():
            results.append(compare_recipe_formats(text_path, json_path))
    return results
