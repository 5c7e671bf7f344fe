"""The demo behind ``make demo``: ``generate`` end to end against a local recorded-answers server.

With FOON data configured (``--data``, ``FOONPLAN_DATA`` or the user data dir) the server answers
from the real recorded ChatGPT outputs and the request is the smoothie of recipe ``0de6cbc2be``;
without, from foonplan's packaged demo data (made up, and labelled so in every report).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from foonplan.errors import DataNotFoundError
from foonplan.kb import KnowledgeBase, load_knowledge_base, resolve_data_dir
from foonplan.llm import DishSpec, Faults, LLMSettings, OpenAIChatClient, serving
from foonplan.pipeline import GenerateResult, generate, write_generate_run
from foonplan.pipeline.generate import Progress

REAL_DATA_REQUEST = DishSpec("smoothie", include=("spinach", "apple", "banana", "milk"))
DEMO_DATA_REQUEST = DishSpec("smoothie", include=("banana", "milk", "honey"))


@dataclass(frozen=True)
class DemoRun:
    data_dir: Path
    packaged: bool  # True: foonplan's made-up demo data, not FOON
    result: GenerateResult
    files: tuple[Path, ...]
    server_requests: int


@contextmanager
def _data(data: Path | None) -> Iterator[tuple[Path, bool]]:
    # Only finding the data may fall back to the demo data: an error inside the run must propagate.
    try:
        root = resolve_data_dir(data)
    except DataNotFoundError:
        if data is not None:
            raise  # an explicit --data that is wrong is an error, not a reason to demo something else
        with resources.as_file(resources.files("foonplan.demo_data")) as packaged:
            yield packaged, True
        return
    yield root, False


def run_demo(
    out: Path,
    *,
    data: Path | None = None,
    latency: float = 0.0,
    cache_dir: Path | None = None,
    progress: Progress | None = None,
) -> DemoRun:
    """Start the recorded server, run ``generate`` through the real ``openai`` client, write ``out``."""
    with _data(data) as (root, packaged):
        kb: KnowledgeBase = load_knowledge_base(root, cache=not packaged)
        spec = DEMO_DATA_REQUEST if packaged else REAL_DATA_REQUEST
        with serving(root, Faults(latency=latency)) as server:
            client = OpenAIChatClient(LLMSettings(model="recorded", base_url=server.url, cache_dir=cache_dir))
            result = generate(spec, kb, client, samples=3 if packaged else 5, progress=progress)
            requests = len(server.requests)
        files = write_generate_run(result, out, utensils=kb.utensils)
        if packaged:
            note = out / "DEMO-DATA.txt"
            note.write_text(
                "This run used foonplan's packaged demo data (made up, not FOON): no FOON data was configured.\n"
                "Set FOONPLAN_DATA or run `foonplan data fetch` to run on the real recipes.\n",
                encoding="utf-8",
            )
            files.append(note)
        return DemoRun(root, packaged, result, tuple(files), requests)
