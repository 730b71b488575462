"""Links from the viewer to the ``xabslc --doc`` site of each team's behaviour.

A docs folder holds either one site (``DIR/index.html``, for both teams) or one site per team
colour (``DIR/red/index.html``, ``DIR/blue/index.html``), as ``match --docs DIR`` writes it.
Page names and anchors come from :mod:`xabslc.docs.links`, the module that names them when the
site is written; a link is offered only when its page exists.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import xabslc
from xabslc.docs.links import BEHAVIORS, INDEX, behavior_anchor, option_page, state_anchor


class DocsFolderError(ValueError):
    """A docs folder holds no documentation site; names the folder."""


@dataclass
class DocSite:
    """One team's documentation site: ``root`` on disk, reached from the page at ``url``."""

    root: Path
    url: str  # ends in "/" (or is "" for the page's own folder)
    _pages: dict[str, bool] = field(default_factory=dict)

    def _exists(self, page: str) -> bool:
        if page not in self._pages:
            self._pages[page] = (self.root / page).is_file()
        return self._pages[page]

    def option(self, name: str) -> str | None:
        page = option_page(name)
        return self.url + page if self._exists(page) else None

    def state(self, option: str, state: str) -> str | None:
        page = self.option(option)
        return f"{page}#{state_anchor(state)}" if page else None

    def behavior(self, name: str) -> str | None:
        if not self._exists(BEHAVIORS):
            return None
        return f"{self.url}{BEHAVIORS}#{behavior_anchor(name)}"


def find_sites(folder: str | os.PathLike[str], teams: list[str], url: str) -> dict[str, DocSite]:
    """The site of each team in ``folder`` (one for all, or one per team colour); ``url`` is how
    the page reaches ``folder``. Raises :class:`DocsFolderError` when there is none."""
    root = Path(folder)
    base = url if not url or url.endswith("/") else url + "/"
    if (root / INDEX).is_file():
        return {team: DocSite(root, base) for team in teams}
    sites = {
        team: DocSite(root / team, f"{base}{team}/")
        for team in teams
        if (root / team / INDEX).is_file()
    }
    if not sites:
        raise DocsFolderError(
            f"{root}: no xabslc --doc site here (expected {root / INDEX} or "
            f"{root / teams[0] / INDEX})"
        )
    return sites


def write_sites(folder: str | os.PathLike[str], agents_files: dict[str, Path]) -> None:
    """Write the documentation site of each team's behaviour into ``folder/<team>``
    (``agents_files`` maps team colours to agents files that compile)."""
    from xabslc.docs import write_site
    from xabslc.docs.site import DocsError

    for team, agents in agents_files.items():
        result = xabslc.compile_file(agents, lint=False)
        if result.model is None:
            raise DocsFolderError(f"{agents}: cannot document a behaviour that does not compile")
        try:
            write_site(result.model, Path(folder) / team)
        except (DocsError, OSError) as exc:
            raise DocsFolderError(f"--docs {folder}: {exc}") from None
