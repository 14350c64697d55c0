//! Packs a plant FMU and a controller FMU as a closed loop in an SSP 1.0 archive (the paper's,
//! Pendubot.fmu and ADHDPController.fmu, or a plant and the controller packaged for it):
//!
//! ```text
//! ssp-pack <output.ssp> <plant.fmu> <controller.fmu>
//! ```
//!
//! The loop is made by name: each output of one FMU that is an input of the other is connected.
//! The archive holds `SystemStructure.ssd` (both components, the connections of the loop, units,
//! a DefaultExperiment, and the annotation OMSimulator needs to import it), the two FMUs under
//! `resources/`, and one parameter file per component (`resources/plant.ssv`,
//! `resources/controller.ssv`) bound to it. Every connector's kind, type and unit is read from the
//! modelDescription.xml inside the FMU it names, so the system description cannot drift from the
//! FMUs; only wired connectors and the bound parameters are listed (no String connectors, which
//! OMSimulator refuses) and no Enumeration (libcosim and FMI.jl drop FMI 2.0 Enumeration
//! variables). The system is named after the output file; its step is the plant's default step.
//! Entries carry a fixed timestamp: equal inputs give identical archives.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use quick_xml::events::Event;

/// Long enough for a whole run of the benchmark in most cases (300 trials of about 1 s, or a
/// 60 s success after them).
const STOP_TIME: f64 = 600.0;

/// The parameters each component binds in its parameter file, where its FMU has them: the seed of
/// both, and the controller's learner choices (a packaged controller fixes its algorithm).
const PLANT_PARAMETERS: &[&str] = &["seed"];
const CONTROLLER_PARAMETERS: &[&str] = &["seed", "algorithm", "lambda", "gamma", "learning", "pretrained", "lqr_delay"];
/// Outputs listed as connectors for a master to observe, where the FMU has them.
const PLANT_OBSERVED: &[&str] = &["trial"];
const CONTROLLER_OBSERVED: &[&str] = &["u", "J", "trial"];

#[derive(Debug, thiserror::Error)]
enum SspError {
    #[error("usage: ssp-pack <output.ssp> <plant.fmu> <controller.fmu>")]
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
    #[error("{0} and {1} make no loop: no output of one is an input of the other in both directions (by name)")]
    NoLoop(PathBuf, PathBuf),
}

#[derive(Clone, Debug, Default)]
struct Var {
    causality: String,
    /// An FMI 2.0 Enumeration, which some masters drop: never bound.
    enumeration: bool,
    ty: String,
    unit: Option<String>,
    start: Option<String>,
}

#[derive(Debug, Default)]
struct Description {
    vars: BTreeMap<String, Var>,
    /// Variable names in the model description's order.
    order: Vec<String>,
    /// The default experiment's step size.
    step_size: Option<String>,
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
                            v.ty = if kind == "Enumeration" { "Integer" } else { kind }.to_owned();
                            v.enumeration = kind == "Enumeration";
                            v.unit = a.get("unit").cloned();
                            v.start = a.get("start").cloned();
                        }
                    }
                    "Unit" => unit = a.get("name").cloned(),
                    "DefaultExperiment" => d.step_size = a.get("stepSize").cloned(),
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
                    d.order.push(name.clone());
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

/// The loop of a plant and a controller, by name: each output of one that is an input of the
/// other, in the model descriptions' order.
fn connections(plant: &Description, ctrl: &Description) -> Vec<(&'static str, String, &'static str, String)> {
    let wired = |from: &Description, to: &Description| -> Vec<String> {
        from.order
            .iter()
            .filter(|n| from.vars[*n].causality == "output" && to.vars.get(*n).is_some_and(|v| v.causality == "input"))
            .cloned()
            .collect()
    };
    let mut out: Vec<_> = wired(plant, ctrl).into_iter().map(|n| ("plant", n.clone(), "controller", n)).collect();
    out.extend(wired(ctrl, plant).into_iter().map(|n| ("controller", n.clone(), "plant", n)));
    out
}

/// A component's connectors: its wired ones, the outputs to observe and its bound parameters.
fn connectors(desc: &Description, wired: &[String], observed: &[&str], parameters: &[&str]) -> Vec<String> {
    let extra = observed
        .iter()
        .chain(parameters)
        .filter(|n| desc.vars.get(**n).is_some_and(|v| !v.enumeration))
        .map(|n| n.to_string());
    let mut out: Vec<String> = wired.to_vec();
    out.extend(extra.filter(|n| !wired.contains(n)));
    out
}

fn names(connectors: &[String]) -> Vec<&str> {
    connectors.iter().map(String::as_str).collect()
}

struct Loop<'a> {
    name: &'a str,
    plant: (&'a Description, &'a Path, String, Vec<String>),
    ctrl: (&'a Description, &'a Path, String, Vec<String>),
    connections: Vec<(&'static str, String, &'static str, String)>,
    step: String,
}

