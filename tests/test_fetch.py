"""``data fetch`` against a local HTTP server serving archives built here."""

from __future__ import annotations

import hashlib
import http.server
import io
import json
import threading
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from typer.testing import CliRunner

from examples import CUCUMBER_SALAD, SLICED_TOMATO
from foonplan.cli import app
from foonplan.errors import DataFetchError
from foonplan.formats import foon_json_to_string
from foonplan.kb import fetch_foon_data, load_knowledge_base

TOP = "consolidating-task-trees-main"


def build_archive() -> bytes:
    """A small archive with the layout of the real repository."""
    files = {
        f"{TOP}/README.md": "# upstream readme, not needed\n",
        f"{TOP}/LICENSE": "MIT License\n",
        f"{TOP}/foon_subgraphs/TXT/{SLICED_TOMATO.name}.txt": SLICED_TOMATO.text,
        f"{TOP}/foon_subgraphs/TXT/{CUCUMBER_SALAD.name}.txt": CUCUMBER_SALAD.text,
        f"{TOP}/foon_subgraphs/JSON/{SLICED_TOMATO.name}.json": foon_json_to_string(SLICED_TOMATO.tree()),
        f"{TOP}/graph_search/motion_cost.json": json.dumps({"slice": 0.5, "pick-and-place": 0.2}),
        f"{TOP}/graph_merger/transition_model/physical_state_transitions.json": json.dumps([["whole", "sliced"]]),
        f"{TOP}/LLM/task_tree_generation/generated_trees/1/abc123.json": "[]",
        f"{TOP}/graph_search/retrieve_task_tree.py": "# upstream code, not needed\n",
    }
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as bundle:
        for name, text in files.items():
            bundle.writestr(name, text)
    return buffer.getvalue()


@dataclass
class Served:
    body: bytes
    status: int = 200
    declared_length: int | None = None
    requests: list[str] = field(default_factory=list)


@pytest.fixture
def server() -> Iterator[tuple[str, Served]]:
    served = Served(build_archive())

    class Handler(http.server.BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            served.requests.append(self.path)
            self.send_response(served.status)
            length = served.declared_length if served.declared_length is not None else len(served.body)
            self.send_header("Content-Length", str(length))
            self.end_headers()
            if served.status == 200:
                self.wfile.write(served.body)

        def log_message(self, *args: object) -> None:
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/archive.zip", served
    finally:
        httpd.shutdown()
        httpd.server_close()


def test_fetch_lays_out_a_loadable_data_dir(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    seen: list[tuple[int, int | None]] = []
    digest = hashlib.sha256(served.body).hexdigest()
    report = fetch_foon_data(tmp_path / "data", url=url, sha256=digest, progress=lambda d, t: seen.append((d, t)))
    assert report.files == 7 and report.unmapped == 2 and report.sha256 == digest
    assert seen[-1] == (len(served.body), len(served.body))
    data = tmp_path / "data"
    assert (data / "foon" / "subgraphs" / "txt" / "sliced_tomato.txt").read_text() == SLICED_TOMATO.text
    assert (data / "llm_recorded" / "task_trees" / "1" / "abc123.json").is_file()
    assert json.loads((data / "FETCHED.json").read_text())["sha256"] == digest
    kb = load_knowledge_base(data, cache=False)
    assert kb.stats().recipes == 2 and kb.motion_costs["slice"] == 0.5
    assert kb.transitions.physical_state == (("whole", "sliced"),)


def test_wrong_checksum_fails_and_keeps_the_old_data(server: tuple[str, Served], tmp_path: Path) -> None:
    url, _ = server
    old = tmp_path / "data"
    old.mkdir()
    (old / "marker").write_text("old")
    with pytest.raises(DataFetchError, match=r"has SHA-256 .*, expected 0000"):
        fetch_foon_data(old, url=url, sha256="0000")
    assert (old / "marker").read_text() == "old"


def test_truncated_download_is_detected(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    served.declared_length = len(served.body) + 1000
    with pytest.raises(DataFetchError, match=r"incomplete|IncompleteRead"):
        fetch_foon_data(tmp_path / "data", url=url, timeout=5)
    assert not (tmp_path / "data").exists()


def test_http_error_is_reported(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    served.status = 404
    with pytest.raises(DataFetchError, match="HTTP 404"):
        fetch_foon_data(tmp_path / "data", url=url)


def test_corrupt_member_fails_the_crc_check(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    stored = io.BytesIO()
    with zipfile.ZipFile(stored, "w", zipfile.ZIP_STORED) as bundle:
        bundle.writestr(f"{TOP}/foon_subgraphs/TXT/a.txt", SLICED_TOMATO.text)
    body = bytearray(stored.getvalue())
    at = body.index(b"tomato")
    body[at] ^= 0xFF
    served.body = bytes(body)
    with pytest.raises(DataFetchError, match="bad CRC"):
        fetch_foon_data(tmp_path / "data", url=url)


def test_not_a_zip(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    served.body = b"<html>rate limited</html>"
    with pytest.raises(DataFetchError, match="not a valid zip"):
        fetch_foon_data(tmp_path / "data", url=url)


def test_archive_without_subgraphs(server: tuple[str, Served], tmp_path: Path) -> None:
    url, served = server
    empty = io.BytesIO()
    with zipfile.ZipFile(empty, "w") as bundle:
        bundle.writestr(f"{TOP}/README.md", "nothing here")
    served.body = empty.getvalue()
    with pytest.raises(DataFetchError, match="holds no FOON subgraphs"):
        fetch_foon_data(tmp_path / "data", url=url)


def test_cli_fetch(server: tuple[str, Served], tmp_path: Path) -> None:
    url, _ = server
    result = CliRunner().invoke(app, ["data", "fetch", "--dest", str(tmp_path / "d"), "--url", url, "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["files"] == 7
