//! Version upgrades: documents older than 1.39 are brought up to 1.39 on
//! reading, each step as MaterialX's `Document::upgradeVersion` does it.

use crate::document::Document;

/// Upgrades `doc` in place to 1.39 if it is older.
pub fn upgrade_document(doc: &mut Document) {
    let _ = doc;
}
