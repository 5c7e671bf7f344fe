"""One small interface to chat models, on the official ``openai`` SDK.

Anything that speaks the OpenAI chat-completions API works: OpenAI itself, vLLM, Ollama, the
llama.cpp server. :class:`OpenAIChatClient` adds what a long pipeline run needs:

* **timeouts** per request;
* **retries** on 429, 5xx and connection errors (timeouts included), with exponential backoff and
  full jitter, honouring ``Retry-After`` (seconds, or ``retry-after-ms``);
* **token usage** summed over the run;
* an **on-disk cache** of answers keyed by a SHA-256 of (model, messages, sampling parameters, sample
  index): a rerun costs nothing and an interrupted run resumes where it stopped;
* **concurrent samples**: N samples in one request with ``n`` where the server honours it, parallel
  requests otherwise (detected, and remembered for the rest of the run).

The API key is never logged, cached, reported or put in an exception message.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import random
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import openai

from foonplan.errors import LLMError

logger = logging.getLogger(__name__)

BASE_URL_ENV = "FOONPLAN_LLM_BASE_URL"
MODEL_ENV = "FOONPLAN_LLM_MODEL"
API_KEY_ENV = "OPENAI_API_KEY"

Message = dict[str, str]


@dataclass(frozen=True)
class Usage:
    prompt_tokens: int = 0
    completion_tokens: int = 0

    @property
    def total_tokens(self) -> int:
        return self.prompt_tokens + self.completion_tokens

    def __add__(self, other: Usage) -> Usage:
        return Usage(self.prompt_tokens + other.prompt_tokens, self.completion_tokens + other.completion_tokens)


@dataclass(frozen=True)
class Completion:
    """One sampled answer: its text, why the model stopped, its share of the usage, where it came from."""

    text: str
    finish_reason: str | None
    usage: Usage
    sample: int
    cached: bool = False
    attempts: int = 1
    error: str | None = None  # set when this sample failed for good (tolerant requests only)

    @property
    def truncated(self) -> bool:
        return self.finish_reason == "length"

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclass(frozen=True)
class SamplingParameters:
    temperature: float = 0.7
    top_p: float | None = None
    max_tokens: int | None = 2048

    def as_dict(self) -> dict[str, Any]:
        return {"temperature": self.temperature, "top_p": self.top_p, "max_tokens": self.max_tokens}


class LLMClient(Protocol):
    """What the pipeline needs from a model."""

    model: str
    requests: int  # requests sent so far (answers from a cache are not requests)

    def complete(
        self,
        messages: Sequence[Message],
        *,
        samples: int = 1,
        sampling: SamplingParameters | None = None,
        tolerate_failures: bool = False,
    ) -> list[Completion]:
        """``samples`` answers to ``messages``, sample 0 first (a failed sample carries its ``error``
        when ``tolerate_failures``; otherwise the failure raises :class:`LLMError`)."""
        ...

    @property
    def usage(self) -> Usage: ...


@dataclass(frozen=True)
class LLMSettings:
    """Where and how to reach the model. ``api_key`` is excluded from repr and equality."""

    model: str
    base_url: str | None = None
    api_key: str | None = field(default=None, repr=False, compare=False)
    timeout: float = 60.0
    max_retries: int = 5
    backoff_base: float = 0.5
    backoff_max: float = 30.0
    retry_after_max: float = 120.0
    use_n: bool | None = None  # None: try n, fall back to parallel requests if the server ignores it
    max_parallel: int = 8
    cache_dir: Path | None = None

    @classmethod
    def from_env(
        cls,
        *,
        model: str | None = None,
        base_url: str | None = None,
        api_key: str | None = None,
        **options: Any,
    ) -> LLMSettings:
        """Flags first, then ``FOONPLAN_LLM_MODEL`` / ``FOONPLAN_LLM_BASE_URL`` / ``OPENAI_API_KEY``."""
        chosen = model or os.environ.get(MODEL_ENV)
        if not chosen:
            raise LLMError(f"no model given: pass --model or set {MODEL_ENV}")
        return cls(
            model=chosen,
            base_url=base_url or os.environ.get(BASE_URL_ENV) or None,
            api_key=api_key or os.environ.get(API_KEY_ENV) or None,
            **options,
        )


def redact(text: str, secret: str | None) -> str:
    """``text`` with every occurrence of ``secret`` replaced (keys must never reach logs or errors)."""
    if not secret:
        return text
    return text.replace(secret, "***")


class ResponseCache:
    """Answers on disk, one JSON file per (model, messages, sampling, sample index)."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory

    @staticmethod
    def key(model: str, messages: Sequence[Message], sampling: SamplingParameters, sample: int) -> str:
        material = json.dumps(
            {"model": model, "messages": list(messages), "sampling": sampling.as_dict(), "sample": sample},
            sort_keys=True,
            ensure_ascii=False,
        )
        return hashlib.sha256(material.encode("utf-8")).hexdigest()

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> dict[str, Any] | None:
        path = self._path(key)
        if not path.is_file():
            return None
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as error:
            logger.warning("ignoring unreadable cached answer %s: %s", path, error)
            return None
        return data if isinstance(data, dict) and isinstance(data.get("text"), str) else None

    def put(self, key: str, entry: dict[str, Any]) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            json.dump(entry, out, ensure_ascii=False)
        Path(temporary).replace(path)


