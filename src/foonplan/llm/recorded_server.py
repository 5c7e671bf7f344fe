"""An OpenAI-compatible chat server on 127.0.0.1 that answers from recorded LLM outputs.

It lets the whole pipeline run with no model: ``make demo`` and the tests use it, and a user can point
any OpenAI client at it. A recipe request (our recipe prompt) is answered with the recorded ChatGPT
instructions whose prompt shares most words with it; a task-tree request (our few-shot or fine-tuned
prompt) with the recorded trees of the recipe whose instructions it quotes: with ``n`` it returns
the first n samples, one per choice; without, the sample the request's ``seed`` names.

:class:`Faults` injects what real servers do: latency, 429 with ``Retry-After``, 500, a dropped
connection, ignoring ``n`` (llama.cpp, Ollama), a truncated answer, prose around the JSON, an answer
that is no tree at all, and recipes that break the request.
"""

from __future__ import annotations

import http.server
import json
import logging
import re
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from foonplan.formats import read_json_file
from foonplan.kb import DataLayout

logger = logging.getLogger(__name__)

_WORD = re.compile(r"[a-z]+")


def _words(text: str) -> set[str]:
    return set(_WORD.findall(text.lower()))


@dataclass
class Faults:
    """What to do wrong. Counters (``rate_limit``, ``server_errors``, ``drop_connections``,
    ``bad_recipes``) apply to that many requests, in that order, and count down."""

    latency: float = 0.0
    rate_limit: int = 0
    retry_after: float | None = 1.0
    server_errors: int = 0
    drop_connections: int = 0
    ignore_n: bool = False
    truncate_trees: bool = False
    prose: bool = False
    not_a_tree: bool = False
    bad_recipes: int = 0
    bad_recipe_text: str = "Finally, sprinkle some crushed peanuts on top."


@dataclass
class RecordedAnswers:
    """Recorded recipes and task trees, by recipe id."""

    prompts: dict[str, str] = field(default_factory=dict)
    instructions: dict[str, str] = field(default_factory=dict)
    trees: dict[str, list[str]] = field(default_factory=dict)

    @classmethod
    def from_data_dir(cls, root: str | Path) -> RecordedAnswers:
        layout = DataLayout(Path(root))
        prompts_file, responses_file = layout.recorded_recipe_prompts, layout.recorded_recipe_instructions
        prompts = read_json_file(prompts_file) if prompts_file.is_file() else {}
        instructions = read_json_file(responses_file) if responses_file.is_file() else {}
        trees: dict[str, list[str]] = {}
        for folder in layout.recorded_sample_folders():
            for path in sorted(folder.glob("*.json")):
                trees.setdefault(path.stem, []).append(path.read_text(encoding="utf-8"))
        return cls(prompts, instructions, trees)

    def recipe_for(self, request: str) -> str | None:
        """The recipe whose recorded prompt shares most words with ``request`` (ties: one with trees)."""
        wanted = _words(request)
        scored = [
            (len(wanted & _words(prompt)), recipe_id in self.trees, recipe_id)
            for recipe_id, prompt in self.prompts.items()
            if recipe_id in self.instructions
        ]
        return max(scored)[2] if scored else None

    def trees_for(self, request: str) -> str | None:
        """The recipe with trees whose recorded instructions share most words with ``request``."""
        wanted = _words(request)
        scored = [(len(wanted & _words(self.instructions.get(recipe_id, ""))), recipe_id) for recipe_id in self.trees]
        return max(scored)[1] if scored else None


def _is_tree_request(messages: list[dict[str, Any]]) -> bool:
    return any("FOON" in str(m.get("content", "")) for m in messages)


