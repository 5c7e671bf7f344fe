"""All 111 real recipe subgraphs: they read, round-trip, and their text and JSON versions agree or differ
exactly where the data disagrees with itself."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from foonplan.formats import (
    foon_json_to_string,
    foon_text_to_string,
    parse_foon_json_string,
    parse_foon_json_string_lenient,
    parse_foon_text_string,
    parse_foon_text_string_lenient,
)
from foonplan.kb import compare_subgraph_formats
from foonplan.kb.layout import DataLayout
from test_text_format import fidelity

# Units of the data that no reader should accept: (file, line, code). Looked at one by one:
#   0018 unit 8 has a motion line and then '//' (the annotator forgot the outputs);
#   0032 is missing a '//' between its 'combine' and 'place' units (two motion lines in one unit);
#   0083 unit 32 (cracking an egg) has no motion line at all.
KNOWN_BAD_TEXT_UNITS = {
    ("0018-barbecue-style_country_ribs.txt", 90, "text.no-outputs"),
    ("0032-cheeseburger.txt", 114, "text.two-motions"),
    ("0083-pastel-fried_savory_pastry.txt", 500, "text.no-motion"),
}
# The JSON files were converted from the text files and carry the 0018 unit with empty outputs.
KNOWN_BAD_JSON_UNITS = {("0018-barbecue-style_country_ribs.json", "$[8].output_nodes", "json.no-outputs")}


def _texts(folder: Path, suffix: str) -> list[Path]:
    files = sorted(folder.glob(f"*.{suffix}"))
    assert len(files) == 111, f"expected the 111 FOON recipes in {folder}, found {len(files)}"
    return files


def test_every_text_subgraph_reads_with_only_the_known_bad_units(shared_data: DataLayout) -> None:
    bad = set()
    for path in _texts(shared_data.subgraphs_txt, "txt"):
        result = parse_foon_text_string_lenient(path.read_text(), source=path.name)
        assert len(result.tree) > 0
        bad |= {(error.source, error.line, error.code) for error in result.errors}
    assert bad == KNOWN_BAD_TEXT_UNITS


def test_every_json_subgraph_reads_with_only_the_known_bad_units(shared_data: DataLayout) -> None:
    bad = set()
    for path in _texts(shared_data.subgraphs_json, "json"):
        result = parse_foon_json_string_lenient(path.read_text(), source=path.name)
        assert len(result.tree) > 0
        bad |= {(error.source, error.json_path, error.code) for error in result.errors}
    assert bad == KNOWN_BAD_JSON_UNITS


def test_text_round_trip_of_every_recipe(shared_data: DataLayout) -> None:
    for path in _texts(shared_data.subgraphs_txt, "txt"):
        tree = parse_foon_text_string_lenient(path.read_text(), source=path.name).tree
        written = foon_text_to_string(tree)
        again = parse_foon_text_string(written)  # what we write is always strictly readable
        assert again == tree, path.name
        assert fidelity(again) == fidelity(tree), path.name
        assert foon_text_to_string(again) == written, path.name


def _as_read(unit: dict[str, Any]) -> dict[str, Any]:
    """What reading does to a unit of the JSON data: strip names, drop repeated list entries, and read
    a state with an argument ('under [cooking pan]') as the container it names."""

    def node(data: dict[str, Any]) -> dict[str, Any]:
        states = [s.strip() for s in data["states"]]
        container = data["container"]
        for state in [s for s in states if "[" in s]:
            states.remove(state)
            container = container or state[state.index("[") + 1 : state.index("]")]
        ingredients = [i.strip() for i in data["ingredients"]]
        return {
            "label": data["label"].strip(),
            "states": list(dict.fromkeys(states)),
            "ingredients": list(dict.fromkeys(ingredients)),
            "container": container,
        }

    return {
        "input_nodes": [node(n) for n in unit["input_nodes"]],
        "motion_node": unit["motion_node"].strip(),
        "output_nodes": [node(n) for n in unit["output_nodes"]],
    }


def test_json_round_trip_of_every_recipe(shared_data: DataLayout) -> None:
    normalised = 0
    for path in _texts(shared_data.subgraphs_json, "json"):
        tree = parse_foon_json_string_lenient(path.read_text(), source=path.name).tree
        written = foon_json_to_string(tree)
        again = parse_foon_json_string(written)
        assert again == tree, path.name
        assert foon_json_to_string(again) == written, path.name
        # Against the original file: unit for unit the same, up to what reading normalises.
        original = [unit for unit in json.loads(path.read_text()) if unit["output_nodes"]]
        ours = json.loads(written)
        assert ours == [_as_read(unit) for unit in original], path.name
        normalised += sum(a != b for a, b in zip(original, ours, strict=True))
    assert normalised > 0  # the data does have untrimmed names, repeats and 'under [cooking pan]'


def test_text_and_json_versions_agree_but_where_the_data_disagrees(shared_data: DataLayout) -> None:
    results = {r.recipe: r for r in compare_subgraph_formats(shared_data.root)}
    assert len(results) == 111
    differing = {name for name, r in results.items() if not r.same}
    assert differing == {
        "0018-barbecue-style_country_ribs",  # the unit without outputs, in both files
        "0032-cheeseburger",  # text: missing '//'; JSON: a garbled 'place' unit instead
        "0064-goat_cheese_frittata-mahalo",  # text 'S\toff\t': the JSON conversion lost the state 'off'
        "0083-pastel-fried_savory_pastry",  # text: unit without motion; JSON merged it into the next unit
    }
    frittata = results["0064-goat_cheese_frittata-mahalo"].differences
    assert [d.kind for d in frittata] == ["replace"]
    assert "stove (off)" in str(frittata[0].text_units[0]) and "stove (off)" not in str(frittata[0].json_units[0])
    burger = results["0032-cheeseburger"]
    assert burger.json_units == burger.text_units + 1 and burger.differences[0].kind == "only-json"


@pytest.mark.parametrize("suffix", ["txt", "json"])
def test_both_formats_give_the_same_graph_size(shared_data: DataLayout, suffix: str) -> None:
    from foonplan.kb import load_knowledge_base

    kb = load_knowledge_base(shared_data.root, subgraph_format=suffix, cache=False)  # type: ignore[arg-type]
    assert kb.stats().recipes == 111
    # 2372 distinct units from text; JSON adds the garbled 0032 and 0083 units (see above).
    assert len(kb.foon) == {"txt": 2372, "json": 2373}[suffix]
