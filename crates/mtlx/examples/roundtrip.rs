fn main() {
    let mut failures = 0;
    for path in std::env::args().skip(1) {
        match mtlx::read_file(&path, &mtlx::ReadOptions::default()) {
            Ok(doc) => {
                let out = mtlx::write_string(&doc, &mtlx::WriteOptions::default());
                let golden = path.replace("materialx-1.39.5/resources", "golden/resources").replace(".mtlx", ".json");
                let g: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&golden).unwrap()).unwrap();
                let want = g["read"]["xml"].as_str().unwrap();
                if out != want {
                    failures += 1;
                    println!("DIFF {path}");
                }
                let els: Vec<serde_json::Value> = doc.all_elements().map(|e| serde_json::json!([doc.path(e), doc.category(e), doc.attribute(e, "type").unwrap_or("")])).collect();
                if serde_json::Value::Array(els) != g["read"]["elements"] { println!("ELEMENTS {path}"); }
            }
            Err(e) => { failures += 1; println!("ERR {path}: {e}"); }
        }
    }
    println!("failures {failures}");
}
