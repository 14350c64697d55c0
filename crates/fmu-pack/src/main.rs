//! Packs a modelDescription.xml and a shared library into an FMI 2.0 .fmu archive:
//!
//! ```text
//! fmu-pack <modelDescription.xml> <shared library> <output.fmu> [--resource <file>]...
//! ```
//!
//! The library is stored as `binaries/<platform>/<modelIdentifier>.<ext>`, with the model
//! identifier read from the XML, and each `--resource` file as `resources/<file name>`. Entries carry a fixed timestamp so that equal inputs give
//! byte-identical archives.

use std::io::Write;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use zip::write::SimpleFileOptions;

#[derive(Debug, thiserror::Error)]
enum PackError {
    #[error("usage: fmu-pack <modelDescription.xml> <shared library> <output.fmu> [--resource <file>]...")]
    Usage,
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("{0}: {1}")]
    Xml(PathBuf, String),
    #[error("{0}: no <CoSimulation modelIdentifier=...> element")]
    NoIdentifier(PathBuf),
    #[error("no FMI 2.0 platform folder for {0}-{1}")]
    Platform(&'static str, &'static str),
    #[error("writing the archive: {0}")]
    Zip(#[from] zip::result::ZipError),
}

fn model_identifier(xml_path: &Path, xml: &str) -> Result<String, PackError> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event().map_err(|e| PackError::Xml(xml_path.into(), e.to_string()))? {
            Event::Start(e) | Event::Empty(e) if e.name().as_ref() == "CoSimulation" => {
                for attr in e.attributes() {
                    let attr = attr.map_err(|e| PackError::Xml(xml_path.into(), e.to_string()))?;
                    if attr.key.as_ref() == "modelIdentifier" {
                        return Ok(attr.value.into_owned());
                    }
                }
            }
            Event::Eof => return Err(PackError::NoIdentifier(xml_path.into())),
            _ => {}
        }
    }
}

fn platform() -> Result<&'static str, PackError> {
    use std::env::consts::{ARCH, OS};
    match (OS, ARCH) {
        // FMI 2.0 predates 64-bit ARM Linux; importers look in linux64 there too.
        ("linux", "x86_64" | "aarch64") => Ok("linux64"),
        ("macos", _) => Ok("darwin64"),
        ("windows", "x86_64") => Ok("win64"),
        _ => Err(PackError::Platform(OS, ARCH)),
    }
}

fn run() -> Result<PathBuf, PackError> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let (Some([xml_path, lib_path, out_path]), rest) = (args.get(..3), args.get(3..).unwrap_or_default()) else {
        return Err(PackError::Usage);
    };
    if rest.len() % 2 != 0 || rest.chunks(2).any(|c| c[0] != Path::new("--resource")) {
        return Err(PackError::Usage);
    }
    let resources: Vec<&PathBuf> = rest.chunks(2).map(|c| &c[1]).collect();
    let xml = std::fs::read_to_string(xml_path).map_err(|e| PackError::Io(xml_path.clone(), e))?;
    let lib = std::fs::read(lib_path).map_err(|e| PackError::Io(lib_path.clone(), e))?;
    let id = model_identifier(xml_path, &xml)?;
    let entry = format!("binaries/{}/{id}{}", platform()?, std::env::consts::DLL_SUFFIX);

    if let Some(dir) = out_path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| PackError::Io(dir.into(), e))?;
    }
    // Write next to the target and rename, so that a failed pack never leaves a broken .fmu.
    let tmp = out_path.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| PackError::Io(tmp.clone(), e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(xml.as_bytes()).map_err(|e| PackError::Io(tmp.clone(), e))?;
    zip.start_file(&entry, options.unix_permissions(0o755))?;
    zip.write_all(&lib).map_err(|e| PackError::Io(tmp.clone(), e))?;
    for path in resources {
        let bytes = std::fs::read(path).map_err(|e| PackError::Io(path.clone(), e))?;
        let name = path.file_name().ok_or(PackError::Usage)?.to_string_lossy();
        zip.start_file(format!("resources/{name}"), options)?;
        zip.write_all(&bytes).map_err(|e| PackError::Io(tmp.clone(), e))?;
    }
    zip.finish()?;
    std::fs::rename(&tmp, out_path).map_err(|e| PackError::Io(out_path.clone(), e))?;
    Ok(out_path.clone())
}

fn main() {
    match run() {
        Ok(path) => println!("wrote {}", path.display()),
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            std::process::exit(1);
        }
    }
}
