"""foonplan: from a meal request to a robot task tree that is correct and cheap to execute.

The package follows the pipeline: :mod:`foonplan.model` (FOON data model), :mod:`foonplan.formats`
(readers and writers), :mod:`foonplan.names` (name normalisation), :mod:`foonplan.kb` (the knowledge
base). See the README for the whole pipeline.
"""

__version__ = "0.1.0"
