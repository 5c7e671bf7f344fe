"""Label normalisation: case, spacing, singular forms, space-insensitive keys and alias tables."""

from __future__ import annotations

import json
import re
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import inflect

from foonplan.errors import FoonFormatError

_SPACES = re.compile(r"\s+")
_KEY_DROPS = re.compile(r"[\s\-]+")


def _packaged_singular_nouns() -> frozenset[str]:
    text = resources.files("foonplan.names").joinpath("singular_nouns.txt").read_text(encoding="utf-8")
    return frozenset(line.strip().lower() for line in text.splitlines() if line.strip() and not line.startswith("#"))


def clean_label(label: str) -> str:
    """Lower case, underscores as spaces, one space between words, none around.

    Examples
    --------
    >>> clean_label("  Olive_Oil ")
    'olive oil'
    """
    return _SPACES.sub(" ", label.replace("_", " ")).strip().lower()


def state_key(state: str) -> str:
    """How states compare everywhere: cleaned like labels, but never made singular.

    Examples
    --------
    >>> state_key(" Sliced_Thin ") == state_key("sliced thin")
    True
    """
    return clean_label(state)


def space_insensitive_key(label: str) -> str:
    """A comparison key that ignores spaces and hyphens: ``cuttingboard`` = ``cutting board``.

    Examples
    --------
    >>> space_insensitive_key("Cutting Board") == space_insensitive_key("cuttingboard")
    True
    """
    return _KEY_DROPS.sub("", clean_label(label))


@dataclass(frozen=True)
class AliasTable:
    """Aliases (``scallion`` → ``green onion``), looked up by space-insensitive key of the alias.

    Examples
    --------
    >>> table = AliasTable.from_pairs([("Cutting-Board", "cutting board"), ("sugarcube", "sugar cube")])
    >>> table.lookup("cuttingboard")
    'cutting board'
    >>> table.lookup("salt") is None
    True
    """

    entries: Mapping[str, str] = field(default_factory=dict)

    @classmethod
    def from_pairs(cls, pairs: Iterable[tuple[str, str]]) -> AliasTable:
        return cls({space_insensitive_key(alias): clean_label(target) for alias, target in pairs})

    def lookup(self, label: str) -> str | None:
        return self.entries.get(space_insensitive_key(label))

    def merged(self, other: AliasTable) -> AliasTable:
        """This table extended by ``other``; ``other`` wins on conflicts."""
        return AliasTable({**self.entries, **other.entries})

    def __len__(self) -> int:
        return len(self.entries)


def parse_alias_string(text: str, *, source: str = "<string>", json_format: bool | None = None) -> AliasTable:
    """Read an alias table: a JSON object ``{"alias": "name"}`` or lines ``alias<TAB>name`` (``#`` comments).

    Examples
    --------
    >>> parse_alias_string("# mine\\nscallion\\tgreen onion\\n").lookup("scallion")
    'green onion'
    """
    if json_format is None:
        json_format = text.lstrip().startswith("{")
    if json_format:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise FoonFormatError(
                f"alias file is not valid JSON: {error.msg}",
                code="alias.json",
                source=source,
                line=error.lineno,
                column=error.colno,
            ) from error
        if not isinstance(data, dict) or not all(
            isinstance(k, str) and isinstance(v, str) and k.strip() and v.strip() for k, v in data.items()
        ):
            raise FoonFormatError(
                "alias JSON must be an object mapping non-empty names to non-empty names",
                code="alias.shape",
                source=source,
                json_path="$",
            )
        return AliasTable.from_pairs(data.items())
    pairs: list[tuple[str, str]] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = [part.strip() for part in raw.split("\t") if part.strip()]
        if len(parts) != 2:
            raise FoonFormatError(
                f"expected 'alias<TAB>name', got {raw!r}", code="alias.line", source=source, line=number
            )
        pairs.append((parts[0], parts[1]))
    return AliasTable.from_pairs(pairs)


def load_alias_file(path: str | Path) -> AliasTable:
    """Read an alias table from a ``.json`` or tab-separated file."""
    path = Path(path)
    return parse_alias_string(
        path.read_text(encoding="utf-8"), source=str(path), json_format=path.suffix.lower() == ".json"
    )


