// Starts `mtlx lsp` for .mtlx files, and shows the diagram the server draws
// of the element under the cursor.

import * as vscode from "vscode";
import { LanguageClient, LanguageClientOptions, ServerOptions } from "vscode-languageclient/node";

let client: LanguageClient | undefined;

/** The server's command line, from the settings. */
function serverOptions(): ServerOptions {
  const config = vscode.workspace.getConfiguration("mtlx");
  const command = config.get<string>("server.path") || "mtlx";
  const args = ["lsp"];
  for (const dir of config.get<string[]>("libraries") ?? []) {
    args.push("--library", dir);
  }
  for (const dir of config.get<string[]>("searchPaths") ?? []) {
    args.push("--search-path", dir);
  }
  return { command, args };
}

async function showDiagram(): Promise<void> {
  const editor = vscode.window.activeTextEditor;
  if (!client || !editor || editor.document.languageId !== "materialx") {
    return;
  }
  const svg = await client.sendRequest<string | null>("workspace/executeCommand", {
    command: "mtlx.diagram",
    arguments: [
      {
        uri: editor.document.uri.toString(),
        position: client.code2ProtocolConverter.asPosition(editor.selection.active),
        format: "svg",
      },
    ],
  });
  const panel = vscode.window.createWebviewPanel("mtlxDiagram", "MaterialX diagram", vscode.ViewColumn.Beside, {});
  panel.webview.html = `<!DOCTYPE html><html><body style="background:white">${svg ?? ""}</body></html>`;
}

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  const clientOptions: LanguageClientOptions = {
    documentSelector: [
      { scheme: "file", language: "materialx" },
      { scheme: "untitled", language: "materialx" },
    ],
  };
  client = new LanguageClient("mtlx", "MaterialX (mtlx)", serverOptions(), clientOptions);
  context.subscriptions.push(vscode.commands.registerCommand("mtlx.showDiagram", showDiagram));
  await client.start();
}

export function deactivate(): Thenable<void> | undefined {
  return client?.stop();
}
