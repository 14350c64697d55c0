//! `adhdp-run package`: a controller FMU for the plant an interface file describes, FMI 2.0 and
//! FMI 3.0, made from the built ADHDPController FMUs without a Rust toolchain: the same library
//! under the packaged model identifier, the model descriptions of the interface, and the file
//! itself in resources/, which the library reads when instantiated.

use std::path::{Path, PathBuf};

use fmu_pack::Entry;

/// The built controller every package copies its library from.
const LIBRARY_FMU: &str = "ADHDPController";

/// Writes `<out>/<Id>.fmu` and `<out>/<Id>-fmi3.fmu` for `interface`, taking the library of
/// `<from>/ADHDPController.fmu` and `<from>/ADHDPController-fmi3.fmu` (every platform they
/// carry); returns the paths written.
pub fn run(interface: &Path, from: &Path, out: &Path) -> Result<Vec<PathBuf>, String> {
    let text = std::fs::read_to_string(interface).map_err(|e| format!("cannot read {}: {e}", interface.display()))?;
    let package = learning_controller::package(&text).map_err(|e| format!("{}: {e}", interface.display()))?;
    for warning in &package.warnings {
        eprintln!("warning: {}: {warning} (docs/learners.md#options)", interface.display());
    }
    let id = package.model_identifier;
    let mut written = Vec::new();
    for (suffix, xml) in [("", package.fmi2), ("-fmi3", package.fmi3)] {
        let source = from.join(format!("{LIBRARY_FMU}{suffix}.fmu"));
        let mut entries =
            vec![Entry { name: "modelDescription.xml".into(), bytes: xml.into_bytes(), executable: false }];
        let mut libraries = 0;
        for e in fmu_pack::read_archive(&source).map_err(|e| format!("{e} (scripts/build writes it)"))? {
            let Some((platform, file)) = e.name.strip_prefix("binaries/").and_then(|p| p.split_once('/')) else {
                continue;
            };
            let Some(ext) = file.strip_prefix(LIBRARY_FMU).filter(|ext| ext.starts_with('.')) else { continue };
            entries.push(Entry { name: format!("binaries/{platform}/{id}{ext}"), ..e });
            libraries += 1;
        }
        if libraries == 0 {
            return Err(format!("{}: no binaries/<platform>/{LIBRARY_FMU}.* library", source.display()));
        }
        entries.push(Entry {
            name: format!("resources/{}", learning_controller::INTERFACE_FILE),
            bytes: text.clone().into_bytes(),
            executable: false,
        });
        let path = out.join(format!("{id}{suffix}.fmu"));
        fmu_pack::write_archive(&path, &entries)?;
        written.push(path);
    }
    Ok(written)
}
