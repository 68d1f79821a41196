//! Hover, go to definition, find references, document symbols and the
//! diagram command, on the fixture graph with its include and library.

use crate::support::*;
use lsp_types::request::{DocumentSymbolRequest, ExecuteCommand, GotoDefinition, HoverRequest, References};
use lsp_types::{
    DocumentSymbolParams, DocumentSymbolResponse, ExecuteCommandParams, GotoDefinitionParams, GotoDefinitionResponse,
    HoverContents, HoverParams, Location, Position, ReferenceContext, ReferenceParams, TextDocumentIdentifier, Url,
};

fn opened() -> (Client, Url, String) {
    let mut client = Client::start();
    let uri = fixture_uri("graph.mtlx");
    let text = fixture_text("graph.mtlx");
    client.open_and_wait(&uri, &text);
    (client, uri, text)
}

fn hover_text(client: &mut Client, uri: &Url, position: Position) -> Option<String> {
    let hover = client
        .request::<HoverRequest>(HoverParams {
            text_document_position_params: at(uri, position),
            work_done_progress_params: Default::default(),
        })
        .unwrap()?;
    match hover.contents {
        HoverContents::Markup(m) => Some(m.value),
        other => panic!("{other:?}"),
    }
}

fn definitions(client: &mut Client, uri: &Url, position: Position) -> Vec<Location> {
    let answer = client
        .request::<GotoDefinition>(GotoDefinitionParams {
            text_document_position_params: at(uri, position),
            work_done_progress_params: Default::default(),
            partial_result_params: Default::default(),
        })
        .unwrap();
    match answer {
        None => Vec::new(),
        Some(GotoDefinitionResponse::Scalar(l)) => vec![l],
        Some(GotoDefinitionResponse::Array(ls)) => ls,
        Some(GotoDefinitionResponse::Link(_)) => panic!("links are not sent"),
    }
}

fn references(client: &mut Client, uri: &Url, position: Position, declaration: bool) -> Vec<Location> {
    client
        .request::<References>(ReferenceParams {
            text_document_position: at(uri, position),
            context: ReferenceContext { include_declaration: declaration },
            work_done_progress_params: Default::default(),
            partial_result_params: Default::default(),
        })
        .unwrap()
        .unwrap_or_default()
}

#[test]
fn hover_shows_definitions_ports_and_what_references_name() {
    let (mut client, uri, text) = opened();
    // On a node: its nodedef, node group, doc, inputs with defaults, outputs.
    let node = hover_text(&mut client, &uri, position_of(&text, "<add name=\"sum\"", 0, 2)).unwrap();
    for expected in
        ["ND_add_float", "nodegroup `math`", "Adds two values.", "| in1 | `float` | `0.0` |", "`out` : `float`"]
    {
        assert!(node.contains(expected), "{expected} missing from:\n{node}");
    }
    // On an input: its type, its declaration's default, what it connects to.
    let input = hover_text(&mut client, &uri, position_of(&text, "<input name=\"in1\"", 0, 3)).unwrap();
    assert!(input.contains("`g/sum/in1` : `float`"), "{input}");
    assert!(input.contains("default `0.0`"), "{input}");
    assert!(input.contains("connected to node `g/c`"), "{input}");
    // A uniform input with an enum.
    let grain = text.replace(
        "<noise name=\"grain\" type=\"float\" />",
        "<noise name=\"grain\" type=\"float\"><input name=\"mode\" type=\"string\" value=\"fine\" /></noise>",
    );
    client.change(&uri, 2, &grain);
    client.diagnostics(&uri, Some(2));
    let mode = hover_text(&mut client, &uri, position_of(&grain, "name=\"mode\"", 0, 7)).unwrap();
    assert!(mode.contains("uniform") && mode.contains("one of: fast,fine") && mode.contains("value `fine`"), "{mode}");
    client.change(&uri, 3, &text);
    client.diagnostics(&uri, Some(3));
    // On a reference: what it names.
    let named = hover_text(&mut client, &uri, position_of(&text, "nodename=\"c\"", 0, 10)).unwrap();
    assert!(named.contains("`nodename` names constant `g/c` (float)"), "{named}");
    let iface = hover_text(&mut client, &uri, position_of(&text, "interfacename=\"gain\"", 0, 16)).unwrap();
    assert!(iface.contains("names input `g/gain`"), "{iface}");
    let graph = hover_text(&mut client, &uri, position_of(&text, "nodegraph=\"g\"", 0, 11)).unwrap();
    assert!(graph.contains("names nodegraph `g`"), "{graph}");
    client.shutdown();
}

