"""Name normalisation."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from foonplan.errors import FoonFormatError
from foonplan.names import AliasTable, NameNormaliser, Vocabulary, load_alias_file, parse_alias_string

NAMES = NameNormaliser()


@pytest.mark.parametrize(
    ("label", "normal"),
    [
        ("Strawberries", "strawberry"),
        ("  cherry_tomatoes ", "cherry tomato"),
        ("Green   Beans", "green bean"),
        ("knives", "knife"),
        ("leaves", "leaf"),
        ("potatoes", "potato"),
        ("glasses", "glass"),
        ("radishes", "radish"),
        ("olive oil", "olive oil"),
        ("pick-and-place", "pick-and-place"),
    ],
)
def test_normal_forms(label: str, normal: str) -> None:
    assert NAMES.normalise(label) == normal


@pytest.mark.parametrize(
    "word", ["asparagus", "hummus", "molasses", "couscous", "citrus", "octopus", "swiss chard", "tongs", "glass"]
)
def test_singular_words_are_not_damaged(word: str) -> None:
    assert NAMES.normalise(word) == word


def test_space_insensitive_matching() -> None:
    assert NAMES.same("cuttingboard", "cutting board")
    assert NAMES.same("Cutting_Boards", "cutting board")
    assert NAMES.same("rolledoats", "rolled oats")
    assert not NAMES.same("cutting board", "board")


def test_aliases_from_a_file(tmp_path: pytest.TempPathFactory) -> None:
    tsv = tmp_path / "aliases.tsv"  # type: ignore[operator]
    tsv.write_text("# ours\nscallion\tgreen onion\nconfectioners sugar\tpowdered sugar\n")
    names = NameNormaliser(load_alias_file(tsv))
    assert names.normalise("Scallions") == "green onion"  # alias found after the singular form
    assert names.normalise("confectioners_sugar") == "powdered sugar"
    js = tmp_path / "aliases.json"  # type: ignore[operator]
    js.write_text('{"aubergine": "eggplant"}')
    assert NAMES.with_aliases(load_alias_file(js)).normalise("Aubergines") == "eggplant"


def test_alias_file_errors_name_the_line() -> None:
    with pytest.raises(FoonFormatError, match=r"aliases\.tsv:2: expected 'alias<TAB>name'"):
        parse_alias_string("a\tb\nonly-one-field\n", source="aliases.tsv")
    with pytest.raises(FoonFormatError, match="must be an object"):
        parse_alias_string('["a", "b"]', json_format=True)


def test_vocabulary_finds_known_spellings() -> None:
    vocabulary = Vocabulary(["cutting board", "cutting board", "cuttingboard", "olive oil", "rolled oats"])
    assert vocabulary.canonical("cuttingboard") == "cutting board"
    assert vocabulary.canonical("Olive_Oil") == "olive oil"
    assert vocabulary.canonical("rolledoats") == "rolled oats"
    assert "saffron" not in vocabulary and len(vocabulary) == 3


def test_alias_table_merge_prefers_the_newer_table() -> None:
    merged = AliasTable.from_pairs([("a", "x")]).merged(AliasTable.from_pairs([("a", "y")]))
    assert merged.lookup("A") == "y"


@given(st.text(st.characters(whitelist_categories=("Ll", "Lu", "Zs")), max_size=20))
def test_normalising_is_idempotent(label: str) -> None:
    once = NAMES.normalise(label)
    assert NAMES.normalise(once) == once
