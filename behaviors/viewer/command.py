"""``python -m behaviors view LOG``: the match in the browser, served or as one file; and the
live view ``match --view`` opens while a match is played.

Exit status: 0 shown (or written), 2 misuse: a damaged, truncated or foreign log, a docs folder
without a site, a file that cannot be written (one line naming the file and line).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import webbrowser
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO
from urllib.parse import quote

from behaviors.viewer.docs import DocsFolderError, DocSite, find_sites, write_sites
from behaviors.viewer.loader import LogFollower, load
from behaviors.viewer.page import write_standalone
from behaviors.viewer.server import DOCS_URL, MatchSource, ViewerHTTPServer
from sim2d.config import MatchConfig
from sim2d.log import LogError, iter_log

TEAMS = MatchConfig().teams  # home, away: the colours ``match`` gives them


class ViewerError(ValueError):
    """The viewer cannot be served (the port is taken); names the option."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The ``view`` command's arguments."""
    p.add_argument("log", help="match log (.jsonl or .jsonl.gz)")
    p.add_argument("--html", metavar="OUT", help="write one self-contained page instead of serving")
    p.add_argument("--live", action="store_true", help="follow a log that is still being written")
    p.add_argument(
        "--docs", metavar="DIR", help="xabslc --doc site(s) to link options and states to"
    )
    add_view_options(p)


def add_view_options(p: argparse.ArgumentParser) -> None:
    """The options ``view`` shares with ``match --view``."""
    p.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (default: a free one)")
    p.add_argument(
        "--no-browser", action="store_true", help="print the address, do not open a browser"
    )


def _teams(log: str | os.PathLike[str]) -> list[str]:
    """The team colours of a log, from its header (raises LogError for a foreign file)."""
    for _, header in iter_log(log):
        colors = header["config"].get("field", {}).get("team_colors", ["red", "blue"])
        return [str(c) for c in colors]
    return []


def _sites(docs: str | None, teams: list[str], url: str) -> dict[str, DocSite] | None:
    return find_sites(docs, teams, url) if docs else None


def _file_url(docs: str, page: Path) -> str:
    """The docs folder as a relative link from a page written at ``page``."""
    relative = os.path.relpath(Path(docs).resolve(), page.resolve().parent)
    return quote(Path(relative).as_posix()) + "/"


@dataclass
class Viewer:
    """A running viewer server."""

    server: ViewerHTTPServer

    @property
    def url(self) -> str:
        return self.server.url

    def serve(self, out: TextIO) -> None:
        """Serve until Ctrl-C."""
        print(f"viewer at {self.url} (Ctrl-C to stop)", file=out, flush=True)
        try:
            self.server.serve_forever()
        except KeyboardInterrupt:
            pass
        finally:
            self.server.server_close()


def open_viewer(
    log: str | os.PathLike[str],
    *,
    live: bool,
    docs: str | None = None,
    port: int = 0,
    browser: bool = True,
    teams: list[str] | None = None,
) -> Viewer:
    """Check ``log`` (whole, or what is there when ``live``), start a server for it and open the
    browser. Raises LogError, DocsFolderError or OSError (port in use) before serving."""
    if live:
        sites = _sites(docs, teams or _teams(log), DOCS_URL)
        follower = LogFollower(log, sites, wait=teams is not None)
        first = follower.poll()
        if follower.error is not None:
            raise LogError(follower.error)
        source = MatchSource([first] if first else [], follower)
    else:
        sites = _sites(docs, _teams(log), DOCS_URL)
        source = MatchSource([load(log, sites)])
        source.answer(0)  # made before the browser asks
    server = ViewerHTTPServer(source, Path(docs) if docs else None, port)
    if browser:
        webbrowser.open(server.url)
    return Viewer(server)


def run(ns: argparse.Namespace) -> int:
    """The ``view`` command."""
    out, err = sys.stdout, sys.stderr
    try:
        if ns.html:
            if ns.live:
                raise ValueError("--html writes the log as it is: leave out --live")
            target = Path(ns.html)
            sites = _sites(ns.docs, _teams(ns.log), _file_url(ns.docs, target) if ns.docs else "")
            write_standalone(target, [load(ns.log, sites)])
            print(f"viewer page written to {target}", file=out)
            return 0
        viewer = open_viewer(
            ns.log, live=ns.live, docs=ns.docs, port=ns.port, browser=not ns.no_browser
        )
    except (LogError, DocsFolderError, ValueError) as exc:
        print(f"error: {exc}", file=err)
        return 2
    except OSError as exc:
        where = ns.html or f"port {ns.port}"
        print(f"error: {where}: {exc.strerror or exc}", file=err)
        return 2
    viewer.serve(out)
    return 0


@dataclass
class MatchView:
    """What ``match --view`` / ``match --docs`` add to a match: the documentation sites written
    before kick-off, and a viewer following the log while the match is played."""

    log: str | None
    docs: str | None
    view: bool
    port: int = 0
    browser: bool = True
    viewer: Viewer | None = None

    @classmethod
    def prepare(cls, ns: argparse.Namespace, home: Path, away: Path) -> MatchView:
        """Check the options and write the docs of the ``home`` and ``away`` agents files."""
        log = ns.log
        if ns.view and log is None:
            log = str(Path(tempfile.mkdtemp(prefix="xabsl-match-")) / "match.jsonl")
        if ns.docs:
            write_sites(ns.docs, dict(zip(TEAMS, (home, away), strict=True)))
        return cls(log, ns.docs, ns.view, ns.port, not ns.no_browser)

    def start(self) -> None:
        """Serve the live view of the log about to be written (when ``--view``)."""
        if self.view and self.log is not None:
            try:
                self.viewer = open_viewer(
                    self.log, live=True, docs=self.docs, port=self.port, browser=self.browser,
                    teams=list(TEAMS),
                )  # fmt: skip
            except OSError as exc:
                raise ViewerError(f"--port {self.port}: {exc.strerror or exc}") from None
            self.viewer.server.start()
            print(f"watching the match at {self.viewer.url} (log: {self.log})", flush=True)

    def serve(self) -> None:
        """After the match: keep the page served until Ctrl-C."""
        if self.viewer is not None:
            print(f"the match is over; the viewer stays at {self.viewer.url} (Ctrl-C to stop)",
                  flush=True)  # fmt: skip
            try:
                threading.Event().wait()
            except KeyboardInterrupt:
                pass
            finally:
                self.viewer.server.shutdown()
                self.viewer.server.server_close()
