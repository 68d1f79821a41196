//! Traversal on whatever reads: upstream from every root and every node,
//! downstream from every node, through definitions too; cycles end walks
//! with an error, never a loop.
#![no_main]

mod common;

common::structured_mutator!();

use libfuzzer_sys::fuzz_target;
use mtlx::ElementKind;
use mtlx::traverse::{Downstream, Upstream, UpstreamOptions, roots};

fuzz_target!(|data: &[u8]| {
    let Some(doc) = common::document(data) else { return };
    let nodes: Vec<_> = doc.all_elements().filter(|&e| doc.kind(e) == ElementKind::Node).collect();
    for into_definitions in [false, true] {
        let options = UpstreamOptions::default().with_into_definitions(into_definitions);
        for &start in roots(&doc).iter().chain(&nodes) {
            for edge in Upstream::new(&doc, start, options) {
                if edge.is_err() {
                    break;
                }
            }
        }
    }
    for &node in &nodes {
        let mut walk = Downstream::new(&doc, node);
        let _ = walk.ports().len();
        for _ in walk.by_ref() {}
    }
});
