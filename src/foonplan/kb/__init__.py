"""The knowledge base: locating the data, loading the universal FOON (cached), fetching the data."""

from foonplan.kb.consistency import (
    RecipeComparison,
    UnitDifference,
    compare_recipe_formats,
    compare_subgraph_formats,
)
from foonplan.kb.fetch import ARCHIVE_LAYOUT, DEFAULT_ARCHIVE_URL, FetchReport, fetch_foon_data
from foonplan.kb.layout import (
    DATA_ENV,
    DataLayout,
    default_cache_dir,
    default_data_dir,
    how_to_get_data,
    resolve_data_dir,
)
from foonplan.kb.loader import (
    DishCategory,
    KnowledgeBase,
    KnowledgeBaseStats,
    Transitions,
    load_knowledge_base,
)

__all__ = [
    "ARCHIVE_LAYOUT",
    "DATA_ENV",
    "DEFAULT_ARCHIVE_URL",
    "DataLayout",
    "DishCategory",
    "FetchReport",
    "KnowledgeBase",
    "KnowledgeBaseStats",
    "RecipeComparison",
    "Transitions",
    "UnitDifference",
    "compare_recipe_formats",
    "compare_subgraph_formats",
    "default_cache_dir",
    "default_data_dir",
    "fetch_foon_data",
    "how_to_get_data",
    "load_knowledge_base",
    "resolve_data_dir",
]
