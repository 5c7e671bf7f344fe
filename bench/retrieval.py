"""Retrieval speed on the universal FOON and on FOON-like synthetic graphs (run on demand).

    python bench/retrieval.py [--data D] [--sizes 1000 10000 100000 1000000] [--goals 20]

For each graph: the time to compile it for search (once per graph, kitchen and robot: linear), then per
retrieval of a dish (exact cheapest tree, and the greedy baseline): median, 90th percentile and max.
The growth line compares each size with the previous one.
"""

from __future__ import annotations

import argparse
import gc
import random
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from foonplan.kb import load_knowledge_base, resolve_data_dir
from foonplan.search import (
    CostModel,
    compile_search_graph,
    recipe_kitchen,
    retrieve_cheapest_tree,
    retrieve_greedy_tree,
)
from synthetic import synthetic_foon


def summary(times: list[float]) -> str:
    ordered = sorted(times)
    p90 = ordered[min(len(ordered) - 1, int(0.9 * len(ordered)))]
    median = statistics.median(ordered)
    return f"median {median * 1000:8.2f} ms  p90 {p90 * 1000:8.2f} ms  max {ordered[-1] * 1000:8.2f} ms"


def decisions(expansions: list[int]) -> str:
    return f"(decisions: median {statistics.median(expansions):.0f}, max {max(expansions)})"


def measure(graph, goals):  # type: ignore[no-untyped-def]
    exact, greedy, expansions = [], [], []
    for goal in goals:
        started = time.perf_counter()
        result = retrieve_cheapest_tree(graph, goal)
        exact.append(time.perf_counter() - started)
        assert result.reachable and result.proven_optimal
        expansions.append(result.stats.expansions)
        started = time.perf_counter()
        retrieve_greedy_tree(graph, goal)
        greedy.append(time.perf_counter() - started)
    return exact, greedy, expansions


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=None)
    parser.add_argument("--sizes", type=int, nargs="*", default=[1_000, 10_000, 100_000, 1_000_000])
    parser.add_argument("--goals", type=int, default=20)
    args = parser.parse_args()

    kb = load_knowledge_base(resolve_data_dir(args.data))
    started = time.perf_counter()
    graph = compile_search_graph(
        kb.foon, recipe_kitchen(kb.recipes.values(), kb.utensils), CostModel(kb.motion_costs, name="data")
    )
    compile_time = time.perf_counter() - started
    dishes = list(kb.dish_goals().values())
    print(f"universal FOON: {len(kb.foon)} units, {len(dishes)} dishes; compile {compile_time * 1000:.1f} ms")
    for run in ("first pass", "second pass"):  # the second pass reuses what the graph caches per object
        exact, greedy, expansions = measure(graph, dishes)
        print(f"  {run}:")
        print(f"    exact cheapest: {summary(exact)}  {decisions(expansions)}")
        print(f"    greedy:         {summary(greedy)}")

    previous: tuple[int, float, float] | None = None
    for size in args.sizes:
        gc.collect()
        started = time.perf_counter()
        synthetic = synthetic_foon(size, seed=size)
        built = time.perf_counter() - started
        started = time.perf_counter()
        graph = compile_search_graph(synthetic.foon, synthetic.kitchen, synthetic.costs)
        compiled = time.perf_counter() - started
        goals = random.Random(size).sample(synthetic.dishes, min(args.goals, len(synthetic.dishes)))
        exact, greedy, expansions = measure(graph, goals)
        median = statistics.median(exact)
        print(
            f"synthetic {len(synthetic.foon):>9,} units: built {built:6.2f} s, "
            f"compile {compiled:6.2f} s, compile + one retrieval {compiled + median:6.2f} s"
        )
        print(f"  exact cheapest: {summary(exact)}  {decisions(expansions)}")
        print(f"  greedy:         {summary(greedy)}")
        if previous is not None:
            grow = len(synthetic.foon) / previous[0]
            print(
                f"  growth x{grow:.0f} units: compile x{compiled / previous[1]:.1f}, "
                f"median retrieval x{median / previous[2]:.2f}"
            )
        previous = (len(synthetic.foon), compiled, median)
        del synthetic, graph


if __name__ == "__main__":
    main()
