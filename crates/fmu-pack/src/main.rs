//! Packs a modelDescription.xml and a shared library into an FMI 2.0 or 3.0 .fmu archive (the
//! standard is the XML's `fmiVersion`):
//!
//! ```text
//! fmu-pack <modelDescription.xml> <shared library> <output.fmu> [--resource <file>]...
//! ```
//!
//! or merges the FMUs of one model built on several platforms into one FMU with every platform's
//! binaries (`fmu_pack::merge_platforms`: the model description and resources must be identical):
//!
//! ```text
//! fmu-pack merge <output.fmu> <input.fmu>...
//! ```
//!
//! The library is stored as `binaries/<platform>/<modelIdentifier>.<ext>`, with the model
//! identifier read from the XML and the platform folder of its standard (`linux64`,
//! `x86_64-linux`), and each `--resource` file as `resources/<file name>`. Entries carry a fixed timestamp so that equal inputs give
//! byte-identical archives.

use std::path::{Path, PathBuf};

use quick_xml::events::Event;

#[derive(Debug, thiserror::Error)]
enum PackError {
    #[error(
        "usage: fmu-pack <modelDescription.xml> <shared library> <output.fmu> [--resource <file>]...\n   \
         or: fmu-pack merge <output.fmu> <input.fmu>..."
    )]
    Usage,
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("{0}: {1}")]
    Xml(PathBuf, String),
    #[error("{0}: no fmiVersion or no <CoSimulation modelIdentifier=...> element")]
    NoIdentifier(PathBuf),
    #[error("no FMI {0} platform folder for {1}-{2}")]
    Platform(&'static str, &'static str, &'static str),
    #[error("{0}: fmiVersion is neither 2.0 nor 3.0")]
    Version(PathBuf),
    #[error("writing the archive {0}")]
    Write(String),
    #[error("{0}")]
    Merge(String),
}

/// The `fmiVersion` and the `modelIdentifier` of the first interface element.
fn model_identifier(xml_path: &Path, xml: &str) -> Result<(String, String), PackError> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut version = None;
    loop {
        match reader.read_event().map_err(|e| PackError::Xml(xml_path.into(), e.to_string()))? {
            Event::Start(e) | Event::Empty(e) => {
                let wanted = match e.name().as_ref() {
                    "fmiModelDescription" => "fmiVersion",
                    "CoSimulation" | "ModelExchange" => "modelIdentifier",
                    _ => continue,
                };
                for attr in e.attributes() {
                    let attr = attr.map_err(|e| PackError::Xml(xml_path.into(), e.to_string()))?;
                    if attr.key.as_ref() != wanted {
                        continue;
                    }
                    let value = attr.value.into_owned();
                    match version.take() {
                        None => version = Some(value),
                        Some(v) => return Ok((v, value)),
                    }
                }
            }
            Event::Eof => return Err(PackError::NoIdentifier(xml_path.into())),
            _ => {}
        }
    }
}

fn platform(fmi_version: &str) -> Result<&'static str, PackError> {
    use std::env::consts::{ARCH, OS};
    match (fmi_version, OS, ARCH) {
        // FMI 2.0 predates 64-bit ARM Linux; importers look in linux64 there too.
        ("2.0", "linux", "x86_64" | "aarch64") => Ok("linux64"),
        ("2.0", "macos", _) => Ok("darwin64"),
        ("2.0", "windows", "x86_64") => Ok("win64"),
        ("3.0", "linux", "x86_64") => Ok("x86_64-linux"),
        ("3.0", "linux", "aarch64") => Ok("aarch64-linux"),
        ("3.0", "macos", "x86_64") => Ok("x86_64-darwin"),
        ("3.0", "macos", "aarch64") => Ok("aarch64-darwin"),
        ("3.0", "windows", "x86_64") => Ok("x86_64-windows"),
        ("2.0", ..) => Err(PackError::Platform("2.0", OS, ARCH)),
        _ => Err(PackError::Platform("3.0", OS, ARCH)),
    }
}

fn run() -> Result<PathBuf, PackError> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    if args.first().is_some_and(|a| a == Path::new("merge")) {
        let [_, out_path, inputs @ ..] = args.as_slice() else { return Err(PackError::Usage) };
        if inputs.is_empty() {
            return Err(PackError::Usage);
        }
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        let entries = fmu_pack::merge_platforms(&inputs).map_err(PackError::Merge)?;
        fmu_pack::write_archive(out_path, &entries).map_err(PackError::Write)?;
        return Ok(out_path.clone());
    }
    let (Some([xml_path, lib_path, out_path]), rest) = (args.get(..3), args.get(3..).unwrap_or_default()) else {
        return Err(PackError::Usage);
    };
    if rest.len() % 2 != 0 || rest.chunks(2).any(|c| c[0] != Path::new("--resource")) {
        return Err(PackError::Usage);
    }
    let resources: Vec<&PathBuf> = rest.chunks(2).map(|c| &c[1]).collect();
    let xml = std::fs::read_to_string(xml_path).map_err(|e| PackError::Io(xml_path.clone(), e))?;
    let lib = std::fs::read(lib_path).map_err(|e| PackError::Io(lib_path.clone(), e))?;
    let (version, id) = model_identifier(xml_path, &xml)?;
    if version != "2.0" && version != "3.0" {
        return Err(PackError::Version(xml_path.clone()));
    }
    let entry = format!("binaries/{}/{id}{}", platform(&version)?, std::env::consts::DLL_SUFFIX);

    let mut entries = vec![
        fmu_pack::Entry { name: "modelDescription.xml".into(), bytes: xml.into_bytes(), executable: false },
        fmu_pack::Entry { name: entry, bytes: lib, executable: true },
    ];
    for path in resources {
        let bytes = std::fs::read(path).map_err(|e| PackError::Io(path.clone(), e))?;
        let name = path.file_name().ok_or(PackError::Usage)?.to_string_lossy();
        entries.push(fmu_pack::Entry { name: format!("resources/{name}"), bytes, executable: false });
    }
    fmu_pack::write_archive(out_path, &entries).map_err(PackError::Write)?;
    Ok(out_path.clone())
}

fn main() {
    fmu_pack::exit_with("fmu-pack", run())
}
