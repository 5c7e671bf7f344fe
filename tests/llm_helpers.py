"""Helpers for the LLM tests: clients wired to a recorded server, and a recording sleep."""

from __future__ import annotations

import random
from pathlib import Path

from foonplan.llm import LLMSettings, OpenAIChatClient, RecordedLLMServer

SECRET = "sk-test-THIS-KEY-MUST-NEVER-LEAK-1234"


class Sleeps:
    """Stands in for time.sleep: records the delays instead of waiting."""

    def __init__(self) -> None:
        self.delays: list[float] = []

    def __call__(self, seconds: float) -> None:
        self.delays.append(seconds)


def client_for(
    server: RecordedLLMServer, *, cache: Path | None = None, sleeps: Sleeps | None = None, **options: object
) -> OpenAIChatClient:
    settings = LLMSettings(
        model="recorded", base_url=server.url, api_key=SECRET, cache_dir=cache, timeout=10, **options
    )  # type: ignore[arg-type]
    return OpenAIChatClient(settings, sleep=sleeps or Sleeps(), rng=random.Random(7))
