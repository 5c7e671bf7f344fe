"""The knowledge base: locating data, loading (both formats), the on-disk cache."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import pytest

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.errors import DataNotFoundError
from foonplan.kb import DataLayout, load_knowledge_base, resolve_data_dir
from foonplan.kb.layout import DATA_ENV


def make_data_dir(root: Path) -> Path:
    """A tiny data directory written from the example registry."""
    folder = root / "foon" / "subgraphs" / "txt"
    folder.mkdir(parents=True)
    for example in (SLICED_TOMATO, CUCUMBER_SALAD):
        (folder / f"{example.name}.txt").write_text(example.text)
    (root / "foon" / "motion_cost.json").write_text(json.dumps({"slice": 0.5, "pour": 0.1}))
    (root / "foon" / "utensils.txt").write_text("knife\nbowl\ncutting board\n")
    return root


def test_loads_the_real_knowledge_base(shared_data: DataLayout) -> None:
    kb = load_knowledge_base(shared_data.root, cache=False)
    stats = kb.stats()
    assert (stats.recipes, stats.units, stats.objects, stats.motions) == (111, 2372, 4296, 137)
    assert stats.utensils > 100 and len(kb.motion_costs) == 147
    assert stats.rejected_units == 3 and not kb.missing
    assert len(kb.transitions.physical_state) == 330
    assert kb.kitchen and kb.default_kitchen_items and len(kb.categories) == 30
    assert kb.categories[15].names[0] == "salad"
    goals = kb.dish_goals()
    assert len(goals) == 111 and goals["0001-whipped_cream"].label == "whipped cream"
    # Provenance: a unit shared by several recipes knows all of them.
    shared = max(kb.foon, key=kb.foon.support)
    assert kb.foon.support(shared) > 1


def test_second_load_comes_from_the_cache_and_is_equal(shared_data: DataLayout, tmp_path: Path) -> None:
    cold = load_knowledge_base(shared_data.root, cache_dir=tmp_path)
    warm = load_knowledge_base(shared_data.root, cache_dir=tmp_path)
    assert not cold.loaded_from_cache and warm.loaded_from_cache
    assert warm.foon == cold.foon and warm.stats() == cold.stats()
    assert [str(e) for e in warm.load_errors] == [str(e) for e in cold.load_errors]
    unit = cold.foon.units[100]
    assert warm.foon.sources(unit) == cold.foon.sources(unit)


def test_changed_input_misses_the_cache(tmp_path: Path) -> None:
    data = make_data_dir(tmp_path / "data")
    first = load_knowledge_base(data, cache_dir=tmp_path / "cache")
    assert load_knowledge_base(data, cache_dir=tmp_path / "cache").loaded_from_cache
    (data / "foon" / "motion_cost.json").write_text(json.dumps({"slice": 0.9}))
    changed = load_knowledge_base(data, cache_dir=tmp_path / "cache")
    assert not changed.loaded_from_cache and changed.motion_costs == {"slice": 0.9} != first.motion_costs


def test_unreadable_cache_is_rebuilt_with_a_warning(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    data = make_data_dir(tmp_path / "data")
    load_knowledge_base(data, cache_dir=tmp_path / "cache")
    for cached in (tmp_path / "cache").glob("kb-*.pickle"):
        cached.write_bytes(b"not a pickle")
    with caplog.at_level(logging.WARNING):
        kb = load_knowledge_base(data, cache_dir=tmp_path / "cache")
    assert not kb.loaded_from_cache and len(kb.foon) == 6
    assert "ignoring unreadable knowledge-base cache" in caplog.text


def test_small_data_dir_reports_missing_optional_files(tmp_path: Path) -> None:
    kb = load_knowledge_base(make_data_dir(tmp_path / "data"), cache=False)
    assert kb.stats().recipes == 2 and len(kb.foon) == 6
    assert "foon/kitchen.json" in kb.missing and kb.kitchen == ()
    assert kb.utensils == {"knife", "bowl", "cutting board"}


def test_json_subgraphs_load_too(tmp_path: Path) -> None:
    from foonplan.formats import write_foon_json

    data = tmp_path / "data"
    folder = data / "foon" / "subgraphs" / "json"
    folder.mkdir(parents=True)
    write_foon_json(SLICED_TOMATO.tree(), folder / "tomato.json")
    kb = load_knowledge_base(data, cache=False)
    assert kb.subgraph_format == "json" and set(kb.foon) == set(SLICED_TOMATO.tree().units)


def test_data_location_order(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    explicit = make_data_dir(tmp_path / "explicit")
    from_env = make_data_dir(tmp_path / "env")
    monkeypatch.setenv(DATA_ENV, str(from_env))
    assert resolve_data_dir(explicit) == explicit
    assert resolve_data_dir() == from_env
    monkeypatch.delenv(DATA_ENV)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg"))
    user = make_data_dir(tmp_path / "xdg" / "foonplan" / "data")
    assert resolve_data_dir() == user


@pytest.mark.parametrize(("setup", "expected"), [("missing", "does not exist"), ("empty", "has no FOON subgraphs")])
def test_missing_data_says_how_to_get_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, setup: str, expected: str
) -> None:
    target = tmp_path / "nowhere"
    if setup == "empty":
        target.mkdir()
    monkeypatch.setenv(DATA_ENV, str(target))
    with pytest.raises(DataNotFoundError, match=expected) as caught:
        load_knowledge_base()
    assert "foonplan data fetch" in str(caught.value) and DATA_ENV in str(caught.value)