class _Handler(http.server.BaseHTTPRequestHandler):
    server: _Server
    protocol_version = "HTTP/1.1"
    # Headers and body go out in two writes; with Nagle's algorithm on, the client's delayed ACK adds
    # 40 ms to every answer.
    disable_nagle_algorithm = True

    def log_message(self, *args: object) -> None:
        pass

    def _send(self, status: int, payload: dict[str, Any], headers: dict[str, str] | None = None) -> None:
        body = json.dumps(payload).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        for name, value in (headers or {}).items():
            self.send_header(name, value)
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self) -> None:
        if self.path.rstrip("/").endswith("/models"):
            self._send(200, {"object": "list", "data": [{"id": "recorded", "object": "model", "owned_by": "foonplan"}]})
        else:
            self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})

    def do_POST(self) -> None:
        with self.server.lock:
            self.server.in_flight += 1
            self.server.max_in_flight = max(self.server.max_in_flight, self.server.in_flight)
        try:
            self._post()
        finally:
            with self.server.lock:
                self.server.in_flight -= 1

    def _post(self) -> None:
        length = int(self.headers.get("Content-Length", "0"))
        body = json.loads(self.rfile.read(length) or b"{}")
        server = self.server
        with server.lock:
            server.requests.append(body)
            faults = server.faults
            if faults.drop_connections > 0:
                faults.drop_connections -= 1
                action = "drop"
            elif faults.rate_limit > 0:
                faults.rate_limit -= 1
                action = "429"
            elif faults.server_errors > 0:
                faults.server_errors -= 1
                action = "500"
            else:
                action = "answer"
        if action == "drop":
            self.close_connection = True
            self.connection.close()
            return
        if action == "429":
            headers = {"Retry-After": f"{faults.retry_after:g}"} if faults.retry_after is not None else {}
            self._send(429, {"error": {"message": "rate limited", "type": "rate_limit_error"}}, headers)
            return
        if action == "500":
            self._send(500, {"error": {"message": "the model crashed", "type": "server_error"}})
            return
        if not self.path.rstrip("/").endswith("/chat/completions"):
            self._send(404, {"error": {"message": f"no route {self.path}", "type": "not_found"}})
            return
        if faults.latency:
            time.sleep(faults.latency)
        messages = body.get("messages", [])
        texts = self._tree_answers(body, messages) if _is_tree_request(messages) else [self._recipe_answer(messages)]
        prompt_tokens = sum(len(str(m.get("content", "")).split()) for m in messages)
        choices = [
            {"index": i, "message": {"role": "assistant", "content": text}, "finish_reason": finish}
            for i, (text, finish) in enumerate(texts)
        ]
        completion_tokens = sum(len(text.split()) for text, _ in texts)
        self._send(
            200,
            {
                "id": f"recorded-{len(server.requests)}",
                "object": "chat.completion",
                "created": int(time.time()),
                "model": body.get("model", "recorded"),
                "choices": choices,
                "usage": {
                    "prompt_tokens": prompt_tokens,
                    "completion_tokens": completion_tokens,
                    "total_tokens": prompt_tokens + completion_tokens,
                },
            },
        )

    def _recipe_answer(self, messages: list[dict[str, Any]]) -> tuple[str, str]:
        server = self.server
        request = " ".join(str(m.get("content", "")) for m in messages if m.get("role") == "user")
        recipe_id = server.answers.recipe_for(messages[1]["content"] if len(messages) > 1 else request)
        text = server.answers.instructions.get(recipe_id or "", "1. Sorry, I have no recorded recipe for that.")
        with server.lock:
            if server.faults.bad_recipes > 0:
                server.faults.bad_recipes -= 1
                steps = text.rstrip().splitlines()
                text = "\n".join([*steps, f"{len(steps) + 1}. {server.faults.bad_recipe_text}"])
        return text, "stop"

    def _tree_answers(self, body: dict[str, Any], messages: list[dict[str, Any]]) -> list[tuple[str, str]]:
        server, faults = self.server, self.server.faults
        recipe_id = server.answers.trees_for(str(messages[-1].get("content", "")))
        recorded = server.answers.trees.get(recipe_id or "", ["[]"])
        wanted = 1 if faults.ignore_n else max(1, int(body.get("n") or 1))
        first = int(body.get("seed") or 0) if wanted == 1 else 0
        answers = []
        for i in range(wanted):
            text = recorded[(first + i) % len(recorded)]
            finish = "stop"
            if faults.not_a_tree:
                text = "I'm sorry, but I can't turn these instructions into a task tree."
            elif faults.truncate_trees:
                cut = text.find('"motion_node"', len(text) // 2)
                text, finish = text[: cut if cut > 0 else len(text) // 2], "length"
            elif faults.prose:
                text = (
                    f"Sure! Here is the FOON task tree for these instructions:\n```json\n{text}\n```\n"
                    "Let me know if you need changes."
                )
            answers.append((text, finish))
        return answers


class _Server(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request: object, client_address: object) -> None:
        # A connection this server dropped on purpose, or a client that went away: nothing to report.
        logger.debug("connection from %s ended abnormally", client_address)

    def __init__(self, address: tuple[str, int], answers: RecordedAnswers, faults: Faults) -> None:
        super().__init__(address, _Handler)
        self.answers = answers
        self.faults = faults
        self.lock = threading.Lock()
        self.requests: list[dict[str, Any]] = []
        self.in_flight = 0
        self.max_in_flight = 0  # most requests answered at the same time: shows the client's concurrency


class RecordedLLMServer:
    """The server, started in a background thread; use as a context manager.

    Examples
    --------
    >>> with RecordedLLMServer(RecordedAnswers(instructions={"r": "1. Boil water."}, prompts={"r": "tea"})) as server:
    ...     import openai
    ...     client = openai.OpenAI(base_url=server.url, api_key="none")
    ...     answer = client.chat.completions.create(model="recorded", messages=[
    ...         {"role": "system", "content": "You write recipes."}, {"role": "user", "content": "tea"}])
    >>> answer.choices[0].message.content
    '1. Boil water.'
    """

    def __init__(
        self, answers: RecordedAnswers, faults: Faults | None = None, *, host: str = "127.0.0.1", port: int = 0
    ) -> None:
        self._server = _Server((host, port), answers, faults or Faults())
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        host, port = self._server.server_address[:2]
        return f"http://{host!s}:{port}/v1"

    @property
    def faults(self) -> Faults:
        return self._server.faults

    @property
    def requests(self) -> list[dict[str, Any]]:
        """Every request body received, in order."""
        return self._server.requests

    @property
    def max_in_flight(self) -> int:
        """The most requests this server was answering at the same time."""
        return self._server.max_in_flight

    def start(self) -> RecordedLLMServer:
        self._thread = threading.Thread(target=self._server.serve_forever, name="recorded-llm", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._server.shutdown()
        self._server.server_close()
        if self._thread is not None:
            self._thread.join(timeout=5)

    def __enter__(self) -> RecordedLLMServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


@contextmanager
def serving(root: str | Path, faults: Faults | None = None) -> Iterator[RecordedLLMServer]:
    """Serve the recorded answers of a data directory for the duration of a ``with`` block."""
    with RecordedLLMServer(RecordedAnswers.from_data_dir(root), faults) as server:
        yield server
