"""The language server: the protocol's messages wired to the workspace and its features.

Diagnostics are published on open, change and save: for the document itself, and for every
other file of the programs reading it whose diagnostics changed since they were last published.
"""

from __future__ import annotations

import os
from importlib.metadata import PackageNotFoundError, version

from lsprotocol import types as t
from pygls.exceptions import JsonRpcException
from pygls.lsp.server import LanguageServer
from pygls.uris import to_fs_path

from ..diagnostics import Diagnostic
from . import features
from .completion import complete
from .workspace import Workspace

_REQUEST_FAILED = -32803  # the protocol's code for a request that failed as the server meant


class XabslServer(LanguageServer):
    def __init__(self) -> None:
        try:
            number = version("xabsl-soccer")
        except PackageNotFoundError:
            number = "0"
        super().__init__("xabslc", number, text_document_sync_kind=t.TextDocumentSyncKind.Full)
        self.xabsl = Workspace()
        self.published: dict[str, list[Diagnostic]] = {}

    def changed(self, path: str, text: str | None) -> None:
        """A document was opened, edited or saved (``text`` None: read it from disk)."""
        ws = self.xabsl
        if text is not None:
            ws.open(path, text)
        ws.discover(near=path)
        ws.ensure_run()
        programs = ws.containing(path)
        if not programs and ws.is_agents_file(path):
            programs = [ws.add_program(path)]
        for program in programs:
            ws.run(program)
        found = ws.diagnostics(programs)
        if not programs:
            found = {os.path.normpath(path): ws.syntax_only(path)}
        edited = os.path.normpath(path)
        found.setdefault(edited, [])
        for file, diagnostics in found.items():
            if file == edited or self.published.get(file) != diagnostics:
                self.published[file] = diagnostics
                shown = [features.to_protocol(d) for d in diagnostics]
                self.text_document_publish_diagnostics(
                    t.PublishDiagnosticsParams(uri=features.uri(file), diagnostics=shown)
                )


server = XabslServer()


def _path(uri: str) -> str:
    path = to_fs_path(uri)
    if path is None:
        raise JsonRpcException(f"not a file: {uri}", code=_REQUEST_FAILED)
    return os.path.normpath(path)


@server.feature(t.INITIALIZE)
def initialize(ls: XabslServer, params: t.InitializeParams) -> None:
    roots = [f.uri for f in params.workspace_folders or []]
    if not roots and params.root_uri:
        roots = [params.root_uri]
    ls.xabsl = Workspace(_path(r) for r in roots)


@server.feature(t.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: XabslServer, params: t.DidOpenTextDocumentParams) -> None:
    ls.changed(_path(params.text_document.uri), params.text_document.text)


@server.feature(t.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: XabslServer, params: t.DidChangeTextDocumentParams) -> None:
    uri = params.text_document.uri
    ls.changed(_path(uri), ls.workspace.get_text_document(uri).source)


@server.feature(t.TEXT_DOCUMENT_DID_SAVE, t.SaveOptions(include_text=True))
def did_save(ls: XabslServer, params: t.DidSaveTextDocumentParams) -> None:
    ls.changed(_path(params.text_document.uri), params.text)


@server.feature(t.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: XabslServer, params: t.DidCloseTextDocumentParams) -> None:
    path = _path(params.text_document.uri)
    ls.xabsl.close(path)
    ls.changed(path, None)


@server.feature(t.WORKSPACE_DID_CHANGE_WATCHED_FILES)
def files_changed(ls: XabslServer, params: t.DidChangeWatchedFilesParams) -> None:
    for change in params.changes:
        path = _path(change.uri)
        if path.endswith((".xabsl", ".yabsl")) and path not in ls.xabsl.buffers:
            ls.changed(path, None)


@server.feature(t.TEXT_DOCUMENT_HOVER)
def hover(ls: XabslServer, params: t.HoverParams) -> t.Hover | None:
    p = params.position
    return features.hover(ls.xabsl, _path(params.text_document.uri), p.line, p.character)


@server.feature(t.TEXT_DOCUMENT_DEFINITION)
def definition(ls: XabslServer, params: t.DefinitionParams) -> list[t.Location]:
    p = params.position
    return features.definition(ls.xabsl, _path(params.text_document.uri), p.line, p.character)


@server.feature(t.TEXT_DOCUMENT_REFERENCES)
def references(ls: XabslServer, params: t.ReferenceParams) -> list[t.Location]:
    p = params.position
    path = _path(params.text_document.uri)
    declaration = params.context.include_declaration
    return features.references(ls.xabsl, path, p.line, p.character, declaration)


@server.feature(
    t.TEXT_DOCUMENT_COMPLETION, t.CompletionOptions(trigger_characters=["@", ".", "(", " "])
)
def completion(ls: XabslServer, params: t.CompletionParams) -> t.CompletionList:
    path = _path(params.text_document.uri)
    document = ls.workspace.get_text_document(params.text_document.uri)
    offset = document.offset_at_position(params.position)
    ws = ls.xabsl
    return complete(ws.model_for(path), ws.option_of(path), document.source, offset)


@server.feature(t.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
def outline(ls: XabslServer, params: t.DocumentSymbolParams) -> list[t.DocumentSymbol]:
    return features.outline(ls.xabsl, _path(params.text_document.uri))


@server.feature(t.TEXT_DOCUMENT_PREPARE_RENAME)
def prepare_rename(ls: XabslServer, params: t.PrepareRenameParams) -> t.Range | None:
    p = params.position
    path = _path(params.text_document.uri)
    return features.prepare_rename(ls.xabsl, path, p.line, p.character)


@server.feature(t.TEXT_DOCUMENT_RENAME)
def rename(ls: XabslServer, params: t.RenameParams) -> t.WorkspaceEdit:
    p = params.position
    path = _path(params.text_document.uri)
    try:
        return features.rename(ls.xabsl, path, p.line, p.character, params.new_name)
    except features.RenameRefused as refused:
        raise JsonRpcException(str(refused), code=_REQUEST_FAILED) from None


@server.feature(
    t.TEXT_DOCUMENT_CODE_ACTION, t.CodeActionOptions(code_action_kinds=[t.CodeActionKind.QuickFix])
)
def code_action(ls: XabslServer, params: t.CodeActionParams) -> list[t.CodeAction]:
    return features.quick_fixes(params.text_document.uri, params.context.diagnostics)
