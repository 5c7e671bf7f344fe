"""``foonplan data fetch``: download the public FOON material and lay it out as a data directory.

The material is the MIT-licensed repository ``sadman3/consolidating-task-trees`` (the authors' code and
data of "From Cooking Recipes to Robot Task Trees"), fetched as GitHub's zip archive. Its folders are
mapped onto foonplan's data layout by :data:`ARCHIVE_LAYOUT`; archive files no rule maps are counted
in the report, not copied.
"""

from __future__ import annotations

import fnmatch
import hashlib
import http.client
import json
import logging
import shutil
import tempfile
import time
import urllib.error
import urllib.request
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from foonplan import __version__
from foonplan.errors import DataFetchError
from foonplan.kb.layout import DataLayout, default_data_dir

logger = logging.getLogger(__name__)

DEFAULT_ARCHIVE_URL = "https://github.com/sadman3/consolidating-task-trees/archive/refs/heads/main.zip"

#: Archive path (below the archive's top folder; ``*`` matches one path component) → data-dir path.
#: ``{name}`` is the file name and ``{parent}`` the name of its folder.
ARCHIVE_LAYOUT: dict[str, str] = {
    "foon_subgraphs/TXT/*.txt": "foon/subgraphs/txt/{name}",
    "foon_subgraphs/JSON/*.json": "foon/subgraphs/json/{name}",
    "graph_merger/transition_model/physical_state_transitions.json": "foon/transitions/physical_state.json",
    "graph_merger/transition_model/location_transitions.json": "foon/transitions/location.json",
    "graph_merger/transition_model/motion_transitions.json": "foon/transitions/motion.json",
    "graph_search/motion_cost.json": "foon/motion_cost.json",
    "LLM/finetuning_dataset.jsonl": "llm_recorded/finetuning_dataset.jsonl",
    "LLM/recipe_generation/prompts.json": "llm_recorded/recipe_prompts.json",
    "LLM/recipe_generation/responses.json": "llm_recorded/recipe_responses.json",
    "LLM/task_tree_generation/generated_trees/*/*.json": "llm_recorded/task_trees/{parent}/{name}",
    "LICENSE": "LICENSE-consolidating-task-trees.txt",
}

MANIFEST_NAME = "FETCHED.json"

Progress = Callable[[int, int | None], None]


@dataclass(frozen=True)
class FetchReport:
    destination: Path
    url: str
    sha256: str
    bytes: int
    files: int
    unmapped: int
    seconds: float


def _matches(pattern: str, path: PurePosixPath) -> bool:
    parts = PurePosixPath(pattern).parts
    return len(parts) == len(path.parts) and all(
        fnmatch.fnmatchcase(part, rule) for part, rule in zip(path.parts, parts, strict=True)
    )


def destination_for(archive_path: str) -> str | None:
    """Where an archive member goes in the data directory, or None when no rule maps it.

    Examples
    --------
    >>> destination_for("consolidating-task-trees-main/foon_subgraphs/TXT/0001-whipped_cream.txt")
    'foon/subgraphs/txt/0001-whipped_cream.txt'
    >>> destination_for("consolidating-task-trees-main/README.md") is None
    True
    """
    member = PurePosixPath(archive_path)
    if len(member.parts) < 2:
        return None
    inner = PurePosixPath(*member.parts[1:])  # below the archive's top folder
    for pattern, template in ARCHIVE_LAYOUT.items():
        if _matches(pattern, inner):
            target = template.format(name=inner.name, parent=inner.parent.name)
            if ".." in PurePosixPath(target).parts or target.startswith("/"):
                return None
            return target
    return None