/// The SSD's generationTool: the project's tool and its one version (the cargo workspace's).
const GENERATION_TOOL: &str = concat!("pendubot-adhdp ssp-pack ", env!("CARGO_PKG_VERSION"));

fn ssd(l: &Loop) -> Result<String, SspError> {
    let (plant, plant_path, plant_file, plant_connectors) = &l.plant;
    let (ctrl, ctrl_path, ctrl_file, ctrl_connectors) = &l.ctrl;
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
         xmlns:oms=\"https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd\" name=\"{}\" version=\"1.0\" \
         generationTool=\"{GENERATION_TOOL}\">\n  <ssd:System name=\"root\" description=\"The learning loop: {plant_file}'s state and reward into \
         {ctrl_file}, its action back; the controller's outputs depend directly on its inputs\">\n    <ssd:Elements>\n",
        l.name
    );
    out += &component("plant", plant_file, plant, &names(plant_connectors), plant_path)?;
    out += &component("controller", ctrl_file, ctrl, &names(ctrl_connectors), ctrl_path)?;
    out += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for (a, ac, b, bc) in &l.connections {
        out += &format!(
            "      <ssd:Connection startElement=\"{a}\" startConnector=\"{ac}\" endElement=\"{b}\" endConnector=\"{bc}\"/>\n"
        );
    }
    out += &format!(
        "    </ssd:Connections>\n    <ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        <oms:Annotations>\n          <oms:SimulationInformation>\n\
         \x20           <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"{}\" absoluteTolerance=\"0.0001\" relativeTolerance=\"0.0001\"/>\n\
         \x20         </oms:SimulationInformation>\n        </oms:Annotations>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:System>\n  <ssd:Units>\n",
        l.step
    );
    let used: std::collections::BTreeSet<&String> = [(plant, plant_connectors), (ctrl, ctrl_connectors)]
        .iter()
        .flat_map(|(d, cs)| cs.iter().filter_map(|c| d.vars[c].unit.as_ref()))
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

fn file_name(path: &Path) -> Result<String, SspError> {
    Ok(path.file_name().ok_or(SspError::Usage)?.to_string_lossy().into_owned())
}

fn run() -> Result<PathBuf, SspError> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [out_path, plant_path, ctrl_path] = args.as_slice() else { return Err(SspError::Usage) };
    let (plant, ctrl) = (read_description(plant_path)?, read_description(ctrl_path)?);
    let connections = connections(&plant, &ctrl);
    if !connections.iter().any(|(from, ..)| *from == "controller")
        || !connections.iter().any(|(from, ..)| *from == "plant")
    {
        return Err(SspError::NoLoop(plant_path.clone(), ctrl_path.clone()));
    }
    let wired = |element: &str, desc: &Description| -> Vec<String> {
        let ends = |(a, ac, b, bc): &(&str, String, &str, String)| {
            [(*a == element).then(|| ac.clone()), (*b == element).then(|| bc.clone())]
        };
        let names: Vec<String> = connections.iter().flat_map(ends).flatten().collect();
        desc.order.iter().filter(|n| names.contains(n)).cloned().collect()
    };
    let plant_connectors = connectors(&plant, &wired("plant", &plant), PLANT_OBSERVED, PLANT_PARAMETERS);
    let ctrl_connectors = connectors(&ctrl, &wired("controller", &ctrl), CONTROLLER_OBSERVED, CONTROLLER_PARAMETERS);
    let (plant_file, ctrl_file) = (file_name(plant_path)?, file_name(ctrl_path)?);
    let name = out_path.file_stem().ok_or(SspError::Usage)?.to_string_lossy().into_owned();
    let step = plant.step_size.clone().unwrap_or_else(|| "0.01".into());
    let plant_ssv = ssv("plant", &plant, &names(&plant_connectors));
    let ctrl_ssv = ssv("controller", &ctrl, &names(&ctrl_connectors));
    let l = Loop {
        name: &name,
        plant: (&plant, plant_path, plant_file.clone(), plant_connectors),
        ctrl: (&ctrl, ctrl_path, ctrl_file.clone(), ctrl_connectors),
        connections,
        step,
    };
    let files = [
        ("SystemStructure.ssd".to_string(), ssd(&l)?.into_bytes()),
        ("resources/plant.ssv".to_string(), plant_ssv.into_bytes()),
        ("resources/controller.ssv".to_string(), ctrl_ssv.into_bytes()),
        (
            format!("resources/{plant_file}"),
            std::fs::read(plant_path).map_err(|e| SspError::Io(plant_path.clone(), e))?,
        ),
        (format!("resources/{ctrl_file}"), std::fs::read(ctrl_path).map_err(|e| SspError::Io(ctrl_path.clone(), e))?),
    ];
    let entries: Vec<fmu_pack::Entry> =
        files.into_iter().map(|(name, bytes)| fmu_pack::Entry { name, bytes, executable: false }).collect();
    fmu_pack::write_archive(out_path, &entries).map_err(SspError::Write)?;
    Ok(out_path.clone())
}

fn main() {
    fmu_pack::exit_with("ssp-pack", run())
}
