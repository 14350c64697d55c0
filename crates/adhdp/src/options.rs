//! The option table: every option of [`LearnerConfig`] once, with its name, the field it sets, its
//! default, range, unit and description. The table is the configuration's declaration
//! (`crates/adhdp/src/config.rs`, through [`option_table!`]): each entry gives the struct its
//! field, its serde name and its default, and [`OPTIONS`] its row. [`LearnerConfig::validate`]
//! checks the rows' ranges, the controller FMU declares one parameter per row (the range it
//! declares is the range validation accepts), and docs/learners.md's option tables are generated
//! from the rows ([`markdown`]).

use std::sync::LazyLock;

use crate::choice::Choice;
use crate::config::LearnerConfig;

/// One end of a real option's range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    Unbounded,
    /// The value itself is allowed.
    Inclusive(f64),
    /// Values beyond it are allowed, the value itself is not. FMI declares inclusive bounds only,
    /// so an FMU declares no bound here and says it in the description.
    Exclusive(f64),
}

impl Bound {
    /// The bound an FMI variable declares: an inclusive one.
    pub fn declared(self) -> Option<f64> {
        match self {
            Self::Inclusive(v) => Some(v),
            _ => None,
        }
    }
}

/// How an option's value is read from and written into a configuration. Integers travel as i64
/// (the fields are u32, u64 and usize; FMUs carry them as Int32 within the declared range).
#[derive(Clone, Copy)]
pub enum Access {
    Real(fn(&LearnerConfig) -> f64, fn(&mut LearnerConfig, f64)),
    Integer(fn(&LearnerConfig) -> i64, fn(&mut LearnerConfig, i64)),
    Flag(fn(&LearnerConfig) -> bool, fn(&mut LearnerConfig, bool)),
    /// A choice by its code, with its items' (name, meaning) in code order.
    Choice(fn(&LearnerConfig) -> i32, fn(&mut LearnerConfig, i32), fn() -> Vec<(&'static str, &'static str)>),
}

/// Which learners an option concerns; docs/learners.md has a table for each group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// Every learner (the networks, the training loops, the schedule, the rules around them).
    Common,
    /// The ADHDP(λ) variants: the critic's rule and input, the actor's rule, the trace, exploration, the forward view.
    Adhdp,
    /// HDP(λ)'s model network and model_lqr.
    Model,
}

impl Group {
    pub const ALL: [Group; 3] = [Group::Common, Group::Adhdp, Group::Model];

    pub fn key(self) -> &'static str {
        match self {
            Self::Common => "common",
            Self::Adhdp => "adhdp",
            Self::Model => "model",
        }
    }
}

/// One option.
#[derive(Clone, Copy)]
pub struct LearnerOption {
    /// The one name: FMU parameter, `adhdp-run --set` key, preset key, sweep grid key.
    pub name: &'static str,
    /// The section of [`LearnerConfig`] it sits in, with a trailing dot (`schedule.`; "" at the top).
    pub path: &'static str,
    /// Its field there (`lc0`, `input_scale[0]`); [`Self::field`] is the whole path.
    pub member: &'static str,
    pub access: Access,
    /// Reals: the range.
    pub min: Bound,
    pub max: Bound,
    /// Integers: the range (inclusive; `None`: no upper bound).
    pub int_min: i64,
    pub int_max: Option<i64>,
    pub unit: Option<&'static str>,
    /// One sentence: what the option is ([`Self::fmu_description`] adds the range where FMI
    /// cannot declare it).
    pub description: &'static str,
    /// More for docs/learners.md: why the default, what the alternatives do, what the paper says.
    pub notes: &'static str,
    pub group: Group,
}

impl LearnerOption {
    pub(crate) const fn new(
        name: &'static str,
        path: &'static str,
        member: &'static str,
        access: Access,
        group: Group,
    ) -> Self {
        Self {
            name,
            path,
            member,
            access,
            min: Bound::Unbounded,
            max: Bound::Unbounded,
            int_min: 0,
            int_max: None,
            unit: None,
            description: "",
            notes: "",
            group,
        }
    }

