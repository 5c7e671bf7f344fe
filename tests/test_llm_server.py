"""The LLM stages through the real ``openai`` client against a local OpenAI-compatible server that
serves the recorded ChatGPT recipes and task trees, with every fault a real server shows."""

from __future__ import annotations

import json
import logging
from collections.abc import Iterator
from pathlib import Path

import pytest

from foonplan.errors import LLMError
from foonplan.kb import KnowledgeBase, load_knowledge_base
from foonplan.kb.layout import DataLayout
from foonplan.llm import (
    DishSpec,
    Faults,
    RecordedAnswers,
    RecordedLLMServer,
    SamplingParameters,
    generate_recipe,
    generate_tree_samples,
)
from foonplan.pipeline import generate, generate_report_json, write_generate_run
from llm_helpers import SECRET, Sleeps, client_for

SMOOTHIE = DishSpec("smoothie", include=("spinach", "apple", "banana", "milk"))
STEPS = ["Wash the spinach.", "Slice the apple.", "Peel the banana.", "Blend everything with milk."]


@pytest.fixture(scope="module")
def answers(shared_data: DataLayout) -> RecordedAnswers:
    return RecordedAnswers.from_data_dir(shared_data.root)


@pytest.fixture(scope="module")
def kb(shared_data: DataLayout) -> KnowledgeBase:
    return load_knowledge_base(shared_data.root)


@pytest.fixture
def server(answers: RecordedAnswers) -> Iterator[RecordedLLMServer]:
    with RecordedLLMServer(answers) as running:
        yield running


def recorded_instructions(answers: RecordedAnswers) -> list[str]:
    return [line.split(". ", 1)[1] for line in answers.instructions["0de6cbc2be"].splitlines()]


