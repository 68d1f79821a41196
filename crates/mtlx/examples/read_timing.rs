//! Times reading documents in-process, for bench/read_vs_materialx.py:
//! `read_timing [--disk] [--path fast|indexed|quick-xml|tokenize|scan|clone] REPEATS FILE...`
//! prints the best time per pass, in seconds, over REPEATS passes that each
//! read every FILE from memory, or with `--disk` from disk through
//! [`mtlx::read_file`] (as MaterialX's `readFromXmlFile` does; `fast` and
//! `indexed` only).
//!
//! `fast` (the default) is the reader as it is used: the fast scanner, with
//! quick-xml for what it declines; `indexed` adds the first look-up by name,
//! which builds the name index that reading leaves to it (MaterialX builds
//! its child maps while reading). `quick-xml` is the quick-xml path alone,
//! and `tokenize` quick-xml's tokenizer with its attribute iterator and
//! nothing built: the floor of a reader on quick-xml. `scan` is the fast
//! scanner alone (UTF-8 check included), building nothing, and `clone` the
//! copy of the bytes that every `fast` and `quick-xml` pass makes, so that
//! what building the document costs can be told apart.

use mtlx::{ReadOptions, read_bytes};
use std::path::PathBuf;
use std::time::Instant;

const USAGE: &str = "usage: read_timing [--disk] [--path fast|indexed|quick-xml|tokenize|scan|clone] REPEATS FILE...";

fn tokenize(bytes: &[u8]) {
    let mut reader = quick_xml::Reader::from_reader(bytes);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) | Err(_) => break,
            Ok(quick_xml::events::Event::Start(s) | quick_xml::events::Event::Empty(s)) => {
                for a in s.attributes().flatten() {
                    std::hint::black_box(a.value);
                }
            }
            Ok(e) => {
                std::hint::black_box(e);
            }
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).peekable();
    let mut path = String::from("fast");
    let mut disk = false;
    loop {
        match args.peek().map(String::as_str) {
            Some("--path") => {
                args.next();
                path = args.next().ok_or(USAGE)?;
            }
            Some("--disk") => {
                args.next();
                disk = true;
            }
            _ => break,
        }
    }
    if disk && !matches!(path.as_str(), "fast" | "indexed") {
        return Err(USAGE.into());
    }
    let repeats: usize = args.next().ok_or(USAGE)?.parse()?;
    let files: Vec<(PathBuf, Vec<u8>)> =
        args.map(|p| std::fs::read(&p).map(|b| (PathBuf::from(p), b))).collect::<Result<_, _>>()?;
    let options = ReadOptions::default().with_allow_outside_includes(true);
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        for (file, bytes) in &files {
            if disk {
                // The document is dropped inside the pass, as MaterialX's is.
                let doc = mtlx::read_file(file, &options).ok();
                if path == "indexed" {
                    std::hint::black_box(doc.as_ref().map(mtlx::Document::index_names));
                }
                std::hint::black_box(doc);
                continue;
            }
            match path.as_str() {
                "fast" => {
                    std::hint::black_box(read_bytes(bytes.clone(), file, &options).ok());
                }
                "indexed" => {
                    let doc = read_bytes(bytes.clone(), file, &options).ok();
                    std::hint::black_box(doc.as_ref().map(mtlx::Document::index_names));
                }
                "quick-xml" => {
                    std::hint::black_box(mtlx::internals::read_bytes_quick_xml(bytes.clone(), file, &options).ok());
                }
                "tokenize" => tokenize(bytes),
                "scan" => {
                    let text = std::str::from_utf8(bytes).unwrap_or("");
                    std::hint::black_box(mtlx::internals::scan_fast_only(text));
                }
                "clone" => {
                    std::hint::black_box(bytes.clone());
                }
                _ => return Err(USAGE.into()),
            }
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!("{best}");
    Ok(())
}
