"""Pictures of task trees and FOONs, drawn as the FOON papers draw them.

Objects are green circles labelled with their states (and contents, and where they are), motions are
red squares, arrows run input → motion → output. Units are laid out left to right in execution order,
each unit's inputs before it and its outputs after, so a tree reads like the recipe. PNG, SVG and PDF
come from matplotlib (no system binaries needed); ``.dot`` gives Graphviz text for those who have it.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from pathlib import Path

from foonplan.errors import FoonplanError
from foonplan.model import Foon, FunctionalUnit, ObjectNode, TaskTree

OBJECT_COLOUR = "#b7e4b7"
MOTION_COLOUR = "#f4a6a6"
#: Larger graphs make unreadable pictures; render a task tree or a sub-graph instead.
MAX_UNITS = 150


def _object_label(node: ObjectNode, width: int = 14) -> str:
    lines = textwrap.wrap(node.label, width) or [node.label]
    if node.states:
        lines += textwrap.wrap("(" + ", ".join(node.states) + ")", width)
    if node.ingredients:
        shown = ", ".join(node.ingredients[:4]) + (
            f" +{len(node.ingredients) - 4}" if len(node.ingredients) > 4 else ""
        )
        lines += textwrap.wrap("{" + shown + "}", width)
    if node.container:
        lines += textwrap.wrap(f"in {node.container}", width)
    return "\n".join(lines[:6])


def _units(graph: TaskTree | Foon | Sequence[FunctionalUnit]) -> list[FunctionalUnit]:
    units = list(graph.units) if isinstance(graph, TaskTree | Foon) else list(graph)
    if len(units) > MAX_UNITS:
        raise FoonplanError(f"{len(units)} units are too many for one picture (at most {MAX_UNITS}): draw a task tree")
    return units


def _layout(
    units: list[FunctionalUnit],
) -> tuple[dict[str, tuple[float, float]], dict[str, ObjectNode], list[tuple[str, str]]]:
    """Positions: unit i at column 2i+1; an object in the column after the unit that first makes it
    (before its first consumer when nothing makes it); rows spread within each column."""
    objects: dict[ObjectNode, str] = {}
    column: dict[str, int] = {}
    edges: list[tuple[str, str]] = []
    for index, unit in enumerate(units):
        motion = f"m{index}"
        column[motion] = 2 * index + 1
        for node in unit.inputs:
            key = objects.setdefault(node, f"o{len(objects)}")
            column.setdefault(key, 2 * index)
            edges.append((key, motion))
        for node in unit.outputs:
            key = objects.setdefault(node, f"o{len(objects)}")
            column.setdefault(key, 2 * index + 2)
            edges.append((motion, key))
    by_column: dict[int, list[str]] = {}
    for key, col in column.items():
        by_column.setdefault(col, []).append(key)
    positions: dict[str, tuple[float, float]] = {}
    for col, keys in by_column.items():
        for row, key in enumerate(keys):
            positions[key] = (col * 1.6, -(row - (len(keys) - 1) / 2) * 1.5)
    return positions, {key: node for node, key in objects.items()}, edges


def draw_task_tree(graph: TaskTree | Foon | Sequence[FunctionalUnit], path: str | Path, *, title: str = "") -> None:
    """Draw units to ``path`` (``.png``, ``.svg`` or ``.pdf``)."""
    import networkx as nx
    from matplotlib.figure import Figure

    units = _units(graph)
    positions, objects, edges = _layout(units)
    network = nx.DiGraph()
    network.add_nodes_from(positions)
    network.add_edges_from(edges)
    columns = max((x for x, _ in positions.values()), default=0) / 1.6 + 1
    rows = max((sum(1 for p in positions.values() if p[0] == x) for x, _ in positions.values()), default=1)
    figure = Figure(figsize=(max(6.0, 1.45 * columns), max(3.0, 1.35 * rows + 1)))
    axes = figure.subplots()
    motions = [k for k in positions if k.startswith("m")]
    nodes = [k for k in positions if k.startswith("o")]
    nx.draw_networkx_edges(network, positions, ax=axes, arrows=True, arrowsize=10, edge_color="#666", node_size=2100)
    nx.draw_networkx_nodes(
        network,
        positions,
        nodelist=nodes,
        node_shape="o",
        node_color=OBJECT_COLOUR,
        edgecolors="#2e7d32",
        node_size=2100,
        ax=axes,
    )
    nx.draw_networkx_nodes(
        network,
        positions,
        nodelist=motions,
        node_shape="s",
        node_color=MOTION_COLOUR,
        edgecolors="#b71c1c",
        node_size=1100,
        ax=axes,
    )
    labels = {k: _object_label(objects[k]) for k in nodes}
    labels.update({f"m{i}": "\n".join(textwrap.wrap(u.motion.label, 10)) for i, u in enumerate(units)})
    nx.draw_networkx_labels(network, positions, labels={k: labels[k] for k in nodes}, font_size=5.5, ax=axes)
    nx.draw_networkx_labels(
        network, positions, labels={k: labels[k] for k in motions}, font_size=6, font_weight="bold", ax=axes
    )
    axes.set_axis_off()
    if title:
        axes.set_title(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(path, dpi=150)


def _dot_text(value: str) -> str:
    return value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def task_tree_to_dot(graph: TaskTree | Foon | Sequence[FunctionalUnit], *, title: str = "") -> str:
    """Graphviz DOT text: circles for objects, boxes for motions, left to right in execution order.

    Examples
    --------
    >>> from foonplan.model import Motion
    >>> unit = FunctionalUnit((ObjectNode("egg", ("whole",)),), Motion("crack"), (ObjectNode("egg", ("cracked",)),))
    >>> print(task_tree_to_dot([unit]).splitlines()[3])
      o0 [shape=circle, style=filled, fillcolor="#b7e4b7", label="egg\\n(whole)"];
    """
    units = _units(graph)
    _, objects, edges = _layout(units)
    lines = ["digraph foon {", "  rankdir=LR;", f'  label="{_dot_text(title)}";' if title else '  label="";']
    circle = f'shape=circle, style=filled, fillcolor="{OBJECT_COLOUR}"'
    box = f'shape=box, style=filled, fillcolor="{MOTION_COLOUR}"'
    for key, node in objects.items():
        lines.append(f'  {key} [{circle}, label="{_dot_text(_object_label(node))}"];')
    for index, unit in enumerate(units):
        lines.append(f'  m{index} [{box}, label="{_dot_text(unit.motion.label)}"];')
    lines += [f"  {a} -> {b};" for a, b in edges]
    lines.append("}")
    return "\n".join(lines) + "\n"


#: Picture formats by file extension.
RENDERERS = {".png": "matplotlib", ".svg": "matplotlib", ".pdf": "matplotlib", ".dot": "dot"}


def render(graph: TaskTree | Foon | Iterable[FunctionalUnit], path: str | Path, *, title: str = "") -> None:
    """Draw or write ``graph`` to ``path``, the format chosen by the extension (see :data:`RENDERERS`)."""
    target = Path(path)
    kind = RENDERERS.get(target.suffix.lower())
    if kind is None:
        raise FoonplanError(
            f"cannot render to {target.suffix or 'a file without extension'}; use {', '.join(RENDERERS)}"
        )
    units = graph if isinstance(graph, TaskTree | Foon) else list(graph)
    if kind == "dot":
        target.write_text(task_tree_to_dot(units, title=title), encoding="utf-8")
    else:
        draw_task_tree(units, target, title=title)
