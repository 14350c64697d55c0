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

/// How a packer ends: "wrote PATH" on stdout, or `tool: error` on stderr and exit status 1.
pub fn exit_with(tool: &str, result: Result<std::path::PathBuf, impl std::fmt::Display>) {
    match result {
        Ok(path) => println!("wrote {}", path.display()),
        Err(e) => {
            eprintln!("{tool}: {e}");
            std::process::exit(1);
        }
    }
}

/// Writes `entries` in their order to the archive `out`: into a file beside it, renamed over
/// `out` once complete, and removed if anything fails.
pub fn write_archive(out: &Path, entries: &[Entry]) -> Result<(), String> {
    let at = |e: &dyn std::fmt::Display| format!("{}: {e}", out.display());
    if out.is_dir() {
        return Err(at(&"is a directory; an archive cannot be written there"));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| at(&e))?;
    }
    let tmp = out.with_extension("tmp");
    let written = write_zip(&tmp, entries).and_then(|()| std::fs::rename(&tmp, out).map_err(|e| e.to_string()));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written.map_err(|e| at(&e))
}

fn write_zip(path: &Path, entries: &[Entry]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for entry in entries {
        let options = if entry.executable { options.unix_permissions(0o755) } else { options };
        zip.start_file(entry.name.as_str(), options).map_err(|e| e.to_string())?;
        zip.write_all(&entry.bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?.sync_all().map_err(|e| e.to_string())
}

/// Writes several archives, all or none: each into a folder of its own inside `dir` (created if
/// missing), then moved into place, each target that existed set aside first and put back if a
/// move fails. On failure nothing of it is left: no archive, no temporary file, and no `dir` that
/// this call created.
pub fn write_all(dir: &Path, archives: &[(std::path::PathBuf, Vec<Entry>)]) -> Result<(), String> {
    let created = first_missing(dir);
    let result = std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))
        .and_then(|()| write_all_into(dir, archives));
    if result.is_err()
        && let Some(created) = created
    {
        let _ = std::fs::remove_dir_all(created);
    }
    result
}

/// The outermost folder of `dir` that does not exist yet, if any.
fn first_missing(dir: &Path) -> Option<std::path::PathBuf> {
    let mut missing = None;
    for ancestor in dir.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if ancestor.exists() {
            break;
        }
        missing = Some(ancestor.to_path_buf());
    }
    missing
}

fn write_all_into(dir: &Path, archives: &[(std::path::PathBuf, Vec<Entry>)]) -> Result<(), String> {
    let staging = tempfile::Builder::new()
        .prefix(".packaging-")
        .tempdir_in(dir)
        .map_err(|e| format!("{}: cannot make a folder to write in: {e}", dir.display()))?;
    for (k, (target, entries)) in archives.iter().enumerate() {
        if target.is_dir() {
            return Err(format!("{}: is a directory; an archive cannot be written there", target.display()));
        }
        write_archive(&staging.path().join(format!("{k}.new")), entries)?;
    }
    // (target, where its former file was set aside) for each target moved into place.
    let mut placed: Vec<(&Path, Option<std::path::PathBuf>)> = Vec::new();
    for (k, (target, _)) in archives.iter().enumerate() {
        match place(staging.path(), k, target) {
            Ok(former) => placed.push((target, former)),
            Err(e) => {
                for (target, former) in placed.iter().rev() {
                    let _ = match former {
                        Some(former) => std::fs::rename(former, target),
                        None => std::fs::remove_file(target),
                    };
                }
                return Err(e);
            }
        }
    }
    Ok(())
}

