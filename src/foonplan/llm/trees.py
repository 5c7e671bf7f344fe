"""The task-tree stage: instructions → N sampled task trees, read as leniently as the answers need."""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass

from foonplan.errors import FoonFormatError, LLMError
from foonplan.formats import LenientRead, parse_foon_json_string_lenient
from foonplan.llm.client import Completion, LLMClient, Message, SamplingParameters
from foonplan.llm.prompts import TREE_STYLES
from foonplan.model import ObjectNode, TaskTree

_FENCE = re.compile(r"```[a-zA-Z0-9_-]*\s*\n?(.*?)(?:```|\Z)", re.DOTALL)


def _ends(text: str, outer: int) -> tuple[int | None, int | None, int]:
    """Scan ``text`` counting brackets outside strings (either quote). Returns where the bracket level
    drops below ``outer`` (None: never), where the last element at level ``outer`` ended (None: none
    did), and the level at the end."""
    depth, quote, escaped, last = 0, "", False, None
    for index, char in enumerate(text):
        if quote:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == quote:
                quote = ""
        elif char in "\"'":
            quote = char
        elif char in "[{(":
            depth += 1
        elif char in "]})":
            depth -= 1
            if depth == outer:
                last = index
            elif depth < outer:
                return index, last, depth
    return None, last, depth


@dataclass(frozen=True)
class _Extracted:
    text: str  # a JSON (or Python-literal) list, closed
    cut: bool  # the answer stopped before its list was closed
    found: bool  # the answer held a list or an object at all


def extract_tree_text(answer: str) -> _Extracted:
    """The list of units an answer holds: inside a code fence when there is one, from the first ``[``
    (or the first ``{``: units not wrapped in a list) on; prose before and after is dropped, and a
    list cut off mid-unit is closed after its last complete unit."""
    fenced = [block for block in _FENCE.findall(answer) if "{" in block]
    text = fenced[0] if fenced else answer
    starts = [i for i in (text.find("["), text.find("{")) if i >= 0]
    if not starts:
        return _Extracted("", False, False)
    text = text[min(starts) :]
    if text.startswith("["):
        closed, last, _ = _ends(text, 1)
        if closed is not None:
            return _Extracted(text[: closed + 1], False, True)
        return _Extracted(text[: last + 1] + "]" if last is not None else "[]", True, True)
    _, last, depth = _ends(text, 0)  # bare objects: each one ends when the level is back to 0
    return _Extracted(f"[{text[: last + 1] if last is not None else ''}]", depth > 0, True)


def parse_tree_answer(answer: str, *, source: str = "<answer>") -> LenientRead:
    """Every unit an answer holds: JSON or Python literals, in a code fence or not, with prose around,
    truncated or not. The errors say what could not be read (never raised: one bad sample must not
    sink a run); a cut-off answer is reported as ``json.truncated``.

    Examples
    --------
    >>> answer = ("Sure! Here is the task tree:\\n```json\\n[{'input_nodes': [{'label': 'egg', 'states': ['whole']}], "
    ...           "'motion_node': 'crack', 'output_nodes': [{'label': 'egg', 'states': ['cracked']}]}, "
    ...           "{'input_nodes': [{'label': 'egg', 'st")
    >>> read = parse_tree_answer(answer)
    >>> len(read.tree), [e.code for e in read.errors]
    (1, ['json.truncated'])
    """
    extracted = extract_tree_text(answer)
    if not extracted.found:
        shown = f": {answer.strip()[:80]!r}" if answer.strip() else " (it is empty)"
        error = FoonFormatError(f"the answer holds no list of units{shown}", code="json.not-a-list", source=source)
        return LenientRead(TaskTree((), name=source), (error,))
    read = parse_foon_json_string_lenient(extracted.text, source=source)
    if len(read.tree) == 0 and read.errors:
        # {"task_tree": [...]}: the one list inside the one object is the tree.
        inner = _only_list(extracted.text)
        if inner is not None:
            read = parse_foon_json_string_lenient(inner, source=source)
    if extracted.cut:
        cut = FoonFormatError(
            f"the answer is cut off after {len(read.tree)} complete unit(s)", code="json.truncated", source=source
        )
        return LenientRead(read.tree, (*read.errors, cut))
    return read


def _only_list(text: str) -> str | None:
    try:
        data = json.loads(text)
    except json.JSONDecodeError:
        return None
    if isinstance(data, list) and len(data) == 1 and isinstance(data[0], dict) and "input_nodes" not in data[0]:
        lists = [value for value in data[0].values() if isinstance(value, list)]
        if len(lists) == 1:
            return json.dumps(lists[0])
    return None


@dataclass(frozen=True)
class TreeSample:
    """One sampled task tree: its name, the request, the answer as received, and what could be read."""

    name: str
    messages: tuple[Message, ...]
    answer: Completion
    read: LenientRead

    @property
    def failed(self) -> bool:
        return not self.answer.ok


def generate_tree_samples(
    client: LLMClient,
    steps: Sequence[str],
    *,
    samples: int = 5,
    style: str = "few-shot",
    kitchen: Sequence[ObjectNode] = (),
    sampling: SamplingParameters | None = None,
) -> list[TreeSample]:
    """``samples`` task trees for the instructions, requested concurrently. A sample that fails (the
    server gives up on it, or it holds no tree) is reported as such, never fatal."""
    try:
        build = TREE_STYLES[style]
    except KeyError:
        raise LLMError(f"unknown prompt style {style!r}; expected one of {', '.join(TREE_STYLES)}") from None
    messages = build(steps, kitchen)
    answers = client.complete(messages, samples=samples, sampling=sampling, tolerate_failures=True)
    result = []
    for answer in answers:
        name = f"sample {answer.sample + 1}"
        if answer.ok:
            read = parse_tree_answer(answer.text, source=name)
        else:
            read = LenientRead(
                TaskTree((), name=name),
                (FoonFormatError(f"no answer: {answer.error}", code="json.syntax", source=name),),
            )
        result.append(TreeSample(name, tuple(messages), answer, read))
    return result
