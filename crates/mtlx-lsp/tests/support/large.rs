//! The large document both the tests and the diagnostics benchmark edit
//! (the benchmark includes this file by path).

/// A document of about `bytes` bytes: one nodegraph of chained nodes.
pub fn large_document(bytes: usize) -> String {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<materialx version=\"1.39\">\n  <nodegraph name=\"big\">\n");
    text.push_str("    <constant name=\"n0\" type=\"float\">\n      <input name=\"value\" type=\"float\" value=\"1\" />\n    </constant>\n");
    let mut i = 1;
    while text.len() < bytes {
        text.push_str(&format!(
            "    <add name=\"n{i}\" type=\"float\">\n      <input name=\"in1\" type=\"float\" nodename=\"n{}\" />\n      \
             <input name=\"in2\" type=\"float\" value=\"0.5\" />\n    </add>\n",
            i - 1
        ));
        i += 1;
    }
    text.push_str(&format!(
        "    <output name=\"out\" type=\"float\" nodename=\"n{}\" />\n  </nodegraph>\n</materialx>\n",
        i - 1
    ));
    text
}
