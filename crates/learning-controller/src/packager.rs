//! The packager: a controller FMU for the plant an interface file describes, FMI 2.0 and FMI 3.0,
//! made from the built ADHDPController FMUs without a Rust toolchain: the same library under the
//! packaged model identifier, the model descriptions of the interface ([`package`]), and the file
//! itself in resources/, which the library reads when instantiated. `adhdp-run package` and the
//! wheel's `pendubot-adhdp-package` run it (feature `packager`).
//!
//! All or nothing: both FMUs are written into a folder of their own inside `--out` and moved into
//! place only once both are complete; a failure leaves `--out` as it was. The packager never
//! writes over the library FMUs it reads, and over a file that is not a controller it packaged
//! only when told `--force`.

use std::path::{Path, PathBuf};

use fmu_pack::Entry;

use crate::{INTERFACE_FILE, package, read_interface};

/// The built controller every package copies its library from.
const LIBRARY_FMU: &str = "ADHDPController";

/// Writes `<out>/<Id>.fmu` and `<out>/<Id>-fmi3.fmu` for `interface`, taking the library of
/// `<from>/ADHDPController.fmu` and `<from>/ADHDPController-fmi3.fmu` (every platform they
/// carry); returns the paths written. `force` lets it write over files it did not package;
/// `warn` hears of each option the file sets to no effect ([`crate::Package::warnings`]), before anything
/// is written.
pub fn write_fmus(
    interface: &Path,
    from: &Path,
    out: &Path,
    force: bool,
    mut warn: impl FnMut(&str),
) -> Result<Vec<PathBuf>, String> {
    let text = read_interface(interface)?;
    let package = package(&text).map_err(|e| format!("{}: {e}", interface.display()))?;
    for warning in &package.warnings {
        warn(warning);
    }
    if out.exists() && !out.is_dir() {
        return Err(format!("--out {} is a file, not a directory: name the directory the FMUs go to", out.display()));
    }
    let id = &package.model_identifier;
    let mut archives = Vec::new();
    for (suffix, xml) in [("", &package.fmi2), ("-fmi3", &package.fmi3)] {
        let source = from.join(format!("{LIBRARY_FMU}{suffix}.fmu"));
        let target = out.join(format!("{id}{suffix}.fmu"));
        check_target(&target, &[&source, interface], force)?;
        let mut entries =
            vec![Entry { name: "modelDescription.xml".into(), bytes: xml.clone().into_bytes(), executable: false }];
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
            name: format!("resources/{}", INTERFACE_FILE),
            bytes: text.clone().into_bytes(),
            executable: false,
        });
        archives.push((target, entries));
    }
    fmu_pack::write_all(out, &archives)?;
    Ok(archives.into_iter().map(|(target, _)| target).collect())
}

/// Whether the packager may write `target`: not a directory, none of `inputs`, and, unless
/// `force`, absent or a controller it packaged (an FMU with a resources/ interface file).
fn check_target(target: &Path, inputs: &[&Path], force: bool) -> Result<(), String> {
    if target.is_dir() {
        return Err(format!("{} is a directory: remove it, or give another --out", target.display()));
    }
    if !target.exists() {
        return Ok(());
    }
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().is_ok_and(|b| a == b));
    if let Some(input) = inputs.iter().find(|input| same(target, input)) {
        return Err(format!(
            "{} would be written over {}, which this packaging reads: give another --out (or plant.name)",
            target.display(),
            input.display()
        ));
    }
    let packaged = fmu_pack::read_archive(target).is_ok_and(|entries| {
        let resource = format!("resources/{}", INTERFACE_FILE);
        entries.iter().any(|e| e.name == resource) && entries.iter().any(|e| e.name == "modelDescription.xml")
    });
    if !packaged && !force {
        return Err(format!(
            "{} exists and is not a controller this packager wrote: --force writes over it",
            target.display()
        ));
    }
    Ok(())
}
