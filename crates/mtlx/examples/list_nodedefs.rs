//! Lists the definition each node of a document resolves to (the library
//! example of the README): `cargo run -p mtlx --example list_nodedefs FILE`.

use mtlx::{ReadOptions, library, read_file};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "examples/tiled_brass.mtlx".to_owned());
    let mut doc = read_file(&path, &ReadOptions::default())?;
    doc.set_library(Some(library::load_shared(&library::default_library_dirs())?));
    for node in doc.nodes() {
        let nodedef = node.nodedef().map(|nd| nd.name());
        println!("{} -> {}", node.path(), nodedef.unwrap_or("(no definition)"));
    }
    Ok(())
}
