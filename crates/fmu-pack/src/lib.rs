//! Writing and reading FMU and SSP archives: entries in a fixed order with a fixed timestamp, so
//! that equal inputs give byte-identical archives, written beside the target and renamed, so that
//! a failed write never leaves a broken archive.

use std::io::{Read, Write};
use std::path::Path;

use zip::write::SimpleFileOptions;

/// One file of an archive: its path inside, its bytes, and whether it is a shared library.
pub struct Entry {
    pub name: String,
    pub bytes: Vec<u8>,
    pub executable: bool,
}

/// Writes `entries` in their order to the archive `out`.
pub fn write_archive(out: &Path, entries: &[Entry]) -> Result<(), String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", out.display());
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| at(&e))?;
    }
    let tmp = out.with_extension("tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| at(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for entry in entries {
        let options = if entry.executable { options.unix_permissions(0o755) } else { options };
        zip.start_file(entry.name.as_str(), options).map_err(|e| at(&e))?;
        zip.write_all(&entry.bytes).map_err(|e| at(&e))?;
    }
    zip.finish().map_err(|e| at(&e))?;
    std::fs::rename(&tmp, out).map_err(|e| at(&e))
}

/// Every file of the archive `path`, in its order (directories left out).
pub fn read_archive(path: &Path) -> Result<Vec<Entry>, String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| at(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| at(&e))?;
    let mut entries = Vec::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).map_err(|e| at(&e))?;
        if f.is_dir() {
            continue;
        }
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).map_err(|e| at(&e))?;
        let executable = f.unix_mode().is_some_and(|m| m & 0o111 != 0);
        let name = f.name().map_err(|e| at(&e))?.into_owned();
        entries.push(Entry { name, bytes, executable });
    }
    Ok(entries)
}
