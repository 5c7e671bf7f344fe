"""Progress lines: per ingredient, the states and places it goes through and the motions applied.

They make a plan checkable at a glance (the paper evaluates task trees on them). For each ingredient,
in the order the tree first uses it, every step that takes it as an input adds (its physical states,
its location) and the motion; once it has gone into a product (``garlic butter {garlic, parsley}``),
every step that takes the product adds (no state, the product's location), and so does a step that
makes a product of the container holding it (blending the blender). A line ends where the ingredient
goes into the dish, its end product; the dish's own line has none.

The text and JSON forms follow the gold files in ``foon/progress_lines``; :func:`draw_progress_lines`
draws one row per ingredient as the paper's figure does.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from foonplan.errors import FoonFormatError
from foonplan.formats import read_json_file
from foonplan.model import FunctionalUnit, ObjectNode, TaskTree
from foonplan.names import NameNormaliser


@dataclass(frozen=True)
class ProgressStep:
    physical_state: str  # the ingredient's states, comma-separated ("" once it is inside something)
    location: str | None  # its container or holder
    motion: str
    inside: bool = False  # the step works on what holds the ingredient, not on the ingredient itself

    @property
    def label(self) -> str:
        """How pictures and text show the step: ``sliced @ cutting board``, ``in blender``."""
        if self.inside:
            return f"in {self.location}" if self.location else "in it"
        state = self.physical_state or "-"
        return f"{state} @ {self.location}" if self.location else state


@dataclass(frozen=True)
class ProgressLine:
    ingredient: str
    steps: tuple[ProgressStep, ...]
    end_product: str | None

    @property
    def states(self) -> tuple[str, ...]:
        return tuple(step.physical_state for step in self.steps)

    @property
    def locations(self) -> tuple[str | None, ...]:
        return tuple(step.location for step in self.steps)

    @property
    def motions(self) -> tuple[str, ...]:
        return tuple(step.motion for step in self.steps)


def _holder(unit: FunctionalUnit, key: str, names: NameNormaliser, utensil_keys: set[str]) -> ObjectNode | None:
    """An input of ``unit`` the ingredient has gone into, when the step works on it: a product holding
    it (``garlic butter``), or a utensil holding it when the step makes a product of its contents
    (blending ``blender {banana, milk}`` into a smoothie). A bowl the ingredient merely waits in while
    other things are poured in is no step of the ingredient's."""

    def holds(node: ObjectNode) -> bool:
        return any(names.key(i) == key for i in node.ingredients)

    makes_product = any(names.key(n.label) not in utensil_keys and holds(n) for n in unit.outputs)
    for node in unit.inputs:
        if holds(node) and (names.key(node.label) not in utensil_keys or makes_product):
            return node
    return None


def dish_labels(tree: TaskTree, utensils: Iterable[str] = (), normaliser: NameNormaliser | None = None) -> set[str]:
    """Keys of the tree's dishes: its goal when it has one (retrieved trees), else the objects marked as
    goals (the text format's category field), else the last step's outputs that are not utensils."""
    names = normaliser or NameNormaliser()
    if tree.goal is not None:
        return {names.key(tree.goal.label)}
    marked = {names.key(n.label) for u in tree.units for n in u.outputs if n.category is not None}
    if marked:
        return marked
    utensil_keys = {names.key(u) for u in utensils}
    last = tree.units[-1].outputs if tree.units else ()
    return {names.key(n.label) for n in last if names.key(n.label) not in utensil_keys}