/// Moves the `k`th archive written in `staging` to `target`, setting aside the file that was
/// there; returns where it was set aside.
fn place(staging: &Path, k: usize, target: &Path) -> Result<Option<std::path::PathBuf>, String> {
    let at = |e: std::io::Error| format!("{}: {e}", target.display());
    let former = staging.join(format!("{k}.former"));
    let set_aside = target.exists();
    if set_aside {
        std::fs::rename(target, &former).map_err(at)?;
    }
    if let Err(e) = std::fs::rename(staging.join(format!("{k}.new")), target) {
        if set_aside {
            let _ = std::fs::rename(&former, target);
        }
        return Err(at(e));
    }
    Ok(set_aside.then_some(former))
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

/// One FMU from the FMUs of one model built on several platforms: every file but the binaries
/// must be byte-identical in all of them (the model description, the resources: one source, one
/// build per platform), and each platform folder of `binaries/` may come from one input only.
/// The entries come in a fixed order: the model description, the binaries by path, the rest in
/// the first input's order; the message names the file and the inputs that disagree.
pub fn merge_platforms(inputs: &[&Path]) -> Result<Vec<Entry>, String> {
    let Some(first) = inputs.first() else {
        return Err("merging needs at least one FMU".into());
    };
    let is_binary = |e: &Entry| e.name.starts_with("binaries/");
    let mut shared: Option<Vec<Entry>> = None;
    // (platform folder, entry, the index of the input it came from)
    let mut binaries: Vec<(String, Entry, usize)> = Vec::new();
    for (i, &input) in inputs.iter().enumerate() {
        let (bins, rest): (Vec<Entry>, Vec<Entry>) = read_archive(input)?.into_iter().partition(is_binary);
        if bins.is_empty() {
            return Err(format!("{}: no binaries/", input.display()));
        }
        match &shared {
            None => {
                if !rest.iter().any(|e| e.name == "modelDescription.xml") {
                    return Err(format!("{}: no modelDescription.xml", input.display()));
                }
                shared = Some(rest);
            }
            Some(base) => {
                let names = |v: &[Entry]| v.iter().map(|e| e.name.clone()).collect::<Vec<_>>();
                if names(base) != names(&rest) {
                    return Err(format!(
                        "{} and {} hold different files besides binaries/: {:?} against {:?}",
                        first.display(),
                        input.display(),
                        names(base),
                        names(&rest)
                    ));
                }
                if let Some((a, _)) = rest.iter().zip(base).find(|(a, b)| a.bytes != b.bytes) {
                    return Err(format!("{} differs between {} and {}", a.name, first.display(), input.display()));
                }
            }
        }
        for bin in bins {
            let folder = bin.name.split('/').nth(1).unwrap_or_default().to_owned();
            if let Some((_, _, other)) = binaries.iter().find(|(f, _, from)| *f == folder && *from != i) {
                let other = inputs[*other].display();
                return Err(format!("binaries/{folder} is in both {other} and {}", input.display()));
            }
            binaries.push((folder, bin, i));
        }
    }
    binaries.sort_by(|a, b| a.1.name.cmp(&b.1.name));
    let mut rest = shared.expect("one input at least");
    let description = rest.remove(rest.iter().position(|e| e.name == "modelDescription.xml").expect("checked"));
    let mut merged = vec![description];
    merged.extend(binaries.into_iter().map(|(_, e, _)| e));
    merged.extend(rest);
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &[u8] = b"<fmiModelDescription/>";

    /// An FMU in `dir` with the model description `md`, one library and, with `resource`, one resource.
    fn fmu(dir: &Path, file: &str, md: &[u8], library: Option<(&str, &[u8])>, resource: bool) -> std::path::PathBuf {
        let entry =
            |name: &str, bytes: &[u8], executable| Entry { name: name.into(), bytes: bytes.to_vec(), executable };
        let mut entries = vec![entry("modelDescription.xml", md, false)];
        entries.extend(library.map(|(name, bytes)| entry(name, bytes, true)));
        if resource {
            entries.push(entry("resources/weights.json", b"{}", false));
        }
        let path = dir.join(file);
        write_archive(&path, &entries).unwrap();
        path
    }

    fn names(entries: &[Entry]) -> Vec<&str> {
        entries.iter().map(|e| e.name.as_str()).collect()
    }

    #[test]
    fn merging_keeps_every_platform_and_refuses_what_disagrees() {
        let dir = std::env::temp_dir().join(format!("fmu-pack-merge-{}", std::process::id()));
        let linux = fmu(&dir, "l.fmu", MD, Some(("binaries/linux64/M.so", b"elf")), true);
        let win = fmu(&dir, "w.fmu", MD, Some(("binaries/win64/M.dll", b"pe")), true);
        let mac = fmu(&dir, "m.fmu", MD, Some(("binaries/darwin64/M.dylib", b"macho")), true);
        let merged = merge_platforms(&[&win, &linux, &mac]).unwrap();
        assert_eq!(
            names(&merged),
            [
                "modelDescription.xml",
                "binaries/darwin64/M.dylib",
                "binaries/linux64/M.so",
                "binaries/win64/M.dll",
                "resources/weights.json"
            ]
        );
        assert_eq!(merged[2].bytes, b"elf");
        assert!(merged[1].executable && !merged[4].executable);
        // The order of the inputs does not matter.
        assert_eq!(names(&merge_platforms(&[&mac, &win, &linux]).unwrap()), names(&merged));

        let other_md = fmu(&dir, "o.fmu", b"<other/>", Some(("binaries/win64/M.dll", b"pe")), true);
        let e = merge_platforms(&[&linux, &other_md]).err().unwrap();
        assert!(e.starts_with("modelDescription.xml differs between") && e.contains("o.fmu"), "{e}");
        let no_resource = fmu(&dir, "n.fmu", MD, Some(("binaries/win64/M.dll", b"pe")), false);
        assert!(merge_platforms(&[&linux, &no_resource]).err().unwrap().contains("different files besides binaries/"));
        let twice = fmu(&dir, "t.fmu", MD, Some(("binaries/linux64/M.so", b"elf2")), true);
        let e = merge_platforms(&[&linux, &twice]).err().unwrap();
        assert!(e.starts_with("binaries/linux64 is in both") && e.contains("l.fmu") && e.contains("t.fmu"), "{e}");
        // The same build given twice.
        assert!(merge_platforms(&[&linux, &linux]).err().unwrap().starts_with("binaries/linux64 is in both"));
        let bare = fmu(&dir, "b.fmu", MD, None, true);
        assert!(merge_platforms(&[&bare]).err().unwrap().ends_with("b.fmu: no binaries/"));
        assert!(merge_platforms(&[]).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
