//! Embeds the English message catalogue, web/src/lib/catalogue/en.json, the one source of every
//! error and warning text: `Error` and `Warning` write their `Display` from it, and the web UI
//! writes its messages from the same file. Only the `error.*` and `warning.*` keys are kept.

use std::path::PathBuf;
use std::{env, fs};

fn main() {
    let dir = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let path = dir.join("../../web/src/lib/catalogue/en.json");
    println!("cargo:rerun-if-changed={}", path.display());
    let text = fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the catalogue {}: {e}", path.display()));
    let json: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{} is not a JSON object: {e}", path.display()));
    let mut entries: Vec<(&String, &str)> = json
        .iter()
        .filter(|(k, _)| k.starts_with("error.") || k.starts_with("warning."))
        .map(|(k, v)| {
            (
                k,
                v.as_str().unwrap_or_else(|| panic!("{k} is not a string")),
            )
        })
        .collect();
    entries.sort();
    let mut out = String::from(
        "/// `(key, English template)`, sorted by key, from web/src/lib/catalogue/en.json.\n\
         pub(crate) static CATALOGUE: &[(&str, &str)] = &[\n",
    );
    for (k, v) in entries {
        out.push_str(&format!("    ({k:?}, {v:?}),\n"));
    }
    out.push_str("];\n");
    let target = PathBuf::from(env::var_os("OUT_DIR").unwrap_or_default()).join("catalogue.rs");
    fs::write(&target, out).unwrap_or_else(|e| panic!("{}: {e}", target.display()));
}
