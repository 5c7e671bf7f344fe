"""Pictures of task trees: PNG, SVG and DOT."""

from __future__ import annotations

from pathlib import Path

import pytest

from examples import CUCUMBER_SALAD
from foonplan.errors import FoonplanError
from foonplan.model import FunctionalUnit, Motion, ObjectNode
from foonplan.render import MAX_UNITS, render, task_tree_to_dot


def test_png_svg_and_dot(tmp_path: Path) -> None:
    tree = CUCUMBER_SALAD.tree()
    for suffix in ("png", "svg", "dot"):
        render(tree, tmp_path / f"tree.{suffix}", title="cucumber salad")
    assert (tmp_path / "tree.png").read_bytes()[:4] == b"\x89PNG"
    svg = (tmp_path / "tree.svg").read_text()
    assert "<svg" in svg and "cucumber" in svg and "mix" in svg
    dot = (tmp_path / "tree.dot").read_text()
    assert dot.startswith("digraph foon {") and dot.count("shape=box") == 4 and "shape=circle" in dot
    assert 'label="cucumber salad"' in dot


def test_shared_objects_are_drawn_once() -> None:
    dot = task_tree_to_dot(CUCUMBER_SALAD.tree())
    # 'cucumber (diced)' is the output of the dice and an input of the pour: one circle, two arrows.
    circles = [line for line in dot.splitlines() if "shape=circle" in line and 'label="cucumber\\n(diced)"' in line]
    assert len(circles) == 1
    key = circles[0].split()[0]
    assert f"m0 -> {key};" in dot and f"{key} -> m1;" in dot


def test_unknown_format_and_too_big(tmp_path: Path) -> None:
    with pytest.raises(FoonplanError, match=r"cannot render to \.gif"):
        render(CUCUMBER_SALAD.tree(), tmp_path / "x.gif")
    units = [
        FunctionalUnit((ObjectNode(f"a{i}"),), Motion("stir"), (ObjectNode(f"a{i + 1}"),)) for i in range(MAX_UNITS + 1)
    ]
    with pytest.raises(FoonplanError, match="too many for one picture"):
        render(units, tmp_path / "x.png")


def test_drawing_leaves_the_callers_matplotlib_backend_alone(tmp_path: Path) -> None:
    import matplotlib

    from foonplan.progress import draw_progress_lines, progress_lines

    before = matplotlib.get_backend()
    matplotlib.use("svg")  # a caller's choice (a notebook's inline backend, say) must survive our pictures
    try:
        tree = CUCUMBER_SALAD.tree()
        render(tree, tmp_path / "tree.png")
        draw_progress_lines(progress_lines(tree, utensils={"knife", "bowl", "cutting board"}), tmp_path / "p.png")
        assert matplotlib.get_backend() == "svg"
        assert (tmp_path / "tree.png").read_bytes()[:4] == b"\x89PNG"
        assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    finally:
        matplotlib.use(before)
