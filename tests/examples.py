"""A registry of small example recipes, with what each is expected to give, shared by all test modules.

Each example is a FOON text subgraph written for the tests (not copied from the data) plus the facts a
test may check about it. Later features add expectations here rather than writing their own fixtures.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from foonplan.formats import parse_foon_text_string
from foonplan.model import TaskTree


@dataclass(frozen=True)
class Example:
    name: str
    text: str
    units: int
    dish: str
    motions: tuple[str, ...]
    notes: str = ""
    extra: dict[str, object] = field(default_factory=dict)

    def tree(self) -> TaskTree:
        return parse_foon_text_string(self.text, source=f"{self.name}.txt")


SLICED_TOMATO = Example(
    name="sliced_tomato",
    text="""# Source:\ttest fixture
//
O\ttomato\t1
S\twhole
O\tcutting board\t0
S\tempty
M\tpick-and-place\t<0:01-0:03>
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
O\tcutting board\t0
S\tcontains\t{tomato}
//
O\ttomato\t0
S\twhole
S\ton\t[cutting board]
O\tknife\t1
M\tslice\t<0:04-0:10>
O\ttomato\t0\t15
S\tsliced
S\ton\t[cutting board]
//
""",
    units=2,
    dish="tomato",
    motions=("pick-and-place", "slice"),
)

CUCUMBER_SALAD = Example(
    name="cucumber_salad",
    text="""//
O\tcucumber\t1
S\twhole
O\tknife\t1
M\tdice\t<Assumed>
O\tcucumber\t1
S\tdiced
//
O\tcucumber\t1
S\tdiced
O\tbowl\t0
S\tempty
M\tpour\t<0:20-0:22>
O\tbowl\t0
S\tcontains\t{cucumber}
O\tcucumber\t1
S\tdiced
S\tin\t[bowl]
//
O\tbottle\t1
S\tcontains\t{olive oil}
O\tolive oil\t1
S\tliquid
S\tin\t[bottle]
O\tbowl\t0
S\tcontains\t{cucumber}
M\tpour\t<0:23-0:25>
O\tbowl\t0
S\tcontains\t{cucumber,olive oil}
O\tolive oil\t1
S\tliquid
S\tin\t[bowl]
//
O\tbowl\t0
S\tcontains\t{cucumber,olive oil}
O\tspoon\t1
M\tmix\t<0:26-0:40>
O\tsalad\t0\t15
S\tmixed
S\tcontains\t{cucumber,olive oil}
S\tin\t[bowl]
//
""",
    units=4,
    dish="salad",
    motions=("dice", "pour", "pour", "mix"),
)

# The FOON_API dialect: numeric ids, time stamps as two fields.
FOON_API_OMELETTE = Example(
    name="foon_api_omelette",
    text="""//
O12\tegg\t1
S3\twhole
O40\tbowl\t0
S5\tempty
M7\tcrack\t0:10\t0:14
O40\tbowl\t0
S6\tcontains\t{egg}
O12\tegg\t0
S8\tcracked
S9\tin\t[bowl]
//
O12\tegg\t0
S8\tcracked
S9\tin\t[bowl]
O2\twhisk\t1
M3\twhisk\t0:15\t0:30
O12\tegg\t0
S10\tbeaten
S9\tin\t[bowl]
//
""",
    units=2,
    dish="egg",
    motions=("crack", "whisk"),
)

# The bare dialect: no motion flags.
BARE_TOAST = Example(
    name="bare_toast",
    text="""//
O\tbread
S\tsliced
O\ttoaster
S\toff
M\tinsert
O\ttoaster
S\toff
S\tcontains\t{bread}
O\tbread
S\tsliced
S\tin\t[toaster]
//
O\ttoaster
S\toff
S\tcontains\t{bread}
M\ttoast
O\tbread
S\ttoasted
//
""",
    units=2,
    dish="bread",
    motions=("insert", "toast"),
)

EXAMPLES: dict[str, Example] = {
    example.name: example for example in (SLICED_TOMATO, CUCUMBER_SALAD, FOON_API_OMELETTE, BARE_TOAST)
}
