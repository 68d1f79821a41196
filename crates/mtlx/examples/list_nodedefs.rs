//! Lists the definition each node of a document resolves to (the library
//! example of the README): `cargo run -p mtlx --example list_nodedefs FILE`.

use mtlx::{Definitions, ElementKind, ReadOptions, library, read_file};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "examples/tiled_brass.mtlx".to_owned());
    let mut doc = read_file(&path, &ReadOptions::default())?;
    doc.set_library(Some(library::load_shared(&library::default_library_dirs())?));
    let defs = Definitions::of(&doc);
    for node in doc.all_elements().filter(|&e| doc.kind(e) == ElementKind::Node) {
        let nodedef = defs.nodedef(node).map(|nd| nd.element(&doc).name().to_owned());
        println!("{} -> {}", doc.path(node), nodedef.as_deref().unwrap_or("(no definition)"));
    }
    Ok(())
}
