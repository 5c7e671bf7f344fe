"""Cold and warm load time of the universal FOON (run on demand: `make bench` or python bench/load_kb.py).

Cold = parse all 111 subgraphs and build the graph (a fresh, empty cache directory each time);
warm = the same call once the cache exists (hash the inputs, unpickle). Both in this process, so the
ratio is what matters on a noisy machine.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from foonplan.kb import load_knowledge_base, resolve_data_dir


def timed(action: object) -> float:
    started = time.perf_counter()
    action()  # type: ignore[operator]
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--data", type=Path, default=None)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--format", choices=["txt", "json"], default="txt")
    args = parser.parse_args()
    data = resolve_data_dir(args.data)
    cold, warm = [], []
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as cache:
            cold.append(timed(lambda: load_knowledge_base(data, subgraph_format=args.format, cache_dir=cache)))
            warm.append(timed(lambda: load_knowledge_base(data, subgraph_format=args.format, cache_dir=cache)))
    kb = load_knowledge_base(data, subgraph_format=args.format)
    stats = kb.stats()
    print(f"universal FOON from {args.format}: {stats.recipes} recipes, {stats.units} units, {stats.objects} objects")
    print(f"cold load: median {statistics.median(cold) * 1000:7.1f} ms  (min {min(cold) * 1000:.1f})")
    print(f"warm load: median {statistics.median(warm) * 1000:7.1f} ms  (min {min(warm) * 1000:.1f})")
    print(f"warm / cold: {statistics.median(warm) / statistics.median(cold):.3f}")


if __name__ == "__main__":
    main()
