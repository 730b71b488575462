"""The viewer's local web server: the page, its script and style, the match data and the
documentation sites, on 127.0.0.1 only.

Standard library ``http.server`` (threaded): the viewer needs four read-only routes for one
person on one machine, which it does well; a web framework would add a dependency and nothing
the page uses.

Routes: ``/`` the page, ``/static/<file>`` its script and style, ``/data?from=N`` the data
chunks from the N-th on (``{"chunks": [...], "next": M, "live": bool}``; following a log, each
request first reads what the log added), ``/docs/...`` the files of the docs folder.
"""

from __future__ import annotations

import mimetypes
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, unquote, urlsplit

from behaviors.viewer.loader import Chunk, LogFollower
from behaviors.viewer.page import SCRIPT, STATIC, STYLE, json_for_script, served_page

HOST = "127.0.0.1"
DOCS_URL = "docs/"  # where the page finds the docs folder
_PAGE_POLICY = "default-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'"


class MatchSource:
    """The chunks of one match: loaded whole, or read from a log as it grows."""

    def __init__(self, chunks: list[Chunk] | None = None, follower: LogFollower | None = None):
        self.chunks: list[Chunk] = list(chunks or [])
        self.follower = follower
        self._lock = threading.Lock()
        self._answers: dict[int, bytes] = {}  # a whole log's answers, made once

    @property
    def live(self) -> bool:
        return self.follower is not None

    def since(self, first: int) -> tuple[list[Chunk], int]:
        with self._lock:
            if self.follower is not None:
                chunk = self.follower.poll()
                if chunk:
                    self.chunks.append(chunk)
            return self.chunks[max(0, first) :], len(self.chunks)

    def answer(self, first: int) -> bytes:
        """The ``/data?from=first`` answer as JSON bytes (kept for a log that does not grow)."""
        if first in self._answers:
            return self._answers[first]
        chunks, following = self.since(first)
        body = {"chunks": chunks, "next": following, "live": self.live}
        answer = json_for_script(body).encode()
        if not self.live:
            self._answers[first] = answer
        return answer


class _Handler(BaseHTTPRequestHandler):
    server: ViewerHTTPServer

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - the base's name
        pass  # the terminal belongs to the user

    def do_GET(self) -> None:  # noqa: N802 - the base's name
        url = urlsplit(self.path)
        path = unquote(url.path)
        if path in ("/", "/index.html"):
            self._send(served_page().encode(), "text/html; charset=utf-8", page=True)
        elif path in (f"/static/{SCRIPT}", f"/static/{STYLE}"):
            name = path.rsplit("/", 1)[1]
            kind = "text/javascript" if name == SCRIPT else "text/css"
            self._send((STATIC / name).read_bytes(), f"{kind}; charset=utf-8")
        elif path == "/data":
            self._data(parse_qs(url.query).get("from", ["0"])[0])
        elif path.startswith(f"/{DOCS_URL}") and self.server.docs is not None:
            self._doc(path[len(DOCS_URL) + 1 :])
        else:
            self.send_error(HTTPStatus.NOT_FOUND)

    def _data(self, first: str) -> None:
        if not first.isdigit():
            self.send_error(HTTPStatus.BAD_REQUEST, "from must be a whole number")
            return
        self._send(self.server.source.answer(int(first)), "application/json")

    def _doc(self, relative: str) -> None:
        root = self.server.docs
        assert root is not None
        target = (root / relative).resolve()
        if relative.endswith("/") or not relative:
            target = target / "index.html"
        if not target.is_relative_to(root) or not target.is_file():
            self.send_error(HTTPStatus.NOT_FOUND)
            return
        kind = mimetypes.guess_type(target.name)[0] or "application/octet-stream"
        self._send(target.read_bytes(), kind)

    def _send(self, body: bytes, kind: str, page: bool = False) -> None:
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        if page:
            self.send_header("Content-Security-Policy", _PAGE_POLICY)
        self.end_headers()
        self.wfile.write(body)


class ViewerHTTPServer(ThreadingHTTPServer):
    daemon_threads = True

    def __init__(self, source: MatchSource, docs: Path | None, port: int = 0) -> None:
        super().__init__((HOST, port), _Handler)
        self.source = source
        self.docs = docs.resolve() if docs is not None else None

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.server_address[1]}/"

    def start(self) -> threading.Thread:
        """Serve in a background thread (``shutdown()`` stops it)."""
        thread = threading.Thread(target=self.serve_forever, name="viewer", daemon=True)
        thread.start()
        return thread
