"""PDDL-safe names for labels, states and actions, mapped both ways."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

#: Words PDDL (and the planners behind unified-planning) reserve; a name equal to one gets a suffix.
RESERVED = frozenset(
    {
        "and",
        "or",
        "not",
        "imply",
        "exists",
        "forall",
        "when",
        "either",
        "object",
        "number",
        "define",
        "domain",
        "problem",
        "requirements",
        "types",
        "constants",
        "predicates",
        "functions",
        "action",
        "parameters",
        "precondition",
        "effect",
        "init",
        "goal",
        "objects",
        "increase",
        "decrease",
        "assign",
        "at",
        "over",
        "start",
        "end",
        "all",
        "total-cost",
        "minimize",
        "maximize",
        "preference",
        "is",
    }
)
_BAD = re.compile(r"[^a-z0-9_]+")


def sanitise(text: str) -> str:
    """A PDDL name for ``text``: lower case letters, digits and ``_``, starting with a letter, not reserved.

    Examples
    --------
    >>> [sanitise(t) for t in ["Cutting Board", "pick-and-place", "1/2 cup", "and", "crème brûlée", ""]]
    ['cutting_board', 'pick_and_place', 'n1_2_cup', 'and_', 'cr_me_br_l_e', 'x']
    """
    name = _BAD.sub("_", text.lower()).strip("_")
    if not name:
        return "x"
    if not name[0].isalpha():
        name = f"n{name}"
    return f"{name}_" if name in RESERVED else name


@dataclass
class NameMap:
    """Distinct PDDL names for distinct texts (``bowl`` and ``Bowl!`` get ``bowl`` and ``bowl_2``)."""

    forward: dict[str, str] = field(default_factory=dict)
    backward: dict[str, str] = field(default_factory=dict)

    def __call__(self, text: str) -> str:
        known = self.forward.get(text)
        if known is not None:
            return known
        base = sanitise(text)
        name, n = base, 1
        while name in self.backward:
            n += 1
            name = f"{base}_{n}"
        self.forward[text] = name
        self.backward[name] = text
        return name

    def original(self, name: str) -> str:
        return self.backward[name]
