"""Property tests: random models survive the text (every dialect) and JSON round trips."""

from __future__ import annotations

from dataclasses import replace

from hypothesis import given, settings
from hypothesis import strategies as st

from foonplan.formats import (
    TextDialect,
    encode_unit,
    foon_json_to_string,
    foon_text_to_string,
    parse_foon_json_string,
    parse_foon_text_string,
)
from foonplan.model import Foon, ObjectNode, Source, TaskTree
from strategies import object_nodes, trees
from test_text_format import fidelity


@settings(max_examples=300, deadline=None)
@given(trees)
def test_text_round_trip_keeps_everything(tree: TaskTree) -> None:
    written = foon_text_to_string(tree)
    again = parse_foon_text_string(written)
    assert again == tree
    assert fidelity(again) == fidelity(tree)
    assert foon_text_to_string(again) == written


@settings(max_examples=150, deadline=None)
@given(trees, st.sampled_from([TextDialect.FOON_API, TextDialect.BARE]))
def test_other_dialects_round_trip_the_model(tree: TaskTree, dialect: TextDialect) -> None:
    again = parse_foon_text_string(foon_text_to_string(tree, dialect=dialect))
    assert again == tree
    if dialect is TextDialect.FOON_API:
        flags = [(n.in_motion, n.category) for u in tree.units for n in (*u.inputs, *u.outputs)]
        assert flags == [(n.in_motion, n.category) for u in again.units for n in (*u.inputs, *u.outputs)]


@settings(max_examples=300, deadline=None)
@given(trees)
def test_json_round_trip(tree: TaskTree) -> None:
    written = foon_json_to_string(tree)
    again = parse_foon_json_string(written)
    assert again == tree
    assert [encode_unit(u) for u in again.units] == [encode_unit(u) for u in tree.units]
    assert foon_json_to_string(again) == written


@given(object_nodes(), object_nodes())
def test_equal_nodes_hash_equal(a: ObjectNode, b: ObjectNode) -> None:
    if a == b:
        assert hash(a) == hash(b)
    assert (a == b) == (a.key == b.key)


@settings(deadline=None)
@given(st.lists(trees, max_size=4))
def test_merge_is_the_union_of_units_and_of_their_sources(parts: list[TaskTree]) -> None:
    graphs = [
        Foon(replace(unit, source=Source(f"part {i}", j)) for j, unit in enumerate(tree.units))
        for i, tree in enumerate(parts)
    ]
    merged = Foon().merge(*graphs)
    assert set(merged) == set().union(*(set(tree.units) for tree in parts))
    for unit in merged:
        documents = {source.document for source in merged.sources(unit)}
        assert documents == {f"part {i}" for i, tree in enumerate(parts) if unit in tree.units}
        assert merged.support(unit) == len(documents)
        for node in unit.outputs:
            assert unit in merged.producers(node)