    pub(crate) const fn range(mut self, min: Bound, max: Bound) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    pub(crate) const fn ints(mut self, min: i64, max: Option<i64>) -> Self {
        self.int_min = min;
        self.int_max = max;
        self
    }

    pub(crate) const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub(crate) const fn doc(mut self, description: &'static str, notes: &'static str) -> Self {
        self.description = description;
        self.notes = notes;
        self
    }

    /// The field of [`LearnerConfig`] it sets, as a path (`schedule.lc0`, `model_lqr.q[0]`).
    pub fn field(&self) -> String {
        format!("{}{}", self.path, self.member)
    }

    /// The FMU parameter's description: [`Self::description`], and the range where a bound is
    /// exclusive, since FMI declares inclusive bounds only.
    pub fn fmu_description(&self) -> String {
        let exclusive = |b: Bound| matches!(b, Bound::Exclusive(_));
        if matches!(self.access, Access::Real(..)) && (exclusive(self.min) || exclusive(self.max)) {
            format!("{}; {}", self.description, self.range_text())
        } else {
            self.description.to_owned()
        }
    }

    /// The range as docs and messages write it: `[0, 1]`, `> 0`, `1 … 16`; empty for flags and choices.
    pub fn range_text(&self) -> String {
        let num = |v: f64| format!("{v}");
        match self.access {
            Access::Real(..) => match (self.min, self.max) {
                (Bound::Unbounded, Bound::Unbounded) => "finite".into(),
                (Bound::Inclusive(lo), Bound::Unbounded) => format!("≥ {}", num(lo)),
                (Bound::Exclusive(lo), Bound::Unbounded) => format!("> {}", num(lo)),
                (lo, hi) => {
                    let open = |b: Bound, incl: &'static str, excl: &'static str| match b {
                        Bound::Inclusive(v) => (incl, num(v)),
                        Bound::Exclusive(v) => (excl, num(v)),
                        Bound::Unbounded => (excl, "∞".into()),
                    };
                    let ((l, lv), (r, rv)) = (open(lo, "[", "("), open(hi, "]", ")"));
                    let lv = if lo == Bound::Unbounded { "−∞".into() } else { lv };
                    format!("{l}{lv}, {rv}{r}")
                }
            },
            Access::Integer(..) => match self.int_max {
                Some(hi) => format!("{} … {hi}", self.int_min),
                None => format!("≥ {}", self.int_min),
            },
            Access::Flag(..) | Access::Choice(..) => String::new(),
        }
    }

    /// Whether `cfg`'s value of this option is in its range; the message names the option, its
    /// value and the range.
    pub fn check(&self, cfg: &LearnerConfig) -> Result<(), String> {
        match self.access {
            Access::Real(get, _) => {
                let v = get(cfg);
                let above = match self.min {
                    Bound::Unbounded => true,
                    Bound::Inclusive(lo) => v >= lo,
                    Bound::Exclusive(lo) => v > lo,
                };
                let below = match self.max {
                    Bound::Unbounded => true,
                    Bound::Inclusive(hi) => v <= hi,
                    Bound::Exclusive(hi) => v < hi,
                };
                if v.is_finite() && above && below {
                    Ok(())
                } else {
                    Err(format!("{} = {v} must be finite and {}", self.name, self.range_text()))
                }
            }
            Access::Integer(get, _) => self.check_integer(get(cfg)),
            Access::Flag(..) | Access::Choice(..) => Ok(()),
        }
    }

    /// Whether `v` is in an integer option's range, before it is cast into the field's type.
    pub fn check_integer(&self, v: i64) -> Result<(), String> {
        if v >= self.int_min && self.int_max.is_none_or(|hi| v <= hi) {
            Ok(())
        } else {
            Err(format!("{} = {v} must be {}", self.name, self.range_text()))
        }
    }

