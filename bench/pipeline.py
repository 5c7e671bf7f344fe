"""Wall time of `generate` against a server with a fixed latency L per call (run on demand).

    python bench/pipeline.py [--data D] [--latencies 0.2 1.0]

For each L, three ways of sampling the N = 5 task trees: one request with n=5 (servers that honour
n), five parallel requests (servers that ignore n: llama.cpp, Ollama), and five requests one after
another (what the paper's pipeline did), for reference. Printed: the whole generate time, the tree
stage alone, and the tree stage over L (target: at most 1.3 for the concurrent ways).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from foonplan.kb import load_knowledge_base, resolve_data_dir
from foonplan.llm import DishSpec, Faults, LLMSettings, OpenAIChatClient, RecordedAnswers, RecordedLLMServer
from foonplan.pipeline import generate

REQUEST = DishSpec("smoothie", include=("spinach", "apple", "banana", "milk"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=None)
    parser.add_argument("--latencies", type=float, nargs="*", default=[0.2, 1.0])
    args = parser.parse_args()
    root = resolve_data_dir(args.data)
    kb = load_knowledge_base(root)
    answers = RecordedAnswers.from_data_dir(root)
    ways = {
        "one request, n=5": {"use_n": True},
        "5 parallel requests": {"use_n": False},
        "5 requests in a row": {"use_n": False, "max_parallel": 1},
    }
    print(f"{'L':>5}  {'sampling':<22} {'generate':>9} {'trees':>8} {'trees/L':>8} {'requests':>9}")
    for latency in args.latencies:
        for name, options in ways.items():
            with RecordedLLMServer(answers, Faults(latency=latency)) as server:
                client = OpenAIChatClient(LLMSettings(model="recorded", base_url=server.url, **options))  # type: ignore[arg-type]
                result = generate(REQUEST, kb, client, samples=5)
                requests = len(server.requests)
            trees = result.timings["trees"]
            print(
                f"{latency:5.2f}  {name:<22} {result.timings['total']:8.2f}s {trees:7.2f}s "
                f"{trees / latency:8.2f} {requests:9d}"
            )


if __name__ == "__main__":
    main()
