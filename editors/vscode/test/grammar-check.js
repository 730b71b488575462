// Tokenizes XABSL files with the extension's grammar, as VS Code does (vscode-textmate with the
// Oniguruma regular expressions), and prints each file's tokens and whether every rule that
// began also ended (a name after the file is at the top level): {"file": {"tokens": [[text, scope], ...], "open": bool}}.
// usage: node grammar-check.js GRAMMAR FILE...
"use strict";

const fs = require("fs");
const path = require("path");
const textmate = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");

async function main() {
  const [grammarPath, ...files] = process.argv.slice(2);
  const wasm = fs.readFileSync(path.join(path.dirname(require.resolve("vscode-oniguruma")), "onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer);
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async () =>
      textmate.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath),
  });
  const grammar = await registry.loadGrammar("source.xabsl");
  const out = {};
  for (const file of files) {
    let stack = textmate.INITIAL;
    const tokens = [];
    for (const line of fs.readFileSync(file, "utf8").split(/\r?\n/)) {
      const result = grammar.tokenizeLine(line, stack);
      for (const token of result.tokens) {
        const text = line.substring(token.startIndex, token.endIndex);
        if (text.trim()) tokens.push([text, token.scopes[token.scopes.length - 1]]);
      }
      stack = result.ruleStack;
    }
    // a name after the last line is read at the top level unless some rule is still open
    const probe = grammar.tokenizeLine("name", stack).tokens[0].scopes;
    out[file] = { tokens, open: probe.join(" ") !== "source.xabsl variable.other.xabsl" };
  }
  process.stdout.write(JSON.stringify(out));
}

main().catch((err) => {
  process.stderr.write(String(err && err.stack ? err.stack : err) + "\n");
  process.exit(1);
});