def _download(url: str, into: Path, timeout: float, progress: Progress | None) -> tuple[str, int]:
    request = urllib.request.Request(url, headers={"User-Agent": f"foonplan/{__version__}"})
    digest = hashlib.sha256()
    received = 0
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response, into.open("wb") as out:
            length = response.headers.get("Content-Length")
            total = int(length) if length and length.isdigit() else None
            while chunk := response.read(1 << 16):
                out.write(chunk)
                digest.update(chunk)
                received += len(chunk)
                if progress is not None:
                    progress(received, total)
    except urllib.error.HTTPError as error:
        raise DataFetchError(f"download of {url} failed: HTTP {error.code} {error.reason}") from error
    except (urllib.error.URLError, http.client.HTTPException, OSError) as error:
        reason = getattr(error, "reason", error)
        raise DataFetchError(f"download of {url} failed: {reason}") from error
    if total is not None and received != total:
        raise DataFetchError(f"download of {url} is incomplete: got {received} of {total} bytes")
    return digest.hexdigest(), received


def fetch_foon_data(
    destination: str | Path | None = None,
    *,
    url: str = DEFAULT_ARCHIVE_URL,
    sha256: str | None = None,
    timeout: float = 60.0,
    progress: Progress | None = None,
) -> FetchReport:
    """Download the FOON archive and install it as a data directory at ``destination``.

    Integrity checks: the byte count against ``Content-Length``, the SHA-256 against ``sha256`` when
    given, every member's CRC, and the result must hold FOON subgraphs. Nothing is replaced until all
    checks pass; an existing data directory is swapped out only at the end.

    Parameters
    ----------
    destination
        The data directory to create (default: the user data dir, where foonplan looks last).
    url
        The zip archive (default: GitHub's archive of the repository's main branch).
    sha256
        Expected SHA-256 of the archive, hex; a mismatch fails the fetch.
    progress
        Called with (bytes received, total bytes or None) while downloading.
    """
    started = time.perf_counter()
    target = Path(destination) if destination is not None else default_data_dir()
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".foonplan-fetch-", dir=target.parent) as scratch:
        archive = Path(scratch) / "archive.zip"
        digest, size = _download(url, archive, timeout, progress)
        if sha256 is not None and digest.lower() != sha256.lower():
            raise DataFetchError(f"archive from {url} has SHA-256 {digest}, expected {sha256}")
        staging = Path(scratch) / "data"
        files, unmapped = _unpack(archive, staging, url)
        if not DataLayout(staging).has_subgraphs():
            raise DataFetchError(
                f"the archive from {url} holds no FOON subgraphs where expected "
                f"({', '.join(p for p in ARCHIVE_LAYOUT if 'subgraphs' in p)})"
            )
        manifest = {
            "url": url,
            "sha256": digest,
            "bytes": size,
            "files": files,
            "fetched_by": f"foonplan {__version__}",
            "fetched_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "license": "MIT (see LICENSE-consolidating-task-trees.txt)",
        }
        (staging / MANIFEST_NAME).write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
        _swap_into_place(staging, target)
    logger.info("fetched %d files (%d bytes) into %s", files, size, target)
    return FetchReport(target, url, digest, size, files, unmapped, time.perf_counter() - started)


def _unpack(archive: Path, staging: Path, url: str) -> tuple[int, int]:
    try:
        with zipfile.ZipFile(archive) as bundle:
            broken = bundle.testzip()
            if broken is not None:
                raise DataFetchError(f"archive from {url} is corrupt: bad CRC for {broken}")
            files = unmapped = 0
            for member in bundle.infolist():
                if member.is_dir():
                    continue
                relative = destination_for(member.filename)
                if relative is None:
                    unmapped += 1
                    continue
                out = staging / relative
                out.parent.mkdir(parents=True, exist_ok=True)
                with bundle.open(member) as source, out.open("wb") as sink:
                    shutil.copyfileobj(source, sink)
                files += 1
    except zipfile.BadZipFile as error:
        raise DataFetchError(f"archive from {url} is not a valid zip file: {error}") from error
    return files, unmapped


def _swap_into_place(staging: Path, target: Path) -> None:
    previous = target.with_name(f".{target.name}.previous")
    if previous.exists():
        shutil.rmtree(previous)
    if target.exists():
        target.rename(previous)
    staging.rename(target)
    if previous.exists():
        shutil.rmtree(previous)