class NameNormaliser:
    """Turns labels into the form used for comparison.

    Steps: :func:`clean_label`; the alias table; then the singular form of the last word with
    ``inflect``. Words that end in ``-s`` but are singular already are protected two ways: a word that
    inflect itself pluralises with ``-es`` (``asparagus`` → ``asparaguses``, ``hummus``, ``couscous``)
    is taken as singular, and the words in ``keep_as_is`` (by default the packaged
    ``singular_nouns.txt``: ``molasses``, ``tongs``, …) are never changed.

    Examples
    --------
    >>> names = NameNormaliser()
    >>> [names.normalise(w) for w in ["Strawberries", "cherry_tomatoes", "asparagus", "molasses"]]
    ['strawberry', 'cherry tomato', 'asparagus', 'molasses']
    >>> names.same("cuttingboard", "Cutting Boards")
    True
    """

    def __init__(
        self,
        aliases: AliasTable | None = None,
        *,
        keep_as_is: Iterable[str] | None = None,
        singularise: bool = True,
    ) -> None:
        self.aliases = aliases if aliases is not None else AliasTable()
        packaged = _packaged_singular_nouns()
        self.keep_as_is = frozenset(w.lower() for w in keep_as_is) | packaged if keep_as_is else packaged
        self.singularise = singularise
        self._inflect = inflect.engine()
        self._cache: dict[str, str] = {}
        self._key_cache: dict[str, str] = {}

    def with_aliases(self, aliases: AliasTable) -> NameNormaliser:
        """A normaliser with ``aliases`` added to (and overriding) this one's."""
        return NameNormaliser(self.aliases.merged(aliases), keep_as_is=self.keep_as_is, singularise=self.singularise)

    def normalise(self, label: str) -> str:
        """The normal form of ``label`` (idempotent: normalising twice changes nothing)."""
        cached = self._cache.get(label)
        if cached is not None:
            return cached
        result = clean_label(label)
        aliased = self.aliases.lookup(result)
        if aliased is not None:
            result = aliased
        elif self.singularise and result:
            result = self._singular_phrase(result)
            aliased = self.aliases.lookup(result)
            if aliased is not None:
                result = aliased
        self._cache[label] = result
        return result

    def key(self, label: str) -> str:
        """Space- and hyphen-insensitive key of the normal form: equal keys mean the same name."""
        found = self._key_cache.get(label)
        if found is None:
            found = self._key_cache[label] = space_insensitive_key(self.normalise(label))
        return found

    def keys(self, label: str) -> frozenset[str]:
        """Every key ``label`` is known by: of its normal form, and of its spelling before the singular.

        The second one catches glued plurals that the singular form cannot see into
        (``rolledoats`` = ``rolled oats``, since ``oats`` stays as it is).
        """
        return frozenset({self.key(label), space_insensitive_key(label)})

    def same(self, first: str, second: str) -> bool:
        return not self.keys(first).isdisjoint(self.keys(second))

    def singular(self, word: str) -> str:
        """The singular of one word, or the word itself when it is singular already."""
        lowered = word.lower()
        if not lowered.endswith("s") or lowered in self.keep_as_is:
            return word
        candidate = self._inflect.singular_noun(lowered)
        if not candidate or candidate == lowered:
            return word
        # inflect pluralises a word it sees as singular with -es (bus → buses) but, fed a plural, just
        # appends -s (tomatoes → tomatoess); the first case means the word was singular all along.
        if self._inflect.plural_noun(lowered) == lowered + "es":
            return word
        return str(candidate)

    def _singular_phrase(self, phrase: str) -> str:
        head, _, last = phrase.rpartition(" ")
        # Repeat until nothing changes, so that normalising is idempotent whatever inflect does.
        singular = self.singular(last)
        while singular != last:
            last, singular = singular, self.singular(singular)
        return f"{head} {singular}" if head else singular


class Vocabulary:
    """Known labels, found again from any spelling that normalises to the same key.

    The canonical spelling of a key is the most frequent one among the labels it was built from (first
    seen wins ties), so ``Vocabulary(["cutting board", "cutting board", "cuttingboard"])`` answers
    ``cutting board`` for ``cuttingboard``.

    Examples
    --------
    >>> vocabulary = Vocabulary(["olive oil", "cutting board", "strawberry"])
    >>> vocabulary.canonical("oliveoil"), vocabulary.canonical("strawberries"), vocabulary.canonical("kiwi")
    ('olive oil', 'strawberry', None)
    """

    def __init__(self, labels: Iterable[str], normaliser: NameNormaliser | None = None) -> None:
        self.normaliser = normaliser if normaliser is not None else NameNormaliser()
        counts: dict[str, Counter[str]] = {}
        for label in labels:
            counts.setdefault(self.normaliser.key(label), Counter())[label] += 1
        self._canonical = {key: counter.most_common(1)[0][0] for key, counter in counts.items()}
        # Second index, by spelling before the singular form, for glued plurals (see NameNormaliser.keys).
        self._by_spelling: dict[str, str] = {}
        for canonical in self._canonical.values():
            self._by_spelling.setdefault(space_insensitive_key(canonical), canonical)

    def canonical(self, label: str) -> str | None:
        """The known label with the same key as ``label``, or None."""
        found = self._canonical.get(self.normaliser.key(label))
        return found if found is not None else self._by_spelling.get(space_insensitive_key(label))

    def __contains__(self, label: object) -> bool:
        return isinstance(label, str) and self.canonical(label) is not None

    def __len__(self) -> int:
        return len(self._canonical)

    def labels(self) -> list[str]:
        return sorted(self._canonical.values())
