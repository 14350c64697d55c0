//! Files and blocks of documentation pages that are generated from the code (model descriptions,
//! variable tables, option tables), checked against what generates them. With
//! `UPDATE_MODEL_DESCRIPTION` set in the environment a stale one is rewritten, and the check fails
//! all the same: the switch can make a file current, never a stale one pass.

use std::path::Path;

/// The environment variable that lets a check rewrite what is stale.
pub const UPDATE_SWITCH: &str = "UPDATE_MODEL_DESCRIPTION";

const REGENERATE: &str = "regenerate it with scripts/update-model-descriptions and commit it";

fn update_requested() -> bool {
    std::env::var_os(UPDATE_SWITCH).is_some()
}

/// Compares the file at `path` with `fresh`.
pub fn check_file(path: &Path, fresh: &str) -> Result<(), String> {
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    if on_disk == fresh {
        return Ok(());
    }
    if update_requested() {
        std::fs::write(path, fresh).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        return Err(format!("{} was stale and is rewritten: commit it", path.display()));
    }
    Err(format!("{} is stale: {REGENERATE}", path.display()))
}

/// Compares each block of the page at `path` that lies between a `(begin, end)` pair of marker
/// lines with its fresh content (a newline, then the content up to the end marker). `what` names
/// the blocks in the messages ("variable table").
pub fn check_blocks(path: &Path, what: &str, blocks: &[(&str, &str, String)]) -> Result<(), String> {
    let page = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut fresh = page.clone();
    for (begin, end, content) in blocks {
        let (Some(a), Some(b)) = (fresh.find(begin), fresh.find(end)) else {
            return Err(format!("{} has no generated {what} ({begin} … {end})", path.display()));
        };
        fresh = format!("{}\n{content}{}", &fresh[..a + begin.len()], &fresh[b..]);
    }
    if fresh == page {
        return Ok(());
    }
    if update_requested() {
        std::fs::write(path, &fresh).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        return Err(format!("the {what} of {} was stale and is rewritten: commit it", path.display()));
    }
    Err(format!("the {what} of {} is stale: {REGENERATE}", path.display()))
}
