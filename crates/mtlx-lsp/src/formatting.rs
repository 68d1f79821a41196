//! Formatting: the document as `mtlx fmt` writes it, as one edit of the
//! whole text (none when it is formatted already).

use crate::model::Model;
use crate::rename::current;
use crate::requests::{Context, Failure};
use lsp_types::{DocumentFormattingParams, Position, Range, TextEdit};

/// `textDocument/formatting`.
pub fn format(cx: &Context, p: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>, Failure> {
    let model = current(cx, &p.text_document.uri)?;
    let text = mtlx::write_string(&model.doc, &mtlx::WriteOptions::default());
    Ok(Some(replace_all(&model, text).into_iter().collect()))
}

/// One edit replacing the whole of the model's text by `text`; `None` when
/// they are the same.
pub fn replace_all(model: &Model, text: String) -> Option<TextEdit> {
    if text.as_bytes() == model.text() {
        return None;
    }
    let end = model.position(model.text().len());
    Some(TextEdit { range: Range { start: Position::new(0, 0), end }, new_text: text })
}
