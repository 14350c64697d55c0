//! The learner's option table: every option of [`LearnerConfig`] once, with its name, the field it
//! sets, its default, range, unit and description. The table is the configuration's declaration
//! (`crates/learners/src/config.rs`, through [`crate::table::option_table!`]): each entry gives the
//! struct its field, its serde name and its default, and [`OPTIONS`] its row.
//! [`LearnerConfig::validate`] checks the rows' ranges, the controller FMU declares one parameter
//! per row (the range it declares is the range validation accepts), and docs/learners.md's option
//! tables are generated from the rows ([`markdown`]).

use std::sync::LazyLock;

use crate::config::{Algorithm, LearnerConfig, ModelLqr};
use crate::table::Section;
pub use crate::table::{Bound, Group};

/// One option of the learner's configuration.
pub type LearnerOption = crate::table::Row<LearnerConfig>;
/// How an option of the learner's configuration is read and written.
pub type Access = crate::table::Access<LearnerConfig>;

/// Every option of [`LearnerConfig`], in the order of its declaration (`crates/learners/src/config.rs`),
/// which is the controller FMU's parameter order.
pub static OPTIONS: LazyLock<Vec<LearnerOption>> = LazyLock::new(|| {
    let mut out = Vec::new();
    LearnerConfig::options_into(&mut out);
    out
});

/// The options of the common group that model_lqr reads: it has no networks, no training loops
/// and no learning-rate schedule; its own options are the model group's `model_lqr` fields.
const COMMON_OPTIONS_OF_MODEL_LQR: [&str; 5] = ["algorithm", "learning", "tau_max", "seed", "actuation"];
/// The options of the ADHDP group that only the action-dependent critic reads (the critic's action
/// input and the actor's rule); HDP(λ) reads the others (the trace, exploration, forward view).
const ACTION_DEPENDENT_OPTIONS: [&str; 3] = ["critic_action", "actor_rule", "compare_margin"];

impl LearnerOption {
    /// Whether the learner `algorithm` reads this option (a packaged controller declares only
    /// those): the common group's options are every learner's, except that model_lqr reads only
    /// the input scaling and [`COMMON_OPTIONS_OF_MODEL_LQR`]; the ADHDP group's are adhdp's and,
    /// but for [`ACTION_DEPENDENT_OPTIONS`], hdp's; the model group's `model_lqr` fields are
    /// model_lqr's and the others (the model network) hdp's.
    pub fn used_by(&self, algorithm: Algorithm) -> bool {
        use Algorithm as A;
        let model_lqr_field = self.path == <ModelLqr as Section<LearnerConfig>>::PATH;
        match (self.group, algorithm) {
            (Group::Common, A::ModelLqr) => {
                self.state_index().is_some() || COMMON_OPTIONS_OF_MODEL_LQR.contains(&self.name)
            }
            (Group::Common, _) => true,
            (Group::Adhdp, A::Adhdp) => true,
            (Group::Adhdp, A::Hdp) => !ACTION_DEPENDENT_OPTIONS.contains(&self.name),
            (Group::Adhdp, A::ModelLqr) => false,
            (Group::Model, A::ModelLqr) => model_lqr_field,
            (Group::Model, a) => a == A::Hdp && !model_lqr_field,
        }
    }
}

impl LearnerConfig {
    /// Checks every option against its range in the option table; the message names the option,
    /// its value and the range.
    pub fn validate(&self) -> Result<(), String> {
        OPTIONS.iter().try_for_each(|o| o.check(self))?;
        self.validate_plant()
    }
}

/// The option of this name.
pub fn option(name: &str) -> Option<&'static LearnerOption> {
    OPTIONS.iter().find(|o| o.name == name)
}

/// Lines that delimit a generated option table in docs/learners.md.
pub fn table_markers(group: Group) -> (String, String) {
    (
        format!(
            "<!-- options:{}:begin (generated from the option table: crates/learners/src/config.rs) -->",
            group.key()
        ),
        format!("<!-- options:{}:end -->", group.key()),
    )
}

/// The Markdown table of one group's options.
pub fn markdown(group: Group) -> String {
    let mut out = String::from(
        "| option | field of `LearnerConfig` | default | range | unit | meaning |\n|---|---|---|---|---|---|\n",
    );
    for o in OPTIONS.iter().filter(|o| o.group == group) {
        let meaning = if o.notes.is_empty() { o.description } else { o.notes };
        let unit = o.unit.unwrap_or("");
        out.push_str(&format!(
            "| `{}` | `{}` | {} | {} | {unit} | {} |\n",
            o.name,
            o.field(),
            o.default_text(),
            o.range_text(),
            meaning.replace('|', "\\|")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exclusive bound at either end (no option of the table has one at its top yet).
    #[test]
    fn exclusive_bounds_refuse_the_bound_itself() {
        let open = LearnerOption {
            min: Bound::Exclusive(0.0),
            max: Bound::Exclusive(1.0),
            ..*option("lambda").expect("lambda is an option")
        };
        let with = |v| open.check(&LearnerConfig { lambda: v, ..LearnerConfig::default() });
        with(0.5).unwrap();
        with(1f64.next_down()).unwrap();
        with(f64::MIN_POSITIVE).unwrap();
        for v in [0.0, 1.0, 1.5, -0.5] {
            assert_eq!(with(v).unwrap_err(), format!("lambda = {v} must be finite and (0, 1)"));
        }
    }
}