#[test]
fn definition_follows_connections_and_definitions() {
    let (mut client, uri, text) = opened();
    let name_of = |needle: &str| {
        let p = position_of(&text, needle, 0, needle.find('"').unwrap() + 1);
        Position::new(p.line, p.character)
    };
    // A connection to the node it names.
    let to_c = definitions(&mut client, &uri, position_of(&text, "nodename=\"c\"", 0, 10));
    assert_eq!(to_c.len(), 1);
    assert_eq!(to_c[0].uri, uri);
    assert_eq!(to_c[0].range.start, name_of("name=\"c\""));
    // An interface binding to the interface input.
    let to_gain = definitions(&mut client, &uri, position_of(&text, "interfacename=\"gain\"", 0, 16));
    assert_eq!(to_gain[0].range.start, name_of("name=\"gain\""));
    // A nodegraph + output connection: to the graph, and to its output.
    let to_g = definitions(&mut client, &uri, position_of(&text, "nodegraph=\"g\"", 0, 11));
    assert_eq!(to_g[0].range.start, name_of("name=\"g\""));
    let to_out = definitions(&mut client, &uri, position_of(&text, "output=\"out\" />\n  </double>", 0, 9));
    assert_eq!(to_out[0].range.start, name_of("name=\"out\" type=\"float\" nodename=\"sum\""));
    // A node's category: to the nodedef in the library file that declares it.
    let to_nodedef = definitions(&mut client, &uri, position_of(&text, "<double", 0, 3));
    assert_eq!(to_nodedef.len(), 1);
    let library_file = fixtures().join("library/stdlib/defs.mtlx");
    assert_eq!(to_nodedef[0].uri.to_file_path().unwrap(), library_file);
    let library_text = std::fs::read_to_string(&library_file).unwrap();
    let p = position_of(&library_text, "name=\"ND_double_float\"", 0, 6);
    assert_eq!(to_nodedef[0].range.start, p);
    // A functional nodegraph to its nodedef, and back.
    let to_def = definitions(&mut client, &uri, position_of(&text, "name=\"NG_halve_float\"", 0, 8));
    assert_eq!(to_def[0].range.start, name_of("name=\"ND_halve_float\""));
    let to_graph = definitions(&mut client, &uri, position_of(&text, "name=\"ND_halve_float\"", 0, 8));
    assert_eq!(to_graph.len(), 1);
    assert_eq!(to_graph[0].range.start, name_of("name=\"NG_halve_float\""));
    // Nothing to go to from a value.
    assert!(definitions(&mut client, &uri, position_of(&text, "value=\"0.5\"", 0, 8)).is_empty());
    client.shutdown();
}

