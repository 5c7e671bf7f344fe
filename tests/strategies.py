"""Hypothesis strategies for random models, shared by the property tests."""

from __future__ import annotations

from hypothesis import strategies as st

from foonplan.model import FunctionalUnit, Motion, ObjectNode, TaskTree, TextState
from foonplan.model.objects import LINE_BREAKS

_NAME_CHARS = st.characters(blacklist_categories=("Cs", "Cc"), blacklist_characters="".join(LINE_BREAKS) + "\t[]{}")


def names(extra_forbidden: str = "") -> st.SearchStrategy[str]:
    chars = _NAME_CHARS
    if extra_forbidden:
        chars = st.characters(
            blacklist_categories=("Cs", "Cc"),
            blacklist_characters="".join(LINE_BREAKS) + "\t[]{}" + extra_forbidden,
        )
    return st.text(chars, min_size=1, max_size=10).map(str.strip).filter(bool)


labels = st.one_of(names(), st.sampled_from(["tomato", "cutting board", "bowl", "knife", "olive oil"]))
ingredient_names = names(",")
text_states = st.one_of(
    st.builds(TextState, names()),
    st.builds(TextState, names(), relative=labels),
    st.builds(TextState, names(), ingredients=st.lists(ingredient_names, min_size=1, max_size=3).map(tuple)),
)


@st.composite
def object_nodes(draw: st.DrawFn) -> ObjectNode:
    in_motion = draw(st.booleans())
    category = draw(st.none() | st.integers(min_value=0, max_value=40))
    if draw(st.booleans()):
        lines = tuple(draw(st.lists(text_states, max_size=4)))
        return ObjectNode.from_text_states(draw(labels), lines, in_motion=in_motion, category=category)
    return ObjectNode(
        draw(labels),
        states=tuple(draw(st.lists(names(), max_size=3))),
        ingredients=tuple(draw(st.lists(ingredient_names, max_size=3))),
        container=draw(st.none() | labels),
        in_motion=in_motion,
        category=category,
    )


times = st.none() | st.text(
    st.characters(blacklist_categories=("Cs", "Cc"), blacklist_characters="".join(LINE_BREAKS) + "\t<>"),
    min_size=1,
    max_size=12,
).map(str.strip).filter(bool)

units = st.builds(
    FunctionalUnit,
    st.lists(object_nodes(), min_size=1, max_size=4).map(tuple),
    st.builds(Motion, names(), time=times),
    st.lists(object_nodes(), min_size=1, max_size=3).map(tuple),
)

comments = st.lists(
    st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="".join(LINE_BREAKS)), max_size=20),
    max_size=2,
).map(tuple)

trees = st.builds(TaskTree, st.lists(units, max_size=5).map(tuple), comments=comments)
