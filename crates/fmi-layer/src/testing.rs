//! What each FMU crate's tests check of its model (feature `testing`, for dev-dependencies only).

use crate::model::{Causality, Model, VarType};

/// Checks the variable table (every variable bound, every settable one with a setter, the rules
/// of [`crate::xml::check_variable_table`]) and compares the checked-in modelDescription.xml at
/// `path` with the one the table gives now; with `UPDATE_MODEL_DESCRIPTION` set in the
/// environment a stale file is rewritten, and the check fails all the same (run it again).
pub fn check_model<M: Model>(path: &std::path::Path) -> Result<(), String> {
    simkit::generated::check_file(path, &crate::description::model_description::<M>()?)
}

/// As [`check_model`], for the FMI 3.0 modelDescription.xml at `path`.
pub fn check_model_fmi3<M: Model>(path: &std::path::Path) -> Result<(), String> {
    simkit::generated::check_file(path, &crate::description::model_description_fmi3::<M>()?)
}

/// A test of the model `$model` against `modelDescription/$id.xml`,
/// `modelDescription/fmi3/$id.xml` and the variable table of `docs/$page.md` beside the crate (see
/// [`check_model`], [`check_variable_page`]); invoke it once in each FMU crate.
#[macro_export]
macro_rules! model_test {
    ($model:ty, $id:literal, $page:literal) => {
        #[cfg(test)]
        #[test]
        fn variable_table_is_consistent_and_model_description_current() {
            let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            // All three checked (and, with the update switch, all three rewritten) before failing.
            let problems: Vec<String> = [
                $crate::testing::check_model::<$model>(&here.join(concat!("../modelDescription/", $id, ".xml"))),
                $crate::testing::check_model_fmi3::<$model>(&here.join(concat!(
                    "../modelDescription/fmi3/",
                    $id,
                    ".xml"
                ))),
                $crate::testing::check_variable_page::<$model>(&here.join(concat!("../docs/", $page, ".md"))),
            ]
            .into_iter()
            .filter_map(Result::err)
            .collect();
            assert!(problems.is_empty(), "{}", problems.join("\n"));
        }
    };
}

/// The lines that delimit a generated variable table in a documentation page.
pub const TABLE_BEGIN: &str =
    "<!-- variables:begin (generated from the variable table: scripts/update-model-descriptions) -->";
pub const TABLE_END: &str = "<!-- variables:end -->";

/// The variable table of a model as a Markdown table: one row per variable, in value-reference
/// order, with what modelDescription.xml says of it.
pub fn variable_table<M: Model>() -> String {
    let mut vars = M::variables();
    vars.sort_by_key(|v| v.vr);
    let mut out = String::from(
        "| name | vr | causality | variability | type | unit | start | description |\n|---|---|---|---|---|---|---|---|\n",
    );
    for v in &vars {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculated parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local if v.derivative_of.is_some() => "local (state derivative)",
            Causality::Local if v.event_indicator => "local (event indicator)",
            Causality::Local => "local",
        };
        let variability = v.variability.name();
        let range = |lo: Option<String>, hi: Option<String>| match (lo, hi) {
            (None, None) => String::new(),
            (lo, hi) => format!(", {} … {}", lo.unwrap_or_else(|| "−∞".into()), hi.unwrap_or_else(|| "∞".into())),
        };
        let (ty, unit, start) = match &v.ty {
            VarType::Real { unit, display_unit, min, max, start } => (
                format!("Real{}", range(min.map(|x| x.to_string()), max.map(|x| x.to_string()))),
                match (unit, display_unit) {
                    (Some(u), Some(d)) => format!("{u} (shown in {d})"),
                    (Some(u), None) => u.to_string(),
                    _ => String::new(),
                },
                start.map(|x| x.to_string()).unwrap_or_default(),
            ),
            VarType::Integer { min, max, start } => (
                format!("Integer{}", range(min.map(|x| x.to_string()), max.map(|x| x.to_string()))),
                String::new(),
                start.map(|x| x.to_string()).unwrap_or_default(),
            ),
            VarType::Boolean { start } => {
                ("Boolean".into(), String::new(), start.map(|x| x.to_string()).unwrap_or_default())
            }
            VarType::String { start } => {
                ("String".into(), String::new(), start.as_ref().map(|x| format!("\"{x}\"")).unwrap_or_default())
            }
            VarType::Enumeration { type_name, items, start } => (
                format!(
                    "Enumeration {type_name}: {}",
                    items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| format!("`{}` = {i}", item.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                String::new(),
                start.and_then(|s| items.get(s as usize)).map(|item| format!("`{}`", item.name)).unwrap_or_default(),
            ),
        };
        let description = v.description.replace('|', "\\|");
        out.push_str(&format!(
            "| `{}` | {} | {causality} | {variability} | {ty} | {unit} | {start} | {description} |\n",
            v.name, v.vr
        ));
    }
    out
}

/// Compares the generated variable table of `M` with the block between [`TABLE_BEGIN`] and
/// [`TABLE_END`] of the page at `path`; with `UPDATE_MODEL_DESCRIPTION` set a stale block is
/// rewritten and the check still fails, as in [`check_model`].
pub fn check_variable_page<M: Model>(path: &std::path::Path) -> Result<(), String> {
    simkit::generated::check_blocks(path, "variable table", &[(TABLE_BEGIN, TABLE_END, variable_table::<M>())])
}
