"""Stale kernels: numba's disk cache knows only the source file of the kernel it compiled.

A kernel has inside its cache entry the machine code of the kernels it calls, often in other
modules, and the module constants it reads (``camera.NEAR``, say); numba checks only the
caller's file, so after an edit of a callee alone it would run the old code.
``drop_stale_kernels`` keeps, beside the cache, a hash per module of its source and of every
package module it imports, directly or not; a module whose hash changed loses its cached
kernels, which the next run compiles afresh. ``perception.jit`` calls it at import, before
any kernel runs.
"""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
STAMPS = "kernels.json"
_IMPORT = re.compile(r"^\s*(?:from\s+(\w+(?:\.\w+)*)\s+import|import\s+(\w+(?:\.\w+)*))", re.M)


def module_digests(folder: Path, salt: str = "") -> dict[str, str]:
    """For each source under ``folder`` (a package), a hash of it and of the package modules
    it imports, directly or through others (a package import counts as all of its modules)."""
    package = folder.name
    sources = {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*.py")}
    own = {name: hashlib.sha256(text).hexdigest() for name, text in sources.items()}
    imports = {name: _imported(text.decode(), package, sources) for name, text in sources.items()}
    digests = {}
    for name in sources:
        seen, todo = {name}, [name]
        while todo:
            for dep in imports[todo.pop()] - seen:
                seen.add(dep)
                todo.append(dep)
        text = salt + "".join(f"{dep}:{own[dep]};" for dep in sorted(seen))
        digests[name] = hashlib.sha256(text.encode()).hexdigest()
    return digests


def _imported(text: str, package: str, sources: dict[str, bytes]) -> set[str]:
    """The package's source files a module's text imports (in any function, to be safe)."""
    out = set()
    for match in _IMPORT.finditer(text):
        parts = (match.group(1) or match.group(2)).split(".")
        if parts[0] != package:
            continue
        path = "/".join(parts[1:])
        if f"{path}.py" in sources:
            out.add(f"{path}.py")
        else:  # a package: all its modules
            out.update(name for name in sources if name.startswith(f"{path}/" if path else ""))
    return out


def drop_stale_kernels(folder: Path = HERE, salt: str = "") -> list[str]:
    """Delete the cached kernels of the modules under ``folder`` (by default this package)
    whose sources, or those of modules they import, changed since the last call; ``salt``
    (the numba version) is part of every hash. Returns the modules whose kernels went."""
    digests = module_digests(folder, salt)
    stamps = folder / "__pycache__" / STAMPS
    try:
        known = json.loads(stamps.read_text())
    except (OSError, ValueError):
        known = {}
    stale = sorted(name for name, digest in digests.items() if known.get(name) != digest)
    for name in stale:
        module = folder / name
        for entry in (module.parent / "__pycache__").glob(f"{module.stem}.*.nb[ic]"):
            entry.unlink(missing_ok=True)
    if stale:
        try:
            stamps.parent.mkdir(exist_ok=True)
            partial = stamps.with_suffix(".partial")
            partial.write_text(json.dumps(digests, indent=0, sort_keys=True))
            partial.replace(stamps)
        except OSError:  # a read-only install: numba then caches elsewhere (user-wide)
            pass
    return stale
