"""From task tree to robot plan: PDDL at object and primitive level, and planner checks."""

from foonplan.pddl.compile import (
    LEVELS,
    PRIMITIVES,
    CompiledTask,
    compile_object_level,
    compile_primitive_level,
    facts_of,
    unit_effects,
)
from foonplan.pddl.names import NameMap, sanitise
from foonplan.pddl.planning import (
    PLANNERS,
    OrderCheck,
    PlanCheck,
    PlanStep,
    available_planners,
    check_order,
    read_pddl,
    solve,
    write_pddl,
)

__all__ = [
    "LEVELS",
    "PLANNERS",
    "PRIMITIVES",
    "CompiledTask",
    "NameMap",
    "OrderCheck",
    "PlanCheck",
    "PlanStep",
    "available_planners",
    "check_order",
    "compile_object_level",
    "compile_primitive_level",
    "facts_of",
    "read_pddl",
    "sanitise",
    "solve",
    "unit_effects",
    "write_pddl",
]