def progress_lines(
    tree: TaskTree, *, utensils: Iterable[str] = (), normaliser: NameNormaliser | None = None
) -> list[ProgressLine]:
    """The progress line of every ingredient (non-utensil input label) of ``tree``.

    A line ends at the step that puts the ingredient into the dish (the end product); the dish's own
    line has no end product. An ingredient that never reaches the dish ends with what its last step
    makes of it.

    Examples
    --------
    >>> from foonplan.formats import parse_foon_text_string
    >>> tree = parse_foon_text_string(
    ...     "O\\ttomato\\t1\\nS\\twhole\\nS\\ton\\t[cutting board]\\nO\\tknife\\t1\\nM\\tslice\\n"
    ...     "O\\ttomato\\t1\\nS\\tsliced\\nS\\ton\\t[cutting board]\\n//\\n"
    ...     "O\\ttomato\\t1\\nS\\tsliced\\nS\\ton\\t[cutting board]\\nO\\tbowl\\t0\\nM\\tpour\\n"
    ...     "O\\tsalad\\t0\\nS\\tin\\t[bowl]\\nS\\tcontains\\t{tomato}\\n//\\n")
    >>> print(progress_lines_to_text(progress_lines(tree, utensils={"knife", "bowl"})))
    tomato: whole @ cutting board --slice--> sliced @ cutting board --pour--> salad
    """
    names = normaliser or NameNormaliser()
    utensil_keys = {names.key(u) for u in utensils}
    dishes = dish_labels(tree, utensils, names)
    order: dict[str, str] = {}
    for unit in tree.units:
        for node in unit.inputs:
            key = names.key(node.label)
            if key not in utensil_keys:
                order.setdefault(key, node.label)
    lines = []
    for key, label in order.items():
        steps: list[ProgressStep] = []
        last: FunctionalUnit | None = None
        end: str | None = None
        for unit in tree.units:
            itself = next((n for n in unit.inputs if names.key(n.label) == key), None)
            if itself is not None:
                steps.append(ProgressStep(",".join(itself.states), itself.container, unit.motion.label))
            else:
                holder = _holder(unit, key, names, utensil_keys)
                if holder is None:
                    continue
                is_utensil = names.key(holder.label) in utensil_keys
                place = holder.label if is_utensil else holder.container
                steps.append(ProgressStep("", place, unit.motion.label, inside=True))
            last = unit
            if key not in dishes:
                into_dish = [
                    n
                    for n in unit.outputs
                    if names.key(n.label) in dishes and any(names.key(i) == key for i in n.ingredients)
                ]
                if into_dish:
                    end = into_dish[0].label
                    break
        if end is None and last is not None and key not in dishes:
            products = [n for n in last.outputs if names.key(n.label) not in utensil_keys and names.key(n.label) != key]
            holding = [n for n in products if any(names.key(i) == key for i in n.ingredients)]
            chosen = holding or products
            end = chosen[0].label if chosen else None
        lines.append(ProgressLine(label, tuple(steps), end))
    return lines


def progress_lines_to_json(lines: Sequence[ProgressLine]) -> list[dict[str, Any]]:
    """The gold files' format.

    ``{"ingredient", "state": [{"physical_state", "location"}], "motion": [...], "end_product"}``.
    """
    return [
        {
            "ingredient": line.ingredient,
            "state": [
                {"physical_state": s.physical_state, "location": s.location if s.location is not None else []}
                for s in line.steps
            ],
            "motion": list(line.motions),
            "end_product": line.end_product,
        }
        for line in lines
    ]


def parse_progress_lines(path: str | Path) -> list[ProgressLine]:
    """Read a progress-line file in the gold format."""
    path = Path(path)
    data = read_json_file(path)
    lines = []
    for index, entry in enumerate(data):
        try:
            states = entry["state"]
            motions = entry["motion"]
            steps = tuple(
                ProgressStep(
                    str(s["physical_state"]),
                    s["location"] if isinstance(s["location"], str) and s["location"] else None,
                    str(m),
                )
                for s, m in zip(states, motions, strict=False)
            )
            lines.append(ProgressLine(str(entry["ingredient"]), steps, entry.get("end_product")))
        except (KeyError, TypeError) as error:
            raise FoonFormatError(
                f"progress line needs ingredient, state and motion: {error}",
                code="progress.shape",
                source=str(path),
                json_path=f"$[{index}]",
            ) from error
    return lines


def progress_lines_to_text(lines: Sequence[ProgressLine]) -> str:
    """One line per ingredient: ``state @ place --motion--> state @ place ... --motion--> product``."""
    rendered = []
    for line in lines:
        arrows = "".join(f"{step.label} --{step.motion}--> " for step in line.steps)
        path = arrows + (line.end_product or "done") if line.steps else ""
        rendered.append(f"{line.ingredient}: {path}")
    return "\n".join(rendered)