    /// The default as docs write it.
    pub fn default_text(&self) -> String {
        let d = LearnerConfig::default();
        match self.access {
            Access::Real(get, _) => {
                let v = get(&d);
                match self.unit {
                    Some("rad") => format!("{v:.4} ({}°)", round(v.to_degrees())),
                    Some("rad/s") => format!("{v:.4} ({}°/s)", round(v.to_degrees())),
                    _ => format!("{v}"),
                }
            }
            Access::Integer(get, _) => get(&d).to_string(),
            Access::Flag(get, _) => get(&d).to_string(),
            Access::Choice(get, _, items) => {
                let code = get(&d);
                format!("`{}` ({code})", items()[code as usize].0)
            }
        }
    }
}

fn round(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// The items of a choice for [`Access::Choice`].
pub(crate) fn items<C: Choice>() -> Vec<(&'static str, &'static str)> {
    C::ITEMS.iter().map(|&(_, name, meaning)| (name, meaning)).collect()
}

/// A part of the configuration that [`option_table!`] declares: where it sits in
/// [`LearnerConfig`], so that its rows read and write their fields there.
pub(crate) trait Section: 'static {
    /// Its path in the configuration with a trailing dot; "" for the configuration itself.
    const PATH: &'static str;
    fn of(cfg: &LearnerConfig) -> &Self;
    fn of_mut(cfg: &mut LearnerConfig) -> &mut Self;
}

impl Section for LearnerConfig {
    const PATH: &'static str = "";
    fn of(cfg: &LearnerConfig) -> &Self {
        cfg
    }
    fn of_mut(cfg: &mut LearnerConfig) -> &mut Self {
        cfg
    }
}

