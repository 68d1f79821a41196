//! Rename, formatting and code actions: every edit applied to the text as
//! an editor applies it, and the result read back.

use crate::support::*;
use lsp_types::request::{CodeActionRequest, CodeActionResolveRequest, Formatting, PrepareRenameRequest, Rename};
use lsp_types::{
    CodeAction, CodeActionContext, CodeActionOrCommand, CodeActionParams, DocumentFormattingParams, FormattingOptions,
    PrepareRenameResponse, Range, RenameParams, TextDocumentIdentifier, TextEdit, Url, WorkspaceEdit,
};
use mtlx::ReadOptions;

fn opened(text: &str) -> (Client, Url) {
    let mut client = Client::start();
    let uri = fixture_uri("graph.mtlx");
    client.open_and_wait(&uri, text);
    (client, uri)
}

/// `edits` applied to `text`, last first, as an editor applies them.
fn apply(text: &str, edits: &[TextEdit]) -> String {
    use mtlx_lsp::lines::Utf16Lines;
    let index = mtlx_lsp::lines::LineIndex::new(text.as_bytes());
    let mut spans: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| {
            (
                index.offset(text.as_bytes(), e.range.start),
                index.offset(text.as_bytes(), e.range.end),
                e.new_text.as_str(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_owned();
    for (start, end, new) in spans {
        out.replace_range(start..end, new);
    }
    out
}

fn edits_for(edit: &WorkspaceEdit, uri: &Url) -> Vec<TextEdit> {
    edit.changes.as_ref().and_then(|c| c.get(uri)).cloned().unwrap_or_default()
}

fn rename(
    client: &mut Client,
    uri: &Url,
    position: lsp_types::Position,
    name: &str,
) -> Result<Option<WorkspaceEdit>, lsp_server::ResponseError> {
    client.request::<Rename>(RenameParams {
        text_document_position: at(uri, position),
        new_name: name.into(),
        work_done_progress_params: Default::default(),
    })
}

fn read(text: &str) -> mtlx::Document {
    let mut doc = mtlx::read_str(text, fixtures().join("graph.mtlx"), &ReadOptions::default()).unwrap();
    doc.set_library(Some(mtlx::library::load_shared(&[fixtures().join("library")]).unwrap()));
    doc
}

#[test]
fn rename_moves_every_reference_and_refuses_bad_names() {
    let text = fixture_text("graph.mtlx");
    let (mut client, uri) = opened(&text);
    let on_c = position_of(&text, "name=\"c\"", 0, 6);
    let prepared = client.request::<PrepareRenameRequest>(at(&uri, on_c)).unwrap().unwrap();
    let PrepareRenameResponse::RangeWithPlaceholder { placeholder, .. } = prepared else { panic!("{prepared:?}") };
    assert_eq!(placeholder, "c");

    let edit = rename(&mut client, &uri, on_c, "k").unwrap().unwrap();
    let renamed = apply(&text, &edits_for(&edit, &uri));
    let doc = read(&renamed);
    assert!(doc.find_path("g/k").is_some());
    assert_eq!(doc.attribute(doc.find_path("g/sum/in1").unwrap(), "nodename"), Some("k"));
    assert!(mtlx::validate(&doc).iter().all(|d| d.path.as_deref() != Some("g/sum/in1")));

    // From a reference, the interface input and the graph output follow too.
    let edit =
        rename(&mut client, &uri, position_of(&text, "interfacename=\"gain\"", 0, 16), "level").unwrap().unwrap();
    let renamed = apply(&text, &edits_for(&edit, &uri));
    assert!(renamed.contains("<input name=\"level\" type=\"float\" value=\"0.5\" />"));
    assert!(renamed.contains("interfacename=\"level\""));
    let edit =
        rename(&mut client, &uri, position_of(&text, "name=\"out\" type=\"float\" nodename=\"sum\"", 0, 6), "main")
            .unwrap()
            .unwrap();
    let renamed = apply(&text, &edits_for(&edit, &uri));
    assert!(renamed.contains("nodegraph=\"g\" output=\"main\""), "{renamed}");

    // Refused, with the reason.
    for (name, reason) in [
        ("sum", "already taken in 'g'"),
        ("1x", "cannot start with a digit"),
        ("a-b", "'-' is not allowed"),
        ("", "cannot be empty"),
    ] {
        let err = rename(&mut client, &uri, on_c, name).unwrap_err();
        assert!(err.message.contains(reason), "{name}: {}", err.message);
    }
    let err = client.request::<PrepareRenameRequest>(at(&uri, position_of(&text, "name=\"in1\"", 0, 6))).unwrap_err();
    assert!(err.message.contains("cannot be renamed"), "{}", err.message);
    client.shutdown();
}

#[test]
fn formatting_is_mtlx_fmt() {
    let text = fixture_text("graph.mtlx").replace("  <nodegraph name=\"g\">", "<nodegraph    name=\"g\"  >");
    let (mut client, uri) = opened(&text);
    let params = DocumentFormattingParams {
        text_document: TextDocumentIdentifier::new(uri.clone()),
        options: FormattingOptions { tab_size: 2, insert_spaces: true, ..Default::default() },
        work_done_progress_params: Default::default(),
    };
    let edits = client.request::<Formatting>(params.clone()).unwrap().unwrap();
    let formatted = apply(&text, &edits);
    let expected = mtlx::write_string(&read(&text), &mtlx::WriteOptions::default());
    assert_eq!(formatted, expected);
    client.change(&uri, 2, &formatted);
    client.diagnostics(&uri, Some(2));
    assert!(client.request::<Formatting>(params).unwrap().unwrap().is_empty(), "formatted text stays");
    client.shutdown();
}

fn actions(client: &mut Client, uri: &Url, range: Range, diagnostics: Vec<lsp_types::Diagnostic>) -> Vec<CodeAction> {
    client
        .request::<CodeActionRequest>(CodeActionParams {
            text_document: TextDocumentIdentifier::new(uri.clone()),
            range,
            context: CodeActionContext { diagnostics, ..Default::default() },
            work_done_progress_params: Default::default(),
            partial_result_params: Default::default(),
        })
        .unwrap()
        .unwrap()
        .into_iter()
        .map(|a| match a {
            CodeActionOrCommand::CodeAction(a) => a,
            CodeActionOrCommand::Command(c) => panic!("{c:?}"),
        })
        .collect()
}

/// The quick fix titled `title` for the only diagnostic, applied.
fn fixed(text: &str, title: &str) -> String {
    let (mut client, uri) = opened(text);
    client.change(&uri, 2, text);
    let published = client.diagnostics(&uri, Some(2)).diagnostics;
    assert!(published.iter().any(|d| d.severity == Some(lsp_types::DiagnosticSeverity::ERROR)), "{published:?}");
    let range = published[0].range;
    let found = actions(&mut client, &uri, range, published);
    let action = found.iter().find(|a| a.title == title).unwrap_or_else(|| panic!("no '{title}' in {found:?}"));
    assert_eq!(found.iter().filter(|a| a.title == title).count(), 1, "one fix for two diagnostics of one cause");
    let result = apply(text, &edits_for(action.edit.as_ref().unwrap(), &uri));
    client.shutdown();
    result
}

#[test]
fn quick_fixes_repair_the_common_diagnostics() {
    let text = fixture_text("graph.mtlx");
    let errors = |t: &str| {
        mtlx::validate(&read(t)).into_iter().filter(|d| d.location.is_some_and(|l| l.file().index() == 0)).count()
    };
    // An undeclared input, dropped with its line.
    let undeclared = text.replace("      <input name=\"in2\" type=\"float\" value=\"1.0\" />\n", "      <input name=\"in2\" type=\"float\" value=\"1.0\" />\n      <input name=\"in9\" type=\"float\" value=\"1.0\" />\n");
    assert_eq!(fixed(&undeclared, "Remove the undeclared input 'in9'"), text);
    // An input of the wrong type.
    let mistyped = text.replace("<input name=\"in2\" type=\"float\"", "<input name=\"in2\" type=\"integer\"");
    assert_eq!(fixed(&mistyped, "Change the type to 'float'"), text);
    // A node without its type.
    let untyped = text.replace("<noise name=\"grain\" type=\"float\" />", "<noise name=\"grain\" />");
    let repaired = fixed(&untyped, "Add the type 'float'");
    assert_eq!(errors(&repaired), 0);
    assert!(repaired.contains("<noise name=\"grain\" type=\"float\" />"), "{repaired}");
    // A connection to a multi-output node that does not say which output.
    let unnamed = text.replace(
        "<input name=\"in2\" type=\"float\" value=\"1.0\" />",
        "<input name=\"in2\" type=\"float\" nodename=\"split\" />",
    );
    let repaired = fixed(&unnamed, "Connect to output 'outy'");
    assert!(repaired.contains("nodename=\"split\" output=\"outy\""), "{repaired}");
    assert_eq!(errors(&repaired), 0);
}

#[test]
fn graph_edits_complete_flatten_and_group_the_selection() {
    let text = fixture_text("graph.mtlx");
    let (mut client, uri) = opened(&text);
    let cursor = |needle: &str| {
        let p = position_of(&text, needle, 0, 2);
        Range { start: p, end: p }
    };
    let resolve = |client: &mut Client, action: &CodeAction| {
        assert!(action.edit.is_none(), "resolved only when asked");
        let resolved = client.request::<CodeActionResolveRequest>(action.clone()).unwrap();
        apply(&text, &edits_for(resolved.edit.as_ref().unwrap(), &uri))
    };
    // Complete the noise node from its definition.
    let found = actions(&mut client, &uri, cursor("<noise"), Vec::new());
    let complete = found.iter().find(|a| a.title == "Complete 'grain' from its definition").expect("complete");
    let doc = read(&resolve(&mut client, complete));
    let grain = doc.find_path("g/grain").unwrap();
    assert_eq!(doc.attribute(doc.child(grain, "mode").unwrap(), "value"), Some("fast"));
    assert_eq!(doc.attribute(doc.child(grain, "amplitude").unwrap(), "value"), Some("1.0"));
    // Flatten the double node into the nodes of its functional graph.
    let found = actions(&mut client, &uri, cursor("<double"), Vec::new());
    let flatten = found.iter().find(|a| a.title.starts_with("Flatten 'twice'")).expect("flatten");
    let doc = read(&resolve(&mut client, flatten));
    assert!(doc.find_path("twice").is_none_or(|t| doc.category(t) != "double"));
    assert!(mtlx::validate(&doc).iter().all(|d| d.path.as_deref().is_none_or(|p| !p.starts_with("twice"))));
    // Group c and sum, selected together, into a new nodegraph.
    let start = position_of(&text, "<constant name=\"c\"", 0, 0);
    let end = position_of(&text, "</add>", 0, 6);
    let found = actions(&mut client, &uri, Range { start, end }, Vec::new());
    let group = found.iter().find(|a| a.title == "Group 2 nodes into a new nodegraph").expect("group");
    let doc = read(&resolve(&mut client, group));
    assert!(doc.find_path("g/nodegraph1/sum").is_some() && doc.find_path("g/nodegraph1/c").is_some());
    client.shutdown();

    // A client that cannot resolve actions gets the edits at once.
    let mut eager = Client::start_with(config(), capabilities(false));
    eager.open_and_wait(&uri, &text);
    let found = actions(&mut eager, &uri, cursor("<noise"), Vec::new());
    assert!(found.iter().all(|a| a.edit.is_some()), "{found:?}");
    eager.shutdown();
}
