//! The two model descriptions of a model and the GUID they share: above both front ends, whose
//! renderers it calls, and above the core, which knows neither standard's XML.

use crate::capabilities::Capabilities;
use crate::model::{Declaration, Model};
use crate::xml::{GENERATION_TOOL, GUID_NAMESPACE, check_variable_table};
use crate::{fmi2, fmi3};

/// The GUID of a model's own declaration: a v5 UUID of its descriptions for both standards
/// rendered with an empty GUID, which FMI 2.0 calls `guid` and FMI 3.0 `instantiationToken`; one
/// binary serves both.
pub fn guid<M: Model>() -> String {
    guid_of(&Declaration::<M>::of_build())
}

/// The GUID of a declaration (see [`guid`]): of its descriptions and, where it has one, its
/// source ([`Declaration::source`]).
pub fn guid_of<M: Model>(d: &Declaration<M>) -> String {
    let capabilities = Capabilities::of(&d.variables);
    let mut unsigned = fmi2::xml::render(&d.info, &d.variables, String::new(), &capabilities)
        + &fmi3::xml::render(&d.info, &d.variables, "", &capabilities, GENERATION_TOOL);
    if let Some(source) = &d.source {
        // A separator no description holds, so that no description and source add up to another's.
        unsigned.push('\0');
        unsigned.push_str(source);
    }
    format!("{{{}}}", uuid::Uuid::new_v5(&GUID_NAMESPACE, unsigned.as_bytes()))
}

/// The GUID an instance must be instantiated with: its own declaration's, or the build's. The
/// export macros hand this to the front ends.
pub fn token<M: Model>(declared: Option<&Declaration<M>>) -> String {
    declared.map_or_else(guid::<M>, guid_of)
}

/// The complete FMI 2.0 modelDescription.xml of a model.
pub fn model_description<M: Model>() -> Result<String, String> {
    model_description_of(&Declaration::<M>::of_build())
}

/// The complete FMI 3.0 modelDescription.xml of a model.
pub fn model_description_fmi3<M: Model>() -> Result<String, String> {
    model_description_fmi3_of(&Declaration::<M>::of_build())
}

/// The FMI 2.0 modelDescription.xml of a declaration (a packaged FMU's, see [`Model::declaration`]).
pub fn model_description_of<M: Model>(d: &Declaration<M>) -> Result<String, String> {
    check_variable_table(&d.info, &d.variables)?;
    let guid = guid_of(d);
    Ok(fmi2::xml::render(&d.info, &d.variables, guid, &Capabilities::of(&d.variables)))
}

/// The FMI 3.0 modelDescription.xml of a declaration.
pub fn model_description_fmi3_of<M: Model>(d: &Declaration<M>) -> Result<String, String> {
    check_variable_table(&d.info, &d.variables)?;
    let guid = guid_of(d);
    Ok(fmi3::xml::render(&d.info, &d.variables, &guid, &Capabilities::of(&d.variables), GENERATION_TOOL))
}
