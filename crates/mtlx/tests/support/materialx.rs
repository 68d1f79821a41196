//! MaterialX's Python package, for the tests that compare with it: whether
//! it is installed, and the scripts beside this file that ask it questions.

use std::path::Path;
use std::process::{Command, Stdio};

/// Whether `python3` can import MaterialX (quietly: see [`available`]).
pub fn installed() -> bool {
    Command::new("python3").args(["-c", "import MaterialX"]).stderr(Stdio::null()).status().is_ok_and(|s| s.success())
}

/// Whether a test can ask MaterialX: `true` when its Python package is
/// installed; else `false` after a loud note that `skipped` is skipped,
/// except under `CI`, where its absence is a failure (as a missing corpus is).
pub fn available(skipped: &str) -> bool {
    require(installed(), std::env::var_os("CI").is_some(), skipped)
}

/// [`available`]'s decision, given whether MaterialX is installed and
/// whether the tests run under CI.
fn require(installed: bool, under_ci: bool, skipped: &str) -> bool {
    if !installed {
        if under_ci {
            panic!("MaterialX's Python package is not installed (python3 -m pip install materialx==1.39.5)");
        }
        eprintln!("SKIPPED: MaterialX's Python package is not installed; {skipped}");
    }
    installed
}

/// Runs `tests/support/<script>` with `request` as JSON on its stdin, and
/// returns the JSON it answers on stdout.
///
/// Python puts the script's folder first on its import path, so the
/// scripts import their shared module (`materialx_documents.py`) from
/// beside them whatever the working directory; `-B` keeps Python from
/// writing a bytecode cache into the source tree when they do.
pub fn run_script(script: &str, request: serde_json::Value) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/support").join(script);
    let mut child = Command::new("python3")
        .arg("-B")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 runs");
    let input = serde_json::to_vec(&request).unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // Written from another thread so that a large answer cannot block the request.
    let writer = std::thread::spawn(move || std::io::Write::write_all(&mut stdin, &input));
    let output = child.wait_with_output().expect("the MaterialX script finishes");
    writer.join().unwrap().expect("the request is written");
    assert!(output.status.success(), "the MaterialX script failed: {:?}", output.status);
    serde_json::from_slice(&output.stdout).expect("the MaterialX script answers JSON")
}

mod tests {
    use super::require;

    #[test]
    fn missing_materialx_is_skipped_outside_ci() {
        assert!(require(true, false, "nothing"));
        assert!(require(true, true, "nothing"));
        assert!(!require(false, false, "nothing (this is the skip's own test)"));
    }

    #[test]
    #[should_panic(expected = "MaterialX's Python package is not installed")]
    fn missing_materialx_fails_under_ci() {
        require(false, true, "nothing");
    }
}
