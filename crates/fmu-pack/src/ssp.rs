//! Packs the paper's closed loop, Pendubot.fmu and ADHDPController.fmu, as an SSP 1.0 archive:
//!
//! ```text
//! ssp-pack <output.ssp> <Pendubot.fmu> <ADHDPController.fmu>
//! ```
//!
//! The archive holds `SystemStructure.ssd` (both components, the connections of the loop, units,
//! a DefaultExperiment, and the annotation OMSimulator needs to import it), the two FMUs under
//! `resources/`, and one parameter file per component (`resources/plant.ssv`,
//! `resources/controller.ssv`) bound to it. Every connector's kind, type and unit is read from the
//! modelDescription.xml inside the FMU it names, so the system description cannot drift from the
//! FMUs; only wired connectors and the bound parameters are listed (no String connectors, which
//! OMSimulator refuses). Entries carry a fixed timestamp: equal inputs give identical archives.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;

/// Communication step of the paper's loop (s).
const STEP: f64 = 0.01;
/// Long enough for a whole run of the benchmark in most cases (300 trials of about 1 s, or a
/// 60 s success after them).
const STOP_TIME: f64 = 600.0;

const PLANT: (&str, &[&str]) = ("plant", &["tau", "q1", "dq1", "q2", "dq2", "r", "trial", "seed"]);
const CONTROLLER: (&str, &[&str]) = (
    "controller",
    &[
        "q1",
        "dq1",
        "q2",
        "dq2",
        "r",
        "u",
        "tau",
        "J",
        "trial",
        "seed",
        "algorithm",
        "lambda",
        "gamma",
        "learning",
        "pretrained",
    ],
);
/// (from element, connector) -> (to element, connector).
const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    ("plant", "q1", "controller", "q1"),
    ("plant", "dq1", "controller", "dq1"),
    ("plant", "q2", "controller", "q2"),
    ("plant", "dq2", "controller", "dq2"),
    ("plant", "r", "controller", "r"),
    ("controller", "tau", "plant", "tau"),
];

#[derive(Debug, thiserror::Error)]
enum SspError {
    #[error("usage: ssp-pack <output.ssp> <Pendubot.fmu> <ADHDPController.fmu>")]
    Usage,
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("{0}: {1}")]
    Zip(PathBuf, zip::result::ZipError),
    #[error("writing the archive {0}")]
    Write(String),
    #[error("{0}: modelDescription.xml: {1}")]
    Xml(PathBuf, String),
    #[error("{0} has no variable '{1}' for the SSP's connector")]
    NoVariable(PathBuf, String),
}

#[derive(Clone, Debug, Default)]
struct Var {
    causality: String,
    ty: String,
    unit: Option<String>,
    start: Option<String>,
}

#[derive(Debug, Default)]
struct Description {
    vars: BTreeMap<String, Var>,
    /// Unit name -> BaseUnit attributes.
    units: BTreeMap<String, Vec<(String, String)>>,
}

fn attrs(e: &quick_xml::events::BytesStart, path: &Path) -> Result<BTreeMap<String, String>, SspError> {
    e.attributes()
        .map(|a| {
            let a = a.map_err(|err| SspError::Xml(path.into(), err.to_string()))?;
            let value = a
                .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                .map_err(|err| SspError::Xml(path.into(), err.to_string()))?;
            Ok((a.key.as_ref().to_owned(), value.into_owned()))
        })
        .collect()
}

fn read_description(fmu: &Path) -> Result<Description, SspError> {
    let file = std::fs::File::open(fmu).map_err(|e| SspError::Io(fmu.into(), e))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| SspError::Zip(fmu.into(), e))?;
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .map_err(|e| SspError::Zip(fmu.into(), e))?
        .read_to_string(&mut xml)
        .map_err(|e| SspError::Io(fmu.into(), e))?;
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut d = Description::default();
    let (mut var, mut unit): (Option<(String, Var)>, Option<String>) = (None, None);
    loop {
        match reader.read_event().map_err(|e| SspError::Xml(fmu.into(), e.to_string()))? {
            Event::Start(e) | Event::Empty(e) => {
                let a = attrs(&e, fmu)?;
                match e.name().as_ref() {
                    "ScalarVariable" => {
                        let causality = a.get("causality").cloned().unwrap_or_else(|| "local".into());
                        var = Some((a["name"].clone(), Var { causality, ..Var::default() }));
                    }
                    kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                        if let Some((_, v)) = var.as_mut() {
                            // An FMI 2.0 Enumeration is set through fmi2SetInteger: the SSP binds
                            // it as an Integer, its item's value, which every SSP tool applies
                            // (an ssc:Enumeration would need the items restated in the SSD).
                            v.ty = if kind == "Enumeration" { "Integer" } else { kind }.to_owned();
                            v.unit = a.get("unit").cloned();
                            v.start = a.get("start").cloned();
                        }
                    }
                    "Unit" => unit = a.get("name").cloned(),
                    "BaseUnit" => {
                        if let Some(name) = unit.take() {
                            d.units.insert(name, a.into_iter().collect());
                        }
                    }
                    _ => {}
                }
            }
            Event::End(e) if e.name().as_ref() == "ScalarVariable" => {
                if let Some((name, v)) = var.take() {
                    d.vars.insert(name, v);
                }
            }
            Event::Eof => return Ok(d),
            _ => {}
        }
    }
}

fn kind(causality: &str) -> &'static str {
    match causality {
        "input" => "input",
        "output" => "output",
        _ => "parameter",
    }
}

