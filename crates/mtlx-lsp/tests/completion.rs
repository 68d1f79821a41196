//! Completion while typing: the buffer is mostly malformed then, and the
//! last good model answers with the text's own context.

use crate::support::*;
use lsp_types::request::Completion;
use lsp_types::{CompletionItem, CompletionParams, CompletionResponse, Url};

/// The items offered with the cursor at the end of `typed`, inserted into
/// the fixture text just before `before`.
fn offered(client: &mut Client, uri: &Url, version: i32, text: &str, before: &str, typed: &str) -> Vec<CompletionItem> {
    let at_offset = text.find(before).unwrap();
    let edited = format!("{}{typed}{}", &text[..at_offset], &text[at_offset..]);
    client.change(uri, version, &edited);
    client.diagnostics(uri, Some(version));
    let end = at_offset + typed.len();
    let line = edited[..end].matches('\n').count() as u32;
    let cursor = lsp_types::Position::new(line, (end - edited[..end].rfind('\n').map_or(0, |p| p + 1)) as u32);
    let answer = client
        .request::<Completion>(CompletionParams {
            text_document_position: at(uri, cursor),
            work_done_progress_params: Default::default(),
            partial_result_params: Default::default(),
            context: None,
        })
        .unwrap()
        .unwrap();
    match answer {
        CompletionResponse::Array(items) => items,
        CompletionResponse::List(list) => list.items,
    }
}

fn labels(items: &[CompletionItem]) -> Vec<&str> {
    items.iter().map(|i| i.label.as_str()).collect()
}

#[test]
fn completion_offers_what_fits_where_the_cursor_is() {
    let mut client = Client::start();
    let uri = fixture_uri("graph.mtlx");
    let text = fixture_text("graph.mtlx");
    client.open_and_wait(&uri, &text);
    let version = std::cell::Cell::new(1);
    let next = || {
        version.set(version.get() + 1);
        version.get()
    };
    let offer = |client: &mut Client, before: &str, typed: &str| offered(client, &uri, next(), &text, before, typed);

    // Tags in a nodegraph: categories with definitions and their types.
    let items = offer(&mut client, "    <output name=\"out\" type=\"float\" nodename=\"sum\" />", "    <");
    let add = items.iter().find(|i| i.label == "add").expect("add");
    assert_eq!(add.detail.as_deref(), Some("node: float, color3"));
    assert!(labels(&items).contains(&"input") && !labels(&items).contains(&"nodedef"));
    // In a node: its definition's inputs not yet written, type and default filled in.
    let items = offer(&mut client, "    </add>", "      <");
    assert!(!labels(&items).contains(&"input in1"), "in1 is written already: {:?}", labels(&items));
    assert!(labels(&items).contains(&"input"));
    let grain =
        text.replace("<noise name=\"grain\" type=\"float\" />", "<noise name=\"grain\" type=\"float\">\n    </noise>");
    let items = offered(&mut client, &uri, next(), &grain, "\n    </noise>", "<");
    let amplitude = items.iter().find(|i| i.label == "input amplitude").expect("amplitude");
    let Some(lsp_types::CompletionTextEdit::Edit(edit)) = &amplitude.text_edit else { panic!("{amplitude:?}") };
    assert_eq!(edit.new_text, "input name=\"amplitude\" type=\"float\" value=\"1.0\" />");

    // type values.
    let items = offer(&mut client, "    <output name=\"out\"", "    <add name=\"n\" type=\"col");
    assert!(labels(&items).contains(&"color3") && labels(&items).contains(&"float"));
    // nodename candidates of the port's type, in its scope.
    let items = offer(&mut client, "    <output name=\"out\"", "    <output name=\"o2\" type=\"float\" nodename=\"");
    let names = labels(&items);
    assert!(names.contains(&"c") && names.contains(&"sum") && names.contains(&"grain"), "{names:?}");
    assert!(names.contains(&"split"), "a multi-output node fits any type: {names:?}");
    assert!(!names.contains(&"twice"), "not in the graph's scope: {names:?}");
    let items = offer(&mut client, "    <output name=\"out\"", "    <output name=\"o2\" type=\"vector2\" nodename=\"");
    assert_eq!(labels(&items), ["split"]);
    // interfacename candidates of the enclosing graph.
    let items = offer(&mut client, "    </add>", "      <input name=\"in3\" type=\"float\" interfacename=\"");
    assert_eq!(labels(&items), ["gain"]);
    // Output names of a multi-output node.
    let items =
        offer(&mut client, "    </add>", "      <input name=\"in3\" type=\"float\" nodename=\"split\" output=\"");
    assert_eq!(labels(&items), ["outx", "outy"]);
    // Output names of a nodegraph, found as the connections module finds
    // it (at document scope, for a node there); a nodename that names
    // nothing offers none, not the document's outputs.
    let items = offer(&mut client, "  </double>", "    <input name=\"x\" type=\"float\" nodegraph=\"g\" output=\"");
    assert_eq!(labels(&items), ["out"]);
    let items =
        offer(&mut client, "  </double>", "    <input name=\"x\" type=\"float\" nodename=\"missing\" output=\"");
    assert!(items.is_empty(), "{:?}", labels(&items));
    // enum values of a declared input.
    let items = offer(
        &mut client,
        "\n    <output name=\"out\"",
        "<noise name=\"n2\" type=\"float\"><input name=\"mode\" type=\"string\" value=\"",
    );
    assert_eq!(labels(&items), ["fast", "fine"]);
    // nodedef names for the node's category.
    let items = offer(&mut client, "\n    <output name=\"out\"", "<add name=\"n3\" type=\"float\" nodedef=\"");
    assert_eq!(labels(&items), ["ND_add_float", "ND_add_color3"]);
    client.shutdown();
}
