// Starts `xabslc lsp` for XABSL files; the server does the rest (see README.md).
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("xabsl");
  const server = {
    command: config.get("server.command", "xabslc"),
    args: config.get("server.args", ["lsp"]),
    transport: TransportKind.stdio,
  };
  const watcher = vscode.workspace.createFileSystemWatcher("**/*.{xabsl,yabsl}");
  context.subscriptions.push(watcher);
  client = new LanguageClient(
    "xabsl",
    "XABSL language server",
    server,
    {
      documentSelector: [{ scheme: "file", language: "xabsl" }],
      synchronize: { fileEvents: watcher },
    },
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