#[test]
fn references_list_the_downstream_ports() {
    let (mut client, uri, text) = opened();
    // The node c is read by g/sum/in1.
    let readers = references(&mut client, &uri, position_of(&text, "name=\"c\"", 0, 6), false);
    assert_eq!(readers.len(), 1, "{readers:?}");
    assert_eq!(readers[0].range.start, position_of(&text, "nodename=\"c\"", 0, 10));
    // With the declaration, from a reference to it.
    let both = references(&mut client, &uri, position_of(&text, "nodename=\"c\"", 0, 10), true);
    assert_eq!(both.len(), 2);
    // The interface input gain, across the graph's boundary.
    let gain = references(&mut client, &uri, position_of(&text, "name=\"gain\"", 0, 6), false);
    assert_eq!(gain.len(), 1);
    assert_eq!(gain[0].range.start, position_of(&text, "interfacename=\"gain\"", 0, 15));
    // The nodegraph g and its output out, read from outside.
    let graph = references(&mut client, &uri, position_of(&text, "name=\"g\"", 0, 6), false);
    assert_eq!(graph.len(), 1);
    assert_eq!(graph[0].range.start, position_of(&text, "nodegraph=\"g\"", 0, 11));
    let out =
        references(&mut client, &uri, position_of(&text, "name=\"out\" type=\"float\" nodename=\"sum\"", 0, 6), false);
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].range.start, position_of(&text, "output=\"out\" />\n  </double>", 0, 8));
    client.shutdown();
}

#[test]
fn document_symbols_outline_graphs_nodes_and_ports() {
    let (mut client, uri, text) = opened();
    let answer = client
        .request::<DocumentSymbolRequest>(DocumentSymbolParams {
            text_document: TextDocumentIdentifier::new(uri.clone()),
            work_done_progress_params: Default::default(),
            partial_result_params: Default::default(),
        })
        .unwrap()
        .unwrap();
    let DocumentSymbolResponse::Nested(symbols) = answer else { panic!("nested symbols expected") };
    let names: Vec<&str> = symbols.iter().map(|s| s.name.as_str()).collect();
    // The included file's constant is not in this file's outline.
    assert_eq!(names, ["g", "twice", "ND_halve_float", "NG_halve_float", "result"]);
    let g = &symbols[0];
    let children: Vec<&str> = g.children.as_ref().unwrap().iter().map(|s| s.name.as_str()).collect();
    assert_eq!(children, ["gain", "c", "sum", "split", "grain", "out"]);
    // The graph's range runs from its start tag to its end tag.
    assert_eq!(g.range.start, position_of(&text, "<nodegraph name=\"g\"", 0, 0));
    assert_eq!(g.range.end, position_of(&text, "</nodegraph>", 0, "</nodegraph>".len()));
    assert_eq!(g.selection_range.start, position_of(&text, "name=\"g\"", 0, 6));
    let sum = &g.children.as_ref().unwrap()[2];
    assert_eq!(sum.detail.as_deref(), Some("add : float"));
    assert_eq!(sum.children.as_ref().unwrap().len(), 2);
    client.shutdown();
}

#[test]
fn the_diagram_command_draws_the_element_under_the_cursor() {
    let (mut client, uri, text) = opened();
    let mut run = |position: Position, format: &str| {
        client
            .request::<ExecuteCommand>(ExecuteCommandParams {
                command: "mtlx.diagram".into(),
                arguments: vec![serde_json::json!({"uri": uri, "position": position, "format": format})],
                work_done_progress_params: Default::default(),
            })
            .unwrap()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap()
    };
    let mermaid = run(position_of(&text, "<add name=\"sum\"", 0, 2), "mermaid");
    assert!(mermaid.starts_with("flowchart") || mermaid.starts_with("graph"), "{mermaid}");
    assert!(mermaid.contains("g/sum") && mermaid.contains("g/c"), "{mermaid}");
    assert!(!mermaid.contains("twice"), "only what is upstream of the node: {mermaid}");
    let svg = run(position_of(&text, "<output name=\"result\"", 0, 2), "svg");
    assert!(svg.contains("<svg") && svg.contains("twice"), "{svg}");
    let refused = client.raw_request(
        "workspace/executeCommand",
        serde_json::json!({"command": "mtlx.diagram", "arguments": [{"uri": uri, "format": "png"}]}),
    );
    assert!(refused.response_result.is_err());
    client.shutdown();
}