/// Declares a part of the configuration as option-table entries: each field once, with its
/// option name (also its serde name), type, default, kind, description and notes. From the
/// entries come the struct (the description is the field's doc), its `Default`, and its rows of
/// [`OPTIONS`], in entry order.
///
/// An entry reads `"name" => field: Type = default, kind(spec), "description", "notes";` where
/// kind is one of
/// - `real(Group)`, `real(Group, min, max)` or `real(Group, min, max, "unit")`, with [`Bound`]s;
/// - `int(Group, min, max)`, `max` an `Option<i64>`;
/// - `flag(Group)`; `choice(Group)`, the type a [`Choice`];
/// - `items(Group, [(i, min, max, "unit", "description", "notes"), ...])`: one real option per
///   item of a `simkit::named_reals!` array, named by the array's item names;
/// - `section()`: a struct declared by its own `option_table!`, whose rows come in here (a
///   section of [`LearnerConfig`] only);
/// - `plain()`: a field that is no option.
macro_rules! option_table {
    (
        $(#[$meta:meta])*
        pub struct $section:ident {
            $(
                $(#[$fmeta:meta])*
                $name:literal => $field:ident : $ty:ty = $default:expr, $kind:ident $spec:tt, $description:literal,
                $notes:literal;
            )+
        }
    ) => {
        $(#[$meta])*
        #[derive(serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $section {
            $(
                #[doc = $description]
                $(#[$fmeta])*
                #[serde(rename = $name)]
                pub $field: $ty,
            )+
        }

        impl Default for $section {
            fn default() -> Self {
                Self { $($field: $default),+ }
            }
        }

        impl $section {
            /// Appends its rows of the option table, in entry order.
            pub(crate) fn options_into(out: &mut Vec<$crate::options::LearnerOption>) {
                $($crate::options::option_rows!(out, $section, $name, $field, $ty, $kind $spec, $description, $notes);)+
            }
        }

        $($crate::options::option_section!($field, $ty, $kind);)+
    };
}
pub(crate) use option_table;

/// Where a `section()` entry of [`LearnerConfig`] sits, for its own rows.
macro_rules! option_section {
    ($field:ident, $ty:ty, section) => {
        impl $crate::options::Section for $ty {
            const PATH: &'static str = concat!(stringify!($field), ".");
            fn of(cfg: &$crate::config::LearnerConfig) -> &Self {
                &cfg.$field
            }
            fn of_mut(cfg: &mut $crate::config::LearnerConfig) -> &mut Self {
                &mut cfg.$field
            }
        }
    };
    ($field:ident, $ty:ty, $kind:ident) => {};
}
pub(crate) use option_section;

/// The rows of one [`option_table!`] entry.
macro_rules! option_rows {
    (@row $s:ident, $name:expr, $member:expr, $group:ident, $kind:ident($get:expr, $set:expr $(, $items:expr)?)) => {
        $crate::options::LearnerOption::new(
            $name,
            <$s as $crate::options::Section>::PATH,
            $member,
            $crate::options::Access::$kind($get, $set $(, $items)?),
            $crate::options::Group::$group,
        )
    };
    (@of $s:ident, $c:ident) => {
        <$s as $crate::options::Section>::of($c)
    };
    (@of_mut $s:ident, $c:ident) => {
        <$s as $crate::options::Section>::of_mut($c)
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, real($group:ident $(, $min:expr, $max:expr $(, $unit:literal)?)?), $d:literal, $n:literal) => {
        $out.push(
            $crate::options::option_rows!(@row $s, $name, stringify!($field), $group, Real(
                |c| $crate::options::option_rows!(@of $s, c).$field,
                |c, v| $crate::options::option_rows!(@of_mut $s, c).$field = v
            ))
            $(.range($min, $max) $(.unit($unit))?)?
            .doc($d, $n),
        )
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, int($group:ident, $min:expr, $max:expr), $d:literal, $n:literal) => {
        $out.push(
            $crate::options::option_rows!(@row $s, $name, stringify!($field), $group, Integer(
                |c| $crate::options::option_rows!(@of $s, c).$field as i64,
                |c, v| $crate::options::option_rows!(@of_mut $s, c).$field = v as _
            ))
            .ints($min, $max)
            .doc($d, $n),
        )
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, flag($group:ident), $d:literal, $n:literal) => {
        $out.push(
            $crate::options::option_rows!(@row $s, $name, stringify!($field), $group, Flag(
                |c| $crate::options::option_rows!(@of $s, c).$field,
                |c, v| $crate::options::option_rows!(@of_mut $s, c).$field = v
            ))
            .doc($d, $n),
        )
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, choice($group:ident), $d:literal, $n:literal) => {
        $out.push(
            $crate::options::option_rows!(@row $s, $name, stringify!($field), $group, Choice(
                |c| $crate::choice::Choice::code($crate::options::option_rows!(@of $s, c).$field),
                // A code out of range leaves the field as it was: the FMU's Enumeration and the
                // readers of names and codes refuse it before it gets here.
                |c, v| if let Some(v) = <$ty as $crate::choice::Choice>::from_code(v) {
                    $crate::options::option_rows!(@of_mut $s, c).$field = v
                },
                $crate::options::items::<$ty>
            ))
            .doc($d, $n),
        )
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, items($group:ident, [$(($i:literal, $min:expr, $max:expr, $unit:literal, $id:literal, $in:literal)),+ $(,)?]), $d:literal, $n:literal) => {
        $(
            $out.push(
                $crate::options::option_rows!(@row $s, <$ty>::NAMES[$i], concat!(stringify!($field), "[", $i, "]"), $group, Real(
                    |c| $crate::options::option_rows!(@of $s, c).$field[$i],
                    |c, v| $crate::options::option_rows!(@of_mut $s, c).$field[$i] = v
                ))
                .range($min, $max)
                .unit($unit)
                .doc($id, $in),
            );
        )+
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, section(), $d:literal, $n:literal) => {
        <$ty>::options_into($out)
    };
    ($out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, plain(), $d:literal, $n:literal) => {};
}
pub(crate) use option_rows;

/// Every option of [`LearnerConfig`], in the order of its declaration (`crates/adhdp/src/config.rs`),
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
    pub fn used_by(&self, algorithm: crate::config::Algorithm) -> bool {
        use crate::config::Algorithm as A;
        let model_lqr_field = self.path == "model_lqr.";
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

    /// For an option that holds one entry per measured state (an input scale, a weight of
    /// model_lqr's cost), the state's index: its field ends in `[i]`.
    pub fn state_index(&self) -> Option<usize> {
        let (_, index) = self.member.strip_suffix(']')?.rsplit_once('[')?;
        index.parse().ok()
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
        format!("<!-- options:{}:begin (generated from the option table: crates/adhdp/src/config.rs) -->", group.key()),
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
