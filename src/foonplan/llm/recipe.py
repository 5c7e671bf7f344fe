"""The recipe stage: a dish spec → numbered instructions that respect it (asking again when not)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from string import Template
from typing import Any

from foonplan.errors import LLMError
from foonplan.llm.client import Completion, LLMClient, Message, SamplingParameters, Usage
from foonplan.llm.prompts import load_prompt, load_prompt_json
from foonplan.names import NameNormaliser

_STEP = re.compile(
    r"""^\s*(?:
        (?:step\s*)?(?P<number>\d{1,3})\s*(?:[.):\-–]|\s)\s*   # 1.  1)  1:  Step 1:  1 -
      | [-*•‣◦]\s+                                          # bullets
    )(?P<text>\S.*)$""",
    re.IGNORECASE | re.VERBOSE,
)


@dataclass(frozen=True)
class DishSpec:
    """What the user asked for: a dish, ingredients to include and to exclude, diets."""

    dish: str
    include: tuple[str, ...] = ()
    exclude: tuple[str, ...] = ()
    diets: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.dish.strip():
            raise LLMError("a dish spec needs a dish")
        unknown = [d for d in self.diets if d not in DietRules.packaged().forbid]
        if unknown:
            known = ", ".join(sorted(DietRules.packaged().forbid))
            raise LLMError(f"unknown diet(s) {', '.join(unknown)}; known: {known}")

    def describe(self) -> str:
        parts = [self.dish]
        if self.include:
            parts.append("with " + ", ".join(self.include))
        if self.exclude:
            parts.append("without " + ", ".join(self.exclude))
        if self.diets:
            parts.append("(" + ", ".join(self.diets) + ")")
        return " ".join(parts)


@dataclass(frozen=True)
class DietRules:
    """Per diet, forbidden words and the compounds that are fine anyway (see ``prompts/diets.json``)."""

    forbid: dict[str, tuple[str, ...]]
    allow: dict[str, tuple[str, ...]]

    @classmethod
    def packaged(cls) -> DietRules:
        data: dict[str, Any] = load_prompt_json("diets.json")
        diets = {k: v for k, v in data.items() if not k.startswith("_")}
        return cls(
            {k: tuple(v["forbid"]) for k, v in diets.items()}, {k: tuple(v.get("allow", ())) for k, v in diets.items()}
        )

    def extended(self, diet: str, forbid: Sequence[str] = (), allow: Sequence[str] = ()) -> DietRules:
        return DietRules(
            {**self.forbid, diet: (*self.forbid.get(diet, ()), *forbid)},
            {**self.allow, diet: (*self.allow.get(diet, ()), *allow)},
        )


_NAMES = NameNormaliser()


@lru_cache(maxsize=4096)
def _term(word: str) -> re.Pattern[str]:
    # The singular form, then optional plural endings: 'cherries' in a request finds 'cherry' too.
    escaped = r"[\s\-]+".join(re.escape(part) for part in _NAMES.normalise(word).split())
    # Whole words; plural -s/-es; 'berry' also matches 'berries'.
    if escaped.endswith("y"):
        escaped = escaped[:-1] + "(?:y|ies)"
    return re.compile(rf"\b{escaped}(?:e?s)?\b")


def _mentions(text: str, word: str) -> bool:
    return _term(word).search(text) is not None


def _without_negations(text: str, word: str) -> str:
    """``text`` without phrases that deny ``word`` (``no milk``, ``without milk``, ``milk-free``)."""
    pattern = _term(word).pattern.removeprefix(r"\b").removesuffix(r"\b")
    text = re.sub(
        rf"\b(?:no|without|free of|instead of|omit|skip|leave out|avoid)\s+(?:the\s+|any\s+)?{pattern}\b", " ", text
    )
    return re.sub(rf"\b{pattern}[\s\-]free\b", " ", text)


@dataclass(frozen=True)
class RecipeCheck:
    """What a recipe gets wrong against its spec (empty lists: nothing)."""

    missing: tuple[str, ...] = ()
    excluded_present: tuple[str, ...] = ()
    diet_violations: tuple[tuple[str, str], ...] = ()  # (diet, word)
    no_steps: bool = False

    @property
    def ok(self) -> bool:
        return not (self.missing or self.excluded_present or self.diet_violations or self.no_steps)

    def describe(self) -> str:
        problems = []
        if self.no_steps:
            problems.append("it has no numbered steps")
        if self.missing:
            problems.append("it does not use " + ", ".join(self.missing))
        if self.excluded_present:
            problems.append("it uses " + ", ".join(self.excluded_present) + ", which must be left out")
        for diet, word in self.diet_violations:
            problems.append(f"{word!r} is not {diet}")
        return "; ".join(problems)


def parse_numbered_steps(text: str) -> list[str]:
    """The steps of an answer: numbered (``1.``, ``1)``, ``Step 1:``, ``1 -``) or bulleted lines, in order.

    An indented line after a step continues it; other unnumbered lines (a title, a closing remark)
    are dropped. An answer with no numbered line at all is taken line by line.

    Examples
    --------
    >>> parse_numbered_steps("Here you go!\\n1) Wash the apple.\\nStep 2: Slice it\\n   thinly.\\n3 - Serve.\\nEnjoy!")
    ['Wash the apple.', 'Slice it thinly.', 'Serve.']
    >>> parse_numbered_steps("**1.** Boil water.\\n- Add pasta.")
    ['Boil water.', 'Add pasta.']
    """
    steps: list[str] = []
    for raw in text.replace("\r", "").splitlines():
        line = raw.strip()
        if not line:
            continue
        match = _STEP.match(line.replace("**", ""))
        if match:
            steps.append(match.group("text").strip())
        elif steps and raw[:1].isspace():
            steps[-1] = f"{steps[-1]} {line}"
    if not steps:
        return [line.strip() for line in text.splitlines() if line.strip()]
    return steps


def check_recipe(steps: Sequence[str], spec: DishSpec, rules: DietRules | None = None) -> RecipeCheck:
    """Whether ``steps`` use every included ingredient, no excluded one, and nothing a diet forbids."""
    rules = rules or DietRules.packaged()
    text = " ".join(steps).lower()
    missing = tuple(word for word in spec.include if not _mentions(text, word))
    present = tuple(word for word in spec.exclude if _mentions(_without_negations(text, word), word))
    violations: list[tuple[str, str]] = []
    for diet in spec.diets:
        cleaned = text
        for phrase in rules.allow.get(diet, ()):
            cleaned = _term(phrase).sub(" ", cleaned)
        for word in rules.forbid.get(diet, ()):
            if _mentions(_without_negations(cleaned, word), word):
                violations.append((diet, word))
    return RecipeCheck(missing, present, tuple(violations), no_steps=not steps)


def recipe_messages(spec: DishSpec) -> list[Message]:
    constraints = []
    if spec.include:
        constraints.append("It must use: " + ", ".join(spec.include) + ".")
    if spec.exclude:
        constraints.append("It must not use: " + ", ".join(spec.exclude) + ".")
    if spec.diets:
        constraints.append("It must be " + ", ".join(spec.diets) + ".")
    user = Template(load_prompt("recipe_user.txt")).substitute(dish=spec.dish, constraints="\n".join(constraints))
    return [
        {"role": "system", "content": load_prompt("recipe_system.txt").strip()},
        {"role": "user", "content": user.strip()},
    ]


@dataclass(frozen=True)
class RecipeAttempt:
    messages: tuple[Message, ...]
    answer: Completion
    steps: tuple[str, ...]
    check: RecipeCheck


@dataclass(frozen=True)
class RecipeResult:
    """The recipe stage: the steps chosen, and every attempt (prompt, answer, check)."""

    spec: DishSpec
    attempts: tuple[RecipeAttempt, ...] = field(default=())

    @property
    def final(self) -> RecipeAttempt:
        return self.attempts[-1]

    @property
    def steps(self) -> tuple[str, ...]:
        return self.final.steps

    @property
    def ok(self) -> bool:
        return self.final.check.ok

    @property
    def usage(self) -> Usage:
        total = Usage()
        for attempt in self.attempts:
            total = total + attempt.answer.usage
        return total


def generate_recipe(
    client: LLMClient,
    spec: DishSpec,
    *,
    max_attempts: int = 3,
    sampling: SamplingParameters | None = None,
    rules: DietRules | None = None,
) -> RecipeResult:
    """Ask for instructions; when they break the spec, say what was wrong and ask again.

    At most ``max_attempts`` answers are requested; the result keeps every attempt, and ``ok`` says
    whether the last one respects the spec (a run goes on with it either way, and reports it).
    """
    if max_attempts < 1:
        raise LLMError("max_attempts must be at least 1")
    messages = recipe_messages(spec)
    attempts: list[RecipeAttempt] = []
    for _ in range(max_attempts):
        (answer,) = client.complete(messages, samples=1, sampling=sampling)
        steps = tuple(parse_numbered_steps(answer.text))
        check = check_recipe(steps, spec, rules)
        attempts.append(RecipeAttempt(tuple(messages), answer, steps, check))
        if check.ok:
            break
        messages = [
            *messages,
            {"role": "assistant", "content": answer.text},
            {
                "role": "user",
                "content": f"That does not follow the request: {check.describe()}. Write the numbered steps again.",
            },
        ]
    return RecipeResult(spec, tuple(attempts))
