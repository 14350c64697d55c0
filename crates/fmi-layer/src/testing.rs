//! What each FMU crate's tests check of its model (feature `testing`, for dev-dependencies only).

use crate::model::Model;

/// Checks the variable table (every variable bound, every settable one with a setter, the rules
/// of [`crate::xml::check_variable_table`]) and compares the checked-in modelDescription.xml at
/// `path` with the one the table gives now; with `UPDATE_MODEL_DESCRIPTION` set in the
/// environment it rewrites the file first.
pub fn check_model<M: Model>(path: &std::path::Path) -> Result<(), String> {
    check_file(path, &crate::xml::model_description::<M>()?)
}

/// As [`check_model`], for the FMI 3.0 modelDescription.xml at `path`.
pub fn check_model_fmi3<M: Model>(path: &std::path::Path) -> Result<(), String> {
    check_file(path, &crate::xml::model_description_fmi3::<M>()?)
}

fn check_file(path: &std::path::Path, fresh: &str) -> Result<(), String> {
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        std::fs::write(path, fresh).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    if on_disk != fresh {
        return Err(format!(
            "{} is stale: regenerate it with scripts/update-model-descriptions and commit it",
            path.display()
        ));
    }
    Ok(())
}

/// A test of the model `$model` against `modelDescription/$id.xml` and
/// `modelDescription/fmi3/$id.xml` beside the crate (see [`check_model`]); invoke it once in each
/// FMU crate.
#[macro_export]
macro_rules! model_test {
    ($model:ty, $id:literal) => {
        #[cfg(test)]
        #[test]
        fn variable_table_is_consistent_and_model_description_current() {
            let path =
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(concat!("../modelDescription/", $id, ".xml"));
            $crate::testing::check_model::<$model>(&path).unwrap();
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(concat!(
                "../modelDescription/fmi3/",
                $id,
                ".xml"
            ));
            $crate::testing::check_model_fmi3::<$model>(&path).unwrap();
        }
    };
}