def test_recipe_from_the_recorded_answers(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    result = generate_recipe(client_for(server), SMOOTHIE)
    assert result.ok and len(result.attempts) == 1
    assert list(result.steps) == recorded_instructions(answers)
    assert result.usage.total_tokens > 0


def test_a_recipe_breaking_the_request_is_asked_again(server: RecordedLLMServer) -> None:
    server.faults.bad_recipes = 1  # the first answer ends with crushed peanuts
    spec = DishSpec("smoothie", include=("spinach", "banana"), exclude=("peanut",))
    result = generate_recipe(client_for(server), spec)
    assert [a.check.excluded_present for a in result.attempts] == [("peanut",), ()]
    assert result.ok and not any("peanut" in step for step in result.steps)
    retry = server.requests[1]["messages"]
    assert retry[-1]["role"] == "user" and "it uses peanut, which must be left out" in retry[-1]["content"]


def test_a_recipe_that_keeps_breaking_it_is_reported(server: RecordedLLMServer) -> None:
    server.faults.bad_recipes = 5
    result = generate_recipe(client_for(server), DishSpec("smoothie", exclude=("peanut",)), max_attempts=2)
    assert not result.ok and len(result.attempts) == 2 and len(server.requests) == 2


def test_tree_samples_in_one_request_with_n(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    samples = generate_tree_samples(client_for(server), recorded_instructions(answers), samples=5)
    assert len(server.requests) == 1 and server.requests[0]["n"] == 5
    assert [s.name for s in samples] == [f"sample {i}" for i in range(1, 6)]
    assert all(len(s.read.tree) > 0 for s in samples)


def test_a_server_ignoring_n_gets_parallel_requests(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    server.faults.ignore_n = True
    server.faults.latency = 0.3
    client = client_for(server)
    samples = generate_tree_samples(client, recorded_instructions(answers), samples=5)
    assert client.n_supported is False
    assert len(server.requests) == 5  # one with n=5 answered once, then the other four in parallel
    assert server.max_in_flight == 4  # they were in flight together
    assert sorted(r.get("seed") for r in server.requests[1:]) == [1, 2, 3, 4]
    texts = [s.answer.text for s in samples]
    assert len(set(texts)) == 5  # each seed picked its own recorded sample


def test_rate_limit_honours_retry_after(server: RecordedLLMServer) -> None:
    server.faults.rate_limit = 2
    server.faults.retry_after = 3
    sleeps = Sleeps()
    result = generate_recipe(client_for(server, sleeps=sleeps), SMOOTHIE)
    assert result.ok and sleeps.delays == [3.0, 3.0] and len(server.requests) == 3
    assert result.final.answer.attempts == 3


def test_server_errors_and_dropped_connections_back_off(server: RecordedLLMServer) -> None:
    server.faults.server_errors = 2
    server.faults.drop_connections = 1
    sleeps = Sleeps()
    result = generate_recipe(client_for(server, sleeps=sleeps, backoff_base=0.5), SMOOTHIE)
    assert result.ok and len(sleeps.delays) == 3
    ceilings = [0.5, 1.0, 2.0]  # exponential, with full jitter below each ceiling
    assert all(0 <= delay <= ceiling for delay, ceiling in zip(sleeps.delays, ceilings, strict=True))


def test_giving_up_says_why_and_never_shows_the_key(
    server: RecordedLLMServer, caplog: pytest.LogCaptureFixture
) -> None:
    server.faults.server_errors = 10
    with (
        caplog.at_level(logging.DEBUG),
        pytest.raises(LLMError, match=r"InternalServerError .* after 3 attempts") as caught,
    ):
        generate_recipe(client_for(server, max_retries=2), SMOOTHIE)
    assert SECRET not in str(caught.value) and SECRET not in caplog.text
    assert "retrying" in caplog.text


def test_truncated_answers_keep_their_complete_units(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    server.faults.truncate_trees = True
    samples = generate_tree_samples(client_for(server), recorded_instructions(answers), samples=2)
    for sample in samples:
        assert sample.answer.truncated and len(sample.read.tree) > 0
        assert sample.read.errors[-1].code == "json.truncated"


def test_prose_around_the_json(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    server.faults.prose = True
    (sample,) = generate_tree_samples(client_for(server), recorded_instructions(answers), samples=1)
    assert sample.answer.text.startswith("Sure!") and len(sample.read.tree) > 0
    assert not [e for e in sample.read.errors if e.code == "json.syntax"]


def test_an_answer_that_is_not_a_tree(server: RecordedLLMServer, kb: KnowledgeBase) -> None:
    server.faults.not_a_tree = True
    result = generate(SMOOTHIE, kb, client_for(server), samples=3)
    report = generate_report_json(result)
    assert all(s["units_read"] == 0 and "holds no list of units" in s["unreadable"][0] for s in report["tree_samples"])
    assert report["tt7"]["reachable"] is False and report["dish"]["label"] == ""


def test_a_sample_the_server_gives_up_on_is_reported(server: RecordedLLMServer, answers: RecordedAnswers) -> None:
    server.faults.ignore_n = True
    client = client_for(server, max_retries=0)
    server.faults.server_errors = 0
    samples = generate_tree_samples(client, recorded_instructions(answers), samples=3)
    assert all(s.answer.ok for s in samples)
    server.faults.server_errors = 1  # the next request fails for good
    samples = generate_tree_samples(client, STEPS, samples=2)
    failed = [s for s in samples if s.failed]
    assert len(failed) == 1 and "InternalServerError" in (failed[0].answer.error or "")
    assert failed[0].read.errors and len(next(s for s in samples if not s.failed).read.tree) > 0


def test_whole_run_then_a_cached_rerun_makes_no_request(
    answers: RecordedAnswers, kb: KnowledgeBase, tmp_path: Path
) -> None:
    cache = tmp_path / "cache"
    with RecordedLLMServer(answers) as server:
        first = generate(SMOOTHIE, kb, client_for(server, cache=cache), samples=5)
        assert len(server.requests) == 2
    with RecordedLLMServer(answers) as server:
        again = generate(SMOOTHIE, kb, client_for(server, cache=cache), samples=5)
        assert server.requests == []
    a, b = generate_report_json(first), generate_report_json(again)
    for volatile in ("timings_ms", "usage", "recipe", "tree_samples"):  # timings, and 'cached' flags
        a.pop(volatile), b.pop(volatile)
    for tree in ("tt6", "tt7"):
        a[tree].pop("search_ms"), b[tree].pop("search_ms")
    assert a == b
    assert generate_report_json(again)["tree_samples"][0]["cached"] is True
    for path in cache.rglob("*.json"):
        assert SECRET not in path.read_text()


def test_an_interrupted_run_resumes(answers: RecordedAnswers, tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    with RecordedLLMServer(answers, Faults(ignore_n=True)) as server:
        client = client_for(server, cache=cache)
        client.complete(
            [{"role": "user", "content": "FOON " + " ".join(STEPS)}], samples=2, sampling=SamplingParameters()
        )
    with RecordedLLMServer(answers, Faults(ignore_n=True)) as server:
        client = client_for(server, cache=cache)
        done = client.complete(
            [{"role": "user", "content": "FOON " + " ".join(STEPS)}], samples=5, sampling=SamplingParameters()
        )
        assert [c.cached for c in done] == [True, True, False, False, False]
        assert len(server.requests) == 3


def test_generate_writes_every_artefact(answers: RecordedAnswers, kb: KnowledgeBase, tmp_path: Path) -> None:
    with RecordedLLMServer(answers) as server:
        result = generate(SMOOTHIE, kb, client_for(server), samples=5)
    out = tmp_path / "run"
    write_generate_run(result, out, utensils=kb.utensils)
    for name in (
        "recipe.txt",
        "prompts/recipe-1.txt",
        "prompts/trees.txt",
        "raw/recipe-1.txt",
        "raw/sample-5.txt",
        "trees/tt1.json",
        "trees/tt3.txt",
        "mini_foon.json",
        "tt6.json",
        "tt7.txt",
        "report.json",
        "report.md",
        "progress_tt7.png",
        "progress_tt7.svg",
    ):
        assert (out / name).is_file(), name
    report = json.loads((out / "report.json").read_text())
    assert report["request"]["include"] == list(SMOOTHIE.include)
    assert report["usage"]["requests"] == 2 and report["usage"]["total_tokens"] > 0
    assert {"recipe", "trees", "pipeline", "total"} <= set(report["timings_ms"])
    assert report["tt7"]["cost"] <= report["tt6"]["cost"] + 1e-9
    assert SECRET not in (out / "report.json").read_text() + (out / "report.md").read_text()
