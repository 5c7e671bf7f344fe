"""The LLM stages' parsing and checking, without any server."""

from __future__ import annotations

import json

import pytest

from foonplan.errors import LLMError
from foonplan.llm import (
    DishSpec,
    LLMSettings,
    check_recipe,
    few_shot_tree_messages,
    fine_tuned_tree_messages,
    parse_numbered_steps,
    parse_tree_answer,
    recipe_messages,
    redact,
)
from foonplan.model import ObjectNode

UNIT = {
    "input_nodes": [{"label": "egg", "states": ["whole"], "ingredients": [], "container": None}],
    "motion_node": "crack",
    "output_nodes": [{"label": "egg", "states": ["cracked"], "ingredients": [], "container": "bowl"}],
}


@pytest.mark.parametrize(
    ("answer", "steps"),
    [
        ("1. Boil water.\n2. Add pasta.", ["Boil water.", "Add pasta."]),
        ("1) Boil water.\n2) Add pasta.", ["Boil water.", "Add pasta."]),
        ("Step 1: Boil water.\nStep 2: Add pasta.", ["Boil water.", "Add pasta."]),
        ("Here is a recipe:\n\n**1.** Boil water.\n**2.** Add pasta.\n\nEnjoy!", ["Boil water.", "Add pasta."]),
        ("1. Boil water,\n   then salt it.\n2. Add pasta.", ["Boil water, then salt it.", "Add pasta."]),
        ("- Boil water.\n- Add pasta.", ["Boil water.", "Add pasta."]),
        ("Boil water.\nAdd pasta.", ["Boil water.", "Add pasta."]),
    ],
)
def test_numbered_steps(answer: str, steps: list[str]) -> None:
    assert parse_numbered_steps(answer) == steps


def test_recipe_check() -> None:
    spec = DishSpec("salad", include=("tomato", "cherries"), exclude=("onion",), diets=("vegan", "gluten-free"))
    good = [
        "Slice the tomatoes.",
        "Add the cherry halves and no onion.",
        "Dress with almond milk and oat flour? No: rice flour.",
    ]
    assert check_recipe(good, spec).missing == ()  # 'cherry' finds 'cherries'... and the other way round
    bad = check_recipe(["Slice the tomato and the onions.", "Crumble feta and bread on top."], spec)
    assert bad.missing == ("cherries",) and bad.excluded_present == ("onion",)
    assert ("vegan", "feta") in bad.diet_violations and ("gluten-free", "bread") in bad.diet_violations
    assert "it uses onion, which must be left out" in bad.describe()
    assert check_recipe(["Pour the coconut milk."], DishSpec("curry", diets=("dairy-free",))).ok
    assert check_recipe([], DishSpec("curry")).no_steps


def test_unknown_diet() -> None:
    with pytest.raises(LLMError, match="unknown diet"):
        DishSpec("salad", diets=("keto",))


def test_recipe_prompt_carries_the_request() -> None:
    user = recipe_messages(DishSpec("greek salad", ("feta",), ("olives",), ("vegetarian",)))[1]["content"]
    assert "greek salad" in user and "It must use: feta." in user and "must not use: olives" in user
    assert "vegetarian" in user


def test_tree_prompts() -> None:
    kitchen = [ObjectNode("knife"), ObjectNode("tomato", ("whole",))]
    few = few_shot_tree_messages(["Slice the tomato."], kitchen)
    assert few[0]["role"] == "system" and "FOON" in few[0]["content"]
    assert json.loads(few[2]["content"])[0]["motion_node"] == "pick-and-place"  # a worked example
    assert '"label": "tomato"' in few[-1]["content"] and "1. Slice the tomato." in few[-1]["content"]
    tuned = fine_tuned_tree_messages(["Slice the tomato."], kitchen)
    assert tuned == [
        {
            "role": "user",
            "content": "1. Slice the tomato.\nFOON tree of the above instructions in json format:\n\n###\n\n",
        }
    ]


@pytest.mark.parametrize(
    ("answer", "units", "codes"),
    [
        (json.dumps([UNIT, UNIT]), 2, []),
        (repr([UNIT]), 1, []),  # Python literal
        ("```json\n" + json.dumps([UNIT]) + "\n```", 1, []),
        ("Sure, here it is: " + json.dumps([UNIT]) + "\nHope that helps!", 1, []),
        (json.dumps(UNIT), 1, []),  # one unit, not in a list
        (json.dumps({"task_tree": [UNIT, UNIT]}), 2, []),
        (json.dumps([UNIT, UNIT, UNIT])[:-40], 2, ["json.truncated"]),
        ("I cannot help with that.", 0, ["json.not-a-list"]),
        ("", 0, ["json.not-a-list"]),
        (json.dumps([UNIT, {"input_nodes": [], "motion_node": "crack", "output_nodes": []}]), 1, ["json.no-inputs"]),
    ],
    ids=["json", "python", "fence", "prose", "single", "wrapped", "truncated", "refusal", "empty", "bad-unit"],
)
def test_tree_answers(answer: str, units: int, codes: list[str]) -> None:
    read = parse_tree_answer(answer, source="sample 1")
    assert len(read.tree) == units
    assert [e.code for e in read.errors] == codes


def test_settings_from_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FOONPLAN_LLM_MODEL", "llama3")
    monkeypatch.setenv("FOONPLAN_LLM_BASE_URL", "http://127.0.0.1:11434/v1")
    monkeypatch.setenv("OPENAI_API_KEY", "sk-env")
    settings = LLMSettings.from_env()
    assert (settings.model, settings.base_url, settings.api_key) == ("llama3", "http://127.0.0.1:11434/v1", "sk-env")
    assert "sk-env" not in repr(settings)
    assert LLMSettings.from_env(model="gpt-4o-mini").model == "gpt-4o-mini"
    monkeypatch.delenv("FOONPLAN_LLM_MODEL")
    with pytest.raises(LLMError, match="no model given"):
        LLMSettings.from_env()


def test_redact() -> None:
    assert redact("key sk-abc in a message sk-abc", "sk-abc") == "key *** in a message ***"
    assert redact("nothing", None) == "nothing"