@dataclass(frozen=True)
class ProgressComparison:
    """How well ``ours`` matches ``gold``: per ingredient and per field, exact matches."""

    ingredients_gold: int
    ingredients_found: int
    exact: int
    states: int
    locations: int
    motions: int
    end_products: int
    extra_ingredients: tuple[str, ...]
    missing_ingredients: tuple[str, ...]
    mismatched: tuple[str, ...]


def compare_progress_lines(
    ours: Sequence[ProgressLine], gold: Sequence[ProgressLine], normaliser: NameNormaliser | None = None
) -> ProgressComparison:
    names = normaliser or NameNormaliser()
    mine = {names.key(line.ingredient): line for line in ours}
    counts = dict.fromkeys(("exact", "states", "locations", "motions", "end_products"), 0)
    mismatched = []
    found = 0
    for line in gold:
        other = mine.get(names.key(line.ingredient))
        if other is None:
            continue
        found += 1
        same = {
            "states": other.states == line.states,
            "locations": other.locations == line.locations,
            "motions": other.motions == line.motions,
            "end_products": (other.end_product or None) == (line.end_product or None),
        }
        for field_name, ok in same.items():
            counts[field_name] += ok
        if all(same.values()):
            counts["exact"] += 1
        else:
            mismatched.append(line.ingredient)
    gold_keys = {names.key(line.ingredient) for line in gold}
    return ProgressComparison(
        len(gold),
        found,
        counts["exact"],
        counts["states"],
        counts["locations"],
        counts["motions"],
        counts["end_products"],
        tuple(line.ingredient for line in ours if names.key(line.ingredient) not in gold_keys),
        tuple(line.ingredient for line in gold if names.key(line.ingredient) not in mine),
        tuple(mismatched),
    )


def draw_progress_lines(lines: Sequence[ProgressLine], path: str | Path, *, title: str = "") -> None:
    """One row per ingredient: boxes for (state, place), arrows labelled with motions, the product at
    the end. The format follows the file's extension (``.png``, ``.svg``, ``.pdf``)."""
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch

    rows = max(1, len(lines))
    columns = max((len(line.steps) + 1 for line in lines), default=1)
    figure = Figure(figsize=(2.3 * columns + 2.2, 0.9 * rows + 0.8))
    axes = figure.subplots()
    axes.set_xlim(-0.2, columns * 2.3 + 1.9)
    axes.set_ylim(-0.7, rows)
    axes.axis("off")
    for row, line in enumerate(lines):
        y = rows - row - 0.5
        axes.text(0, y, line.ingredient, ha="left", va="center", fontsize=9, fontweight="bold", wrap=True)
        x = 1.9
        cells = [(s.label.replace(" @ ", "\n@ "), "#fdf3c4" if s.inside else "#d8f0d8") for s in line.steps]
        cells.append((line.end_product or "done", "#f6d7a7"))
        for column, (label, colour) in enumerate(cells):
            left = x + column * 2.3
            axes.add_patch(
                FancyBboxPatch((left, y - 0.3), 1.6, 0.6, boxstyle="round,pad=0.02", facecolor=colour, edgecolor="#555")
            )
            axes.text(left + 0.8, y, _wrap(label, 22), ha="center", va="center", fontsize=6.5)
            if column < len(cells) - 1:
                axes.annotate(
                    "", xy=(left + 2.3, y), xytext=(left + 1.6, y), arrowprops={"arrowstyle": "->", "color": "#b22"}
                )
                axes.text(
                    left + 1.95, y + 0.17, _wrap(line.steps[column].motion, 12), ha="center", fontsize=6, color="#b22"
                )
    if title:
        axes.set_title(title, fontsize=10)
    figure.tight_layout()
    figure.savefig(path)


def _wrap(text: str, width: int) -> str:
    words, lines, current = text.split(), [], ""
    for word in words:
        if current and len(current) + 1 + len(word) > width:
            lines.append(current)
            current = word
        else:
            current = f"{current} {word}".strip()
    if current:
        lines.append(current)
    return "\n".join(lines) if lines else text