def _retry_after(error: openai.APIStatusError) -> float | None:
    headers = error.response.headers
    for name, scale in (("retry-after-ms", 0.001), ("retry-after", 1.0)):
        value = headers.get(name)
        if value is not None:
            try:
                return max(0.0, float(value) * scale)
            except ValueError:
                continue
    return None


class OpenAIChatClient:
    """:class:`LLMClient` on the ``openai`` SDK (see the module docstring for what it adds).

    ``sleep`` and ``rng`` can be replaced (tests, simulations); the SDK's own retries are off so that
    this class decides, and reports, every retry.
    """

    def __init__(
        self,
        settings: LLMSettings,
        *,
        sleep: Callable[[float], None] = time.sleep,
        rng: random.Random | None = None,
    ) -> None:
        self.settings = settings
        self.model = settings.model
        self._sdk = openai.OpenAI(
            base_url=settings.base_url,
            # Local servers (vLLM, Ollama, llama.cpp) accept any key; the SDK insists on one.
            api_key=settings.api_key or "not-needed",
            timeout=settings.timeout,
            max_retries=0,
        )
        self._sleep = sleep
        self._rng = rng or random.Random()
        self._lock = threading.Lock()
        self._usage = Usage()
        self.requests = 0
        self.n_supported = settings.use_n
        self.cache = ResponseCache(settings.cache_dir) if settings.cache_dir is not None else None

    @property
    def usage(self) -> Usage:
        return self._usage

    def _count(self, usage: Usage) -> None:
        with self._lock:
            self._usage = self._usage + usage
            self.requests += 1

    def _backoff(self, attempt: int) -> float:
        ceiling = min(self.settings.backoff_max, self.settings.backoff_base * (2**attempt))
        return self._rng.uniform(0, ceiling)  # full jitter

    def _request(
        self, messages: Sequence[Message], n: int, sampling: SamplingParameters, seed: int | None
    ) -> tuple[Any, int]:
        """One API call with retries; returns (response, attempts)."""
        retryable = (openai.RateLimitError, openai.InternalServerError, openai.APIConnectionError)
        key = self.settings.api_key
        where = self.settings.base_url or "the OpenAI API"
        for attempt in range(self.settings.max_retries + 1):
            try:
                arguments: dict[str, Any] = {
                    "model": self.model,
                    "messages": list(messages),
                    "temperature": sampling.temperature,
                }
                if sampling.top_p is not None:
                    arguments["top_p"] = sampling.top_p
                if sampling.max_tokens is not None:
                    arguments["max_tokens"] = sampling.max_tokens
                if n > 1:
                    arguments["n"] = n
                if seed is not None:
                    arguments["seed"] = seed
                return self._sdk.chat.completions.create(**arguments), attempt + 1
            except retryable as error:
                if attempt == self.settings.max_retries:
                    raise LLMError(
                        redact(f"{type(error).__name__} from {where} after {attempt + 1} attempts: {error}", key)
                    ) from None
                delay = self._backoff(attempt)
                if isinstance(error, openai.APIStatusError):
                    after = _retry_after(error)
                    if after is not None:
                        delay = min(after, self.settings.retry_after_max)
                logger.warning(
                    redact("%s from %s (attempt %d of %d); retrying in %.2f s", key),
                    type(error).__name__,
                    where,
                    attempt + 1,
                    self.settings.max_retries + 1,
                    delay,
                )
                self._sleep(delay)
            except openai.APIStatusError as error:
                raise LLMError(redact(f"{type(error).__name__} from {where}: {error}", key)) from None
        raise AssertionError("unreachable")  # pragma: no cover

    @staticmethod
    def _usage_of(response: Any) -> Usage:
        usage = getattr(response, "usage", None)
        if usage is None:
            return Usage()
        return Usage(int(getattr(usage, "prompt_tokens", 0) or 0), int(getattr(usage, "completion_tokens", 0) or 0))

    def complete(
        self,
        messages: Sequence[Message],
        *,
        samples: int = 1,
        sampling: SamplingParameters | None = None,
        tolerate_failures: bool = False,
    ) -> list[Completion]:
        """``samples`` answers, from the cache where it has them, the rest requested concurrently.

        With ``tolerate_failures`` a sample that fails for good (after the retries) comes back with its
        ``error`` set instead of raising, so one bad sample does not sink the others.
        """
        if samples < 1:
            raise LLMError(f"samples must be at least 1, got {samples}")
        sampling = sampling or SamplingParameters()
        found: dict[int, Completion] = {}
        keys = [ResponseCache.key(self.model, messages, sampling, i) for i in range(samples)]
        if self.cache is not None:
            for index, key in enumerate(keys):
                entry = self.cache.get(key)
                if entry is not None:
                    usage = Usage(entry.get("prompt_tokens", 0), entry.get("completion_tokens", 0))
                    found[index] = Completion(entry["text"], entry.get("finish_reason"), usage, index, cached=True)
        missing = [i for i in range(samples) if i not in found]
        if missing:
            for completion in self._fetch(messages, missing, sampling, tolerate_failures):
                found[completion.sample] = completion
                if self.cache is not None and completion.ok:
                    self.cache.put(
                        keys[completion.sample],
                        {
                            "model": self.model,
                            "sample": completion.sample,
                            "text": completion.text,
                            "finish_reason": completion.finish_reason,
                            "prompt_tokens": completion.usage.prompt_tokens,
                            "completion_tokens": completion.usage.completion_tokens,
                        },
                    )
        return [found[i] for i in range(samples)]

    def _fetch(
        self, messages: Sequence[Message], indexes: list[int], sampling: SamplingParameters, tolerate: bool
    ) -> list[Completion]:
        got: list[Completion] = []
        if len(indexes) > 1 and self.n_supported is not False:
            try:
                response, attempts = self._request(messages, len(indexes), sampling, None)
            except LLMError as error:
                if not tolerate:
                    raise
                return [Completion("", None, Usage(), i, error=str(error)) for i in indexes]
            usage = self._usage_of(response)
            self._count(usage)
            choices = list(response.choices)
            share = Usage(usage.prompt_tokens // max(1, len(choices)), usage.completion_tokens // max(1, len(choices)))
            for sample, choice in zip(indexes, choices, strict=False):
                got.append(
                    Completion(choice.message.content or "", choice.finish_reason, share, sample, attempts=attempts)
                )
            self.n_supported = len(choices) >= len(indexes)
            if not self.n_supported:
                logger.info(
                    "%s ignored n=%d (returned %d); sampling in parallel", self.model, len(indexes), len(choices)
                )
            indexes = indexes[len(choices) :]
            if not indexes:
                return got

        def one(sample: int) -> Completion:
            # The sample index goes out as the seed: servers that honour it give each sample its own answer.
            try:
                response, attempts = self._request(messages, 1, sampling, sample)
            except LLMError as error:
                if not tolerate:
                    raise
                return Completion("", None, Usage(), sample, error=str(error))
            usage = self._usage_of(response)
            self._count(usage)
            choice = response.choices[0]
            return Completion(choice.message.content or "", choice.finish_reason, usage, sample, attempts=attempts)

        if len(indexes) == 1:
            return [*got, one(indexes[0])]
        with ThreadPoolExecutor(max_workers=min(self.settings.max_parallel, len(indexes))) as pool:
            return [*got, *pool.map(one, indexes)]
