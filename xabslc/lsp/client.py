"""A small synchronous client that starts ``xabslc lsp`` and speaks JSON-RPC to it over stdio,
as an editor does: for scripts, the benchmark and the tests.

>>> with Client(root) as c:
...     c.open(path, text)
...     diagnostics = c.diagnostics(path)
...     c.request("textDocument/hover", {...})
"""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
from pathlib import Path
from typing import IO, Any

_TIMEOUT_S = 60.0


class ServerError(Exception):
    """The server answered a request with an error."""

    def __init__(self, method: str, error: dict[str, Any]) -> None:
        super().__init__(f"{method}: {error.get('message')}")
        self.error = error


def uri(path: str | os.PathLike[str]) -> str:
    return Path(path).resolve().as_uri()


class Client:
    def __init__(self, root: str | os.PathLike[str], command: list[str] | None = None) -> None:
        self.root = Path(root)
        self.command = command or [sys.executable, "-m", "xabslc", "lsp"]
        self._next = 0
        self._messages: queue.Queue[dict[str, Any] | None] = queue.Queue()
        self.notifications: list[dict[str, Any]] = []
        self.versions: dict[str, int] = {}

    def __enter__(self) -> Client:
        self.process = subprocess.Popen(
            self.command,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
        )
        assert self.process.stdout is not None
        threading.Thread(target=self._read, args=(self.process.stdout,), daemon=True).start()
        root = uri(self.root)
        self.request(
            "initialize",
            {
                "processId": os.getpid(),
                "rootUri": root,
                "workspaceFolders": [{"uri": root, "name": self.root.name}],
                "capabilities": {},
            },
        )
        self.notify("initialized", {})
        return self

    def __exit__(self, *_: object) -> None:
        try:
            self.request("shutdown", None)
            self.notify("exit", None)
            self.process.wait(timeout=10)
        finally:
            if self.process.poll() is None:
                self.process.kill()
                self.process.wait()

    # ---- the wire ------------------------------------------------------------------------

    def _send(self, message: dict[str, Any]) -> None:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode()
        assert self.process.stdin is not None
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()

    def _read(self, stream: IO[bytes]) -> None:
        while True:
            length = 0
            while True:
                line = stream.readline()
                if not line:
                    self._messages.put(None)
                    return
                if line in (b"\r\n", b"\n"):
                    break
                name, _, value = line.decode().partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            self._messages.put(json.loads(stream.read(length)))

    def _next_message(self) -> dict[str, Any]:
        message = self._messages.get(timeout=_TIMEOUT_S)
        if message is None:
            raise ConnectionError("the language server stopped")
        if "method" in message and "id" in message:  # a request of the server's: accept it
            self._send({"id": message["id"], "result": None})
        elif "method" in message:
            self.notifications.append(message)
        return message

    def notify(self, method: str, params: Any) -> None:
        self._send({"method": method, "params": params})

    def request(self, method: str, params: Any) -> Any:
        self._next += 1
        number = self._next
        self._send({"id": number, "method": method, "params": params})
        while True:
            message = self._next_message()
            if message.get("id") == number and "method" not in message:
                if "error" in message:
                    raise ServerError(method, message["error"])
                return message.get("result")

    def settle(self) -> None:
        """Wait until the server has handled all sent so far (it answers a request only after
        the notifications before it), then drop the notifications received."""
        try:
            self.request("xabslc/settle", None)
        except ServerError:  # no such method: the answer is all that was wanted
            pass
        self.notifications.clear()

    # ---- documents: each first settles, so that ``diagnostics`` gives what follows ------

    def open(self, path: str | os.PathLike[str], text: str) -> None:
        self.settle()
        self.versions[uri(path)] = 1
        document = {"uri": uri(path), "languageId": "xabsl", "version": 1, "text": text}
        self.notify("textDocument/didOpen", {"textDocument": document})

    def change(self, path: str | os.PathLike[str], text: str, settle: bool = True) -> None:
        if settle:
            self.settle()
        key = uri(path)
        self.versions[key] = self.versions.get(key, 0) + 1
        self.notify(
            "textDocument/didChange",
            {
                "textDocument": {"uri": key, "version": self.versions[key]},
                "contentChanges": [{"text": text}],
            },
        )

    def save(self, path: str | os.PathLike[str], text: str) -> None:
        self.settle()
        self.notify("textDocument/didSave", {"textDocument": {"uri": uri(path)}, "text": text})

    def diagnostics(self, path: str | os.PathLike[str]) -> list[dict[str, Any]]:
        """The next diagnostics published for ``path`` (waiting for them)."""
        key = uri(path)
        while True:
            for n, message in enumerate(self.notifications):
                params = message.get("params") or {}
                if message["method"] == "textDocument/publishDiagnostics" and params["uri"] == key:
                    del self.notifications[n]
                    found: list[dict[str, Any]] = params["diagnostics"]
                    return found
            self._next_message()

    def published(self) -> dict[str, list[dict[str, Any]]]:
        """The diagnostics received so far, by URI (the latest for each), taken from the queue."""
        found: dict[str, list[dict[str, Any]]] = {}
        rest = []
        for message in self.notifications:
            if message["method"] == "textDocument/publishDiagnostics":
                found[message["params"]["uri"]] = message["params"]["diagnostics"]
            else:
                rest.append(message)
        self.notifications = rest
        return found

    def at(
        self, method: str, path: str | os.PathLike[str], line: int, character: int, **extra: Any
    ) -> Any:
        """A request about a position of a document."""
        params = {
            "textDocument": {"uri": uri(path)},
            "position": {"line": line, "character": character},
        }
        return self.request(method, {**params, **extra})
