//! The two model descriptions of a model and the GUID they share: above both front ends, whose
//! renderers it calls, and above the core, which knows neither standard's XML.

use crate::capabilities::Capabilities;
use crate::model::Model;
use crate::xml::{GENERATION_TOOL, GUID_NAMESPACE, check_variable_table};
use crate::{fmi2, fmi3};

/// The GUID of a model: a v5 UUID of its descriptions for both standards rendered with an empty
/// GUID, which FMI 2.0 calls `guid` and FMI 3.0 `instantiationToken`; one binary serves both.
pub fn guid<M: Model>() -> String {
    let (info, vars) = (M::info(), M::variables());
    let capabilities = Capabilities::of(&vars);
    let unsigned = fmi2::xml::render(&info, &vars, String::new(), &capabilities)
        + &fmi3::xml::render(&info, &vars, "", &capabilities, GENERATION_TOOL);
    format!("{{{}}}", uuid::Uuid::new_v5(&GUID_NAMESPACE, unsigned.as_bytes()))
}

/// The complete FMI 2.0 modelDescription.xml of a model.
pub fn model_description<M: Model>() -> Result<String, String> {
    let (info, vars) = (M::info(), M::variables());
    check_variable_table(&info, &vars)?;
    Ok(fmi2::xml::render(&info, &vars, guid::<M>(), &Capabilities::of(&vars)))
}

/// The complete FMI 3.0 modelDescription.xml of a model.
pub fn model_description_fmi3<M: Model>() -> Result<String, String> {
    let (info, vars) = (M::info(), M::variables());
    check_variable_table(&info, &vars)?;
    Ok(fmi3::xml::render(&info, &vars, &guid::<M>(), &Capabilities::of(&vars), GENERATION_TOOL))
}
