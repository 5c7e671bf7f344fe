"""Prompt templates (package data in ``foonplan/llm/prompts``) and the messages built from them."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from functools import cache
from importlib import resources
from string import Template
from typing import Any

from foonplan.formats import encode_object
from foonplan.llm.client import Message
from foonplan.model import ObjectNode


@cache
def load_prompt(name: str) -> str:
    """The text of a packaged prompt file (``recipe_user.txt``, ``tree_system.txt``, …)."""
    return resources.files("foonplan.llm").joinpath(f"prompts/{name}").read_text(encoding="utf-8")


@cache
def load_prompt_json(name: str) -> Any:
    return json.loads(load_prompt(name))


def numbered(steps: Sequence[str]) -> str:
    return "\n".join(f"{i}. {step}" for i, step in enumerate(steps, start=1))


def _kitchen_text(kitchen: Sequence[ObjectNode]) -> str:
    if not kitchen:
        return "The kitchen has the usual tools and containers."
    shown = "\n".join(json.dumps(encode_object(node), ensure_ascii=False) for node in kitchen)
    return f"The kitchen has these objects:\n{shown}"


def few_shot_tree_messages(steps: Sequence[str], kitchen: Sequence[ObjectNode]) -> list[Message]:
    """A system prompt with the format and rules, worked examples, then the kitchen and the instructions."""
    messages: list[Message] = [{"role": "system", "content": load_prompt("tree_system.txt").strip()}]
    for example in load_prompt_json("tree_examples.json"):
        messages.append({"role": "user", "content": example["instructions"]})
        messages.append({"role": "assistant", "content": json.dumps(example["tree"], ensure_ascii=False)})
    messages.append({"role": "user", "content": f"{_kitchen_text(kitchen)}\n\nInstructions:\n{numbered(steps)}"})
    return messages


def fine_tuned_tree_messages(steps: Sequence[str], kitchen: Sequence[ObjectNode]) -> list[Message]:
    """The prompt format of the paper's fine-tuned model (``llm_recorded/finetuning_dataset.jsonl``).

    A fine-tuned model expects exactly its training format, so the kitchen is not added to the prompt.
    """
    prompt = Template(load_prompt("tree_finetuned.txt")).substitute(instructions=numbered(steps))
    return [{"role": "user", "content": prompt}]


#: Task-tree prompt styles by name (the CLI's ``--style`` choices).
TREE_STYLES: dict[str, Callable[[Sequence[str], Sequence[ObjectNode]], list[Message]]] = {
    "few-shot": few_shot_tree_messages,
    "fine-tuned": fine_tuned_tree_messages,
}
