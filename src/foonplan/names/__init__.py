"""Name normalisation: the one place that decides when two labels name the same thing.

Used wherever labels are compared (merging, consolidation, goal matching); the model itself compares
labels exactly.
"""

from foonplan.names.normalise import (
    AliasTable,
    NameNormaliser,
    Vocabulary,
    load_alias_file,
    parse_alias_string,
    state_key,
)

__all__ = ["AliasTable", "NameNormaliser", "Vocabulary", "load_alias_file", "parse_alias_string", "state_key"]
