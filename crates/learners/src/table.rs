//! The option table's machinery, for any configuration: a row per option (its name, where it
//! sits, how it is read and written, its range, unit, description and notes) and the
//! [`option_table!`] macro that declares a configuration's structs and their rows from one entry
//! per option. `crates/learners/src/config.rs` declares the learner's configuration with it;
//! [`crate::options`] holds what the learner's rows give (validation, the docs' tables).

use crate::choice::Choice;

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
pub enum Access<C> {
    Real(fn(&C) -> f64, fn(&mut C, f64)),
    Integer(fn(&C) -> i64, fn(&mut C, i64)),
    Flag(fn(&C) -> bool, fn(&mut C, bool)),
    /// A choice by its code, with its items' (name, meaning) in code order.
    Choice(fn(&C) -> i32, fn(&mut C, i32), fn() -> Vec<(&'static str, &'static str)>),
}

// By hand: derived, they would ask the configuration to be Copy; the fields are only pointers.
impl<C> Clone for Access<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for Access<C> {}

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

/// One option of the configuration `C`.
pub struct Row<C> {
    /// The one name: FMU parameter, `adhdp-run --set` key, preset key, sweep grid key.
    pub name: &'static str,
    /// The section of the configuration it sits in, with a trailing dot (`schedule.`; "" at the top).
    pub path: &'static str,
    /// Its field there (`lc0`, `input_scale[0]`); [`Self::field`] is the whole path.
    pub member: &'static str,
    pub access: Access<C>,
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

impl<C> Clone for Row<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for Row<C> {}

impl<C> Row<C> {
    pub(crate) fn new(
        name: &'static str,
        path: &'static str,
        member: &'static str,
        access: Access<C>,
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

    pub(crate) fn range(mut self, min: Bound, max: Bound) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    pub(crate) fn ints(mut self, min: i64, max: Option<i64>) -> Self {
        self.int_min = min;
        self.int_max = max;
        self
    }

    pub(crate) fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    pub(crate) fn doc(mut self, description: &'static str, notes: &'static str) -> Self {
        self.description = description;
        self.notes = notes;
        self
    }

    /// The field of the configuration it sets, as a path (`schedule.lc0`, `model_lqr.q[0]`).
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
    pub fn check(&self, cfg: &C) -> Result<(), String> {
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

    /// For an option that holds one entry per measured state (an input scale, a weight of
    /// model_lqr's cost), the state's index: its member ends in `[i]`.
    pub fn state_index(&self) -> Option<usize> {
        let (_, index) = self.member.strip_suffix(']')?.rsplit_once('[')?;
        index.parse().ok()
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
    pub fn default_text(&self) -> String
    where
        C: Default,
    {
        let d = C::default();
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

/// A part of the configuration `C` that [`option_table!`] declares: where it sits in `C`, so
/// that its rows read and write their fields there. The configuration is a part of itself, at "".
pub(crate) trait Section<C>: 'static {
    /// Its path in the configuration with a trailing dot; "" for the configuration itself.
    const PATH: &'static str;
    fn of(cfg: &C) -> &Self;
    fn of_mut(cfg: &mut C) -> &mut Self;
}

impl<C: 'static> Section<C> for C {
    const PATH: &'static str = "";
    fn of(cfg: &C) -> &Self {
        cfg
    }
    fn of_mut(cfg: &mut C) -> &mut Self {
        cfg
    }
}

/// Declares a part of the configuration as option-table entries: each field once, with its
/// option name (also its serde name), type, default, kind, description and notes. From the
/// entries come the struct (the description is the field's doc), its `Default`, and its rows
/// (`options_into`), in entry order. The configuration itself is declared `root pub struct ...`;
/// its parts are the structs of its `section()` entries.
///
/// An entry reads `"name" => field: Type = default, kind(spec), "description", "notes";` where
/// kind is one of
/// - `real(Group)`, `real(Group, min, max)` or `real(Group, min, max, "unit")`, with [`Bound`]s;
/// - `int(Group, min, max)`, `max` an `Option<i64>`;
/// - `flag(Group)`; `choice(Group)`, the type a [`Choice`];
/// - `items(Group, [(i, min, max, "unit", "description", "notes"), ...])`: one real option per
///   item of a `simkit::named_reals!` array, named by the array's item names;
/// - `section()`: a struct declared by its own `option_table!`, whose rows come in here (a
///   section of the root only);
/// - `plain()`: a field that is no option.
macro_rules! option_table {
    (
        root
        $(#[$meta:meta])*
        pub struct $section:ident { $($entries:tt)+ }
    ) => {
        $crate::table::option_table!(@struct $(#[$meta])* $section { $($entries)+ });
        $crate::table::option_table!(@sections $section { $($entries)+ });
        impl $section {
            /// Appends the rows of the option table, in entry order.
            pub(crate) fn options_into(out: &mut Vec<$crate::table::Row<Self>>) {
                $crate::table::option_table!(@rows $section, $section, out { $($entries)+ });
            }
        }
    };
    (
        $(#[$meta:meta])*
        pub struct $section:ident { $($entries:tt)+ }
    ) => {
        $crate::table::option_table!(@struct $(#[$meta])* $section { $($entries)+ });
        impl $section {
            /// Appends its rows of the option table of the configuration `C` it is a part of, in
            /// entry order.
            pub(crate) fn options_into<C: 'static>(out: &mut Vec<$crate::table::Row<C>>)
            where
                Self: $crate::table::Section<C>,
            {
                $crate::table::option_table!(@rows C, $section, out { $($entries)+ });
            }
        }
    };
    (@struct $(#[$meta:meta])* $section:ident {
        $(
            $(#[$fmeta:meta])*
            $name:literal => $field:ident : $ty:ty = $default:expr, $kind:ident $spec:tt, $description:literal,
            $notes:literal;
        )+
    }) => {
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
    };
    (@sections $section:ident {
        $(
            $(#[$fmeta:meta])*
            $name:literal => $field:ident : $ty:ty = $default:expr, $kind:ident $spec:tt, $description:literal,
            $notes:literal;
        )+
    }) => {
        $($crate::table::option_section!($section, $field, $ty, $kind);)+
    };
    (@rows $c:ident, $section:ident, $out:ident {
        $(
            $(#[$fmeta:meta])*
            $name:literal => $field:ident : $ty:ty = $default:expr, $kind:ident $spec:tt, $description:literal,
            $notes:literal;
        )+
    }) => {
        $($crate::table::option_rows!($c, $out, $section, $name, $field, $ty, $kind $spec, $description, $notes);)+
    };
}
pub(crate) use option_table;

/// Where a `section()` entry sits in the configuration `$parent`, for its own rows.
macro_rules! option_section {
    ($parent:ident, $field:ident, $ty:ty, section) => {
        impl $crate::table::Section<$parent> for $ty {
            const PATH: &'static str = concat!(stringify!($field), ".");
            fn of(cfg: &$parent) -> &Self {
                &cfg.$field
            }
            fn of_mut(cfg: &mut $parent) -> &mut Self {
                &mut cfg.$field
            }
        }
    };
    ($parent:ident, $field:ident, $ty:ty, $kind:ident) => {};
}
pub(crate) use option_section;

/// The rows of one [`option_table!`] entry of the part `$s` of the configuration `$c`.
macro_rules! option_rows {
    (@row $c:ident, $s:ident, $name:expr, $member:expr, $group:ident, $kind:ident($get:expr, $set:expr $(, $items:expr)?)) => {
        $crate::table::Row::new(
            $name,
            <$s as $crate::table::Section<$c>>::PATH,
            $member,
            $crate::table::Access::$kind($get, $set $(, $items)?),
            $crate::table::Group::$group,
        )
    };
    (@of $c:ident, $s:ident, $cfg:ident) => {
        <$s as $crate::table::Section<$c>>::of($cfg)
    };
    (@of_mut $c:ident, $s:ident, $cfg:ident) => {
        <$s as $crate::table::Section<$c>>::of_mut($cfg)
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, real($group:ident $(, $min:expr, $max:expr $(, $unit:literal)?)?), $d:literal, $n:literal) => {
        $out.push(
            $crate::table::option_rows!(@row $c, $s, $name, stringify!($field), $group, Real(
                |cfg| $crate::table::option_rows!(@of $c, $s, cfg).$field,
                |cfg, v| $crate::table::option_rows!(@of_mut $c, $s, cfg).$field = v
            ))
            $(.range($min, $max) $(.unit($unit))?)?
            .doc($d, $n),
        )
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, int($group:ident, $min:expr, $max:expr), $d:literal, $n:literal) => {
        $out.push(
            $crate::table::option_rows!(@row $c, $s, $name, stringify!($field), $group, Integer(
                |cfg| $crate::table::option_rows!(@of $c, $s, cfg).$field as i64,
                |cfg, v| $crate::table::option_rows!(@of_mut $c, $s, cfg).$field = v as _
            ))
            .ints($min, $max)
            .doc($d, $n),
        )
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, flag($group:ident), $d:literal, $n:literal) => {
        $out.push(
            $crate::table::option_rows!(@row $c, $s, $name, stringify!($field), $group, Flag(
                |cfg| $crate::table::option_rows!(@of $c, $s, cfg).$field,
                |cfg, v| $crate::table::option_rows!(@of_mut $c, $s, cfg).$field = v
            ))
            .doc($d, $n),
        )
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, choice($group:ident), $d:literal, $n:literal) => {
        $out.push(
            $crate::table::option_rows!(@row $c, $s, $name, stringify!($field), $group, Choice(
                |cfg| $crate::choice::Choice::code($crate::table::option_rows!(@of $c, $s, cfg).$field),
                // A code out of range leaves the field as it was: the FMU's Enumeration and the
                // readers of names and codes refuse it before it gets here.
                |cfg, v| if let Some(v) = <$ty as $crate::choice::Choice>::from_code(v) {
                    $crate::table::option_rows!(@of_mut $c, $s, cfg).$field = v
                },
                $crate::table::items::<$ty>
            ))
            .doc($d, $n),
        )
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, items($group:ident, [$(($i:literal, $min:expr, $max:expr, $unit:literal, $id:literal, $in:literal)),+ $(,)?]), $d:literal, $n:literal) => {
        $(
            $out.push(
                $crate::table::option_rows!(@row $c, $s, <$ty>::NAMES[$i], concat!(stringify!($field), "[", $i, "]"), $group, Real(
                    |cfg| $crate::table::option_rows!(@of $c, $s, cfg).$field[$i],
                    |cfg, v| $crate::table::option_rows!(@of_mut $c, $s, cfg).$field[$i] = v
                ))
                .range($min, $max)
                .unit($unit)
                .doc($id, $in),
            );
        )+
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, section(), $d:literal, $n:literal) => {
        <$ty>::options_into::<$c>($out)
    };
    ($c:ident, $out:ident, $s:ident, $name:literal, $field:ident, $ty:ty, plain(), $d:literal, $n:literal) => {};
}
pub(crate) use option_rows;

#[cfg(test)]
mod tests {
    use super::Bound::{Exclusive, Inclusive, Unbounded};
    use super::*;
    use crate::config::InputScale;
    use crate::net::Activation;

    option_table! {
        #[derive(Clone, Debug, PartialEq)]
        pub struct Inner {
            "inner_rate" => rate: f64 = 0.5, real(Common, Inclusive(0.0), Unbounded, "1/s"), "A rate", "its notes";
            "inner_count" => count: u32 = 3, int(Model, 1, Some(9)), "A count", "";
        }
    }

    option_table! {
        root
        #[derive(Clone, Debug, PartialEq)]
        pub struct Outer {
            "flag" => flag: bool = true, flag(Adhdp), "A flag", "";
            "inner" => inner: Inner = Inner::default(), section(), "The inner part", "";
            "activation" => activation: Activation = Activation::Tanh, choice(Common), "A choice", "";
            "scales" => scales: InputScale = InputScale([1.0, 2.0, 3.0, 4.0]), items(Common, [
                (1, Exclusive(0.0), Unbounded, "rad/s", "The second scale", ""),
            ]), "Scales", "";
            "extra" => extra: String = String::from("x"), plain(), "No option", "";
        }
    }

    fn rows() -> Vec<Row<Outer>> {
        let mut out = Vec::new();
        Outer::options_into(&mut out);
        out
    }

    /// A configuration of a root, a section, a choice, an array item and a plain field, against
    /// what was declared: the rows in entry order, their paths, defaults, ranges and access, and
    /// the serde form under the option names.
    #[test]
    fn a_declared_table_gives_its_struct_its_defaults_and_its_rows() {
        let rows = rows();
        let names: Vec<&str> = rows.iter().map(|r| r.name).collect();
        assert_eq!(names, ["flag", "inner_rate", "inner_count", "activation", "scale_dq1"]);
        let fields: Vec<String> = rows.iter().map(Row::field).collect();
        assert_eq!(fields, ["flag", "inner.rate", "inner.count", "activation", "scales[1]"]);
        let defaults: Vec<String> = rows.iter().map(Row::default_text).collect();
        assert_eq!(defaults, ["true", "0.5", "3", "`tanh` (1)", "2.0000 (114.591559°/s)"]);
        assert_eq!(rows[1].range_text(), "≥ 0");
        assert_eq!(rows[2].range_text(), "1 … 9");
        assert_eq!(rows[4].range_text(), "> 0");
        assert_eq!((rows[1].unit, rows[1].notes, rows[1].group), (Some("1/s"), "its notes", Group::Common));
        assert_eq!(rows[4].state_index(), Some(1));

        let mut cfg = Outer::default();
        assert_eq!(cfg.extra, "x");
        match (rows[1].access, rows[2].access, rows[3].access, rows[4].access) {
            (Access::Real(_, rate), Access::Integer(_, count), Access::Choice(get, set, _), Access::Real(_, scale)) => {
                rate(&mut cfg, 0.25);
                count(&mut cfg, 7);
                set(&mut cfg, 0);
                scale(&mut cfg, 9.0);
                assert_eq!(get(&cfg), 0);
            }
            _ => panic!("the rows' kinds are the entries'"),
        }
        assert_eq!((cfg.inner.rate, cfg.inner.count, cfg.activation), (0.25, 7, Activation::BipolarSigmoid));
        assert_eq!(cfg.scales.0, [1.0, 9.0, 3.0, 4.0]);
        assert_eq!(
            rows[1].check(&Outer { inner: Inner { rate: -1.0, ..Inner::default() }, ..Outer::default() }).unwrap_err(),
            "inner_rate = -1 must be finite and ≥ 0"
        );
        assert_eq!(rows[2].check_integer(10).unwrap_err(), "inner_count = 10 must be 1 … 9");

        let json = serde_json::to_value(Outer::default()).unwrap();
        assert_eq!(
            json,
            serde_json::json!({
                "flag": true,
                "inner": { "inner_rate": 0.5, "inner_count": 3 },
                "activation": "tanh",
                "scales": { "scale_q1": 1.0, "scale_dq1": 2.0, "scale_q2": 3.0, "scale_dq2": 4.0 },
                "extra": "x"
            })
        );
        let partial: Outer = serde_json::from_str(r#"{"inner": {"inner_count": 5}}"#).unwrap();
        assert_eq!(partial, Outer { inner: Inner { count: 5, ..Inner::default() }, ..Outer::default() });
        assert!(serde_json::from_str::<Outer>(r#"{"rate": 1.0}"#).is_err(), "a field's own name is no key");
    }
}
