//! Document symbols: the outline of nodegraphs, nodes, nodedefs, inputs
//! and outputs written in the document's own file.

use crate::extent::extent;
use crate::model::Model;
use crate::requests::{Context, Failure};
use lsp_types::{DocumentSymbol, DocumentSymbolParams, DocumentSymbolResponse, SymbolKind};
use mtlx::{ElementId, ElementKind, Origin};

/// `textDocument/documentSymbol`.
pub fn document_symbols(cx: &Context, p: DocumentSymbolParams) -> Result<Option<DocumentSymbolResponse>, Failure> {
    let model = cx.model(&p.text_document.uri)?;
    Ok(Some(DocumentSymbolResponse::Nested(outline(&model, model.doc.root()))))
}

/// The symbols of the children of `parent`.
pub fn outline(model: &Model, parent: ElementId) -> Vec<DocumentSymbol> {
    let doc = &model.doc;
    doc.children(parent)
        .filter_map(|id| {
            let kind = match doc.kind(id) {
                ElementKind::NodeGraph => SymbolKind::NAMESPACE,
                ElementKind::Node => SymbolKind::FUNCTION,
                ElementKind::NodeDef => SymbolKind::INTERFACE,
                ElementKind::Input => SymbolKind::FIELD,
                ElementKind::Output => SymbolKind::PROPERTY,
                _ => return None,
            };
            let tag = doc.origin(id).filter(|o| Model::is_own(*o))?;
            let whole = extent(doc, id).map_or(tag, |span| Origin { file: tag.file, span });
            let selection = doc.name_origin(id).filter(|o| Model::is_own(*o)).unwrap_or(tag);
            let detail = match doc.attribute(id, "type") {
                Some(t) => format!("{} : {t}", doc.category(id)),
                None => doc.category(id).to_owned(),
            };
            let children = outline(model, id);
            #[allow(deprecated)]
            Some(DocumentSymbol {
                name: doc.name(id).to_owned(),
                detail: Some(detail),
                kind,
                tags: None,
                deprecated: None,
                range: model.range(whole),
                selection_range: model.range(selection),
                children: (!children.is_empty()).then_some(children),
            })
        })
        .collect()
}