fn type_element(v: &Var) -> String {
    match &v.unit {
        Some(u) => format!("<ssc:{} unit=\"{u}\"/>", v.ty),
        None => format!("<ssc:{}/>", v.ty),
    }
}

fn component(name: &str, fmu: &str, desc: &Description, connectors: &[&str], path: &Path) -> Result<String, SspError> {
    let mut out = format!(
        "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{fmu}\">\n        <ssd:Connectors>\n"
    );
    for c in connectors {
        let v = desc.vars.get(*c).ok_or_else(|| SspError::NoVariable(path.into(), (*c).into()))?;
        out += &format!(
            "          <ssd:Connector name=\"{c}\" kind=\"{}\">{}</ssd:Connector>\n",
            kind(&v.causality),
            type_element(v)
        );
    }
    out += &format!(
        "        </ssd:Connectors>\n        <ssd:ParameterBindings>\n          <ssd:ParameterBinding source=\"resources/{name}.ssv\"/>\n        </ssd:ParameterBindings>\n      </ssd:Component>\n"
    );
    Ok(out)
}

/// The parameter file of one component: its bound parameters at the FMU's start values.
fn ssv(name: &str, desc: &Description, connectors: &[&str]) -> String {
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{name}\">\n  <ssv:Parameters>\n"
    );
    for c in connectors {
        let v = &desc.vars[*c];
        if kind(&v.causality) != "parameter" {
            continue;
        }
        let unit = v.unit.as_ref().map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
        out += &format!(
            "    <ssv:Parameter name=\"{c}\"><ssv:{} value=\"{}\"{unit}/></ssv:Parameter>\n",
            v.ty,
            v.start.as_deref().unwrap_or("0")
        );
    }
    out + "  </ssv:Parameters>\n</ssv:ParameterSet>\n"
}

fn ssd(plant: &Description, ctrl: &Description, plant_path: &Path, ctrl_path: &Path) -> Result<String, SspError> {
    let mut out = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
         xmlns:oms=\"https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd\" name=\"PendubotADHDP\" version=\"1.0\" \
         generationTool=\"pendubot-adhdp ssp-pack\">\n  <ssd:System name=\"root\" description=\"The paper's loop: Pendubot.fmu's state and reward into \
         ADHDPController.fmu, its bang-bang torque back; the controller's outputs depend directly on its inputs\">\n    <ssd:Elements>\n",
    );
    out += &component(PLANT.0, "Pendubot.fmu", plant, PLANT.1, plant_path)?;
    out += &component(CONTROLLER.0, "ADHDPController.fmu", ctrl, CONTROLLER.1, ctrl_path)?;
    out += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for (a, ac, b, bc) in CONNECTIONS {
        out += &format!(
            "      <ssd:Connection startElement=\"{a}\" startConnector=\"{ac}\" endElement=\"{b}\" endConnector=\"{bc}\"/>\n"
        );
    }
    out += &format!(
        "    </ssd:Connections>\n    <ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        <oms:Annotations>\n          <oms:SimulationInformation>\n\
         \x20           <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"{STEP}\" absoluteTolerance=\"0.0001\" relativeTolerance=\"0.0001\"/>\n\
         \x20         </oms:SimulationInformation>\n        </oms:Annotations>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:System>\n  <ssd:Units>\n"
    );
    let used: std::collections::BTreeSet<&String> = [(plant, PLANT.1), (ctrl, CONTROLLER.1)]
        .iter()
        .flat_map(|(d, cs)| cs.iter().filter_map(|c| d.vars[*c].unit.as_ref()))
        .collect();
    for u in used {
        let base = plant.units.get(u).or_else(|| ctrl.units.get(u)).cloned().unwrap_or_default();
        let attrs: String = base.iter().map(|(k, v)| format!(" {k}=\"{v}\"")).collect();
        out += &format!("    <ssc:Unit name=\"{u}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n");
    }
    // No OpenModelica annotation here: OMSimulator 3.0 then warns of "deprecated content" but
    // loads the file; with one it also requires a signal-filter resource.
    out += &format!(
        "  </ssd:Units>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{STOP_TIME}\"/>\n</ssd:SystemStructureDescription>\n"
    );
    Ok(out)
}

fn run() -> Result<PathBuf, SspError> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [out_path, plant_path, ctrl_path] = args.as_slice() else { return Err(SspError::Usage) };
    let (plant, ctrl) = (read_description(plant_path)?, read_description(ctrl_path)?);
    let files = [
        ("SystemStructure.ssd".to_string(), ssd(&plant, &ctrl, plant_path, ctrl_path)?.into_bytes()),
        ("resources/plant.ssv".to_string(), ssv(PLANT.0, &plant, PLANT.1).into_bytes()),
        ("resources/controller.ssv".to_string(), ssv(CONTROLLER.0, &ctrl, CONTROLLER.1).into_bytes()),
        (
            "resources/Pendubot.fmu".to_string(),
            std::fs::read(plant_path).map_err(|e| SspError::Io(plant_path.clone(), e))?,
        ),
        (
            "resources/ADHDPController.fmu".to_string(),
            std::fs::read(ctrl_path).map_err(|e| SspError::Io(ctrl_path.clone(), e))?,
        ),
    ];
    let entries: Vec<fmu_pack::Entry> =
        files.into_iter().map(|(name, bytes)| fmu_pack::Entry { name, bytes, executable: false }).collect();
    fmu_pack::write_archive(out_path, &entries).map_err(SspError::Write)?;
    Ok(out_path.clone())
}

fn main() {
    match run() {
        Ok(path) => println!("wrote {}", path.display()),
        Err(e) => {
            eprintln!("ssp-pack: {e}");
            std::process::exit(1);
        }
    }
}
