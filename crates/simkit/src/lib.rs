//! What every simulated system and the learner share, once: the state vector, RK4 over a
//! communication step, the portable uniform draw of every seeded stream, trial bookkeeping, what a
//! plant that plays trials offers ([`TrialPlant`]), configuration arrays whose items have names,
//! and the check of what is generated from them.

#![forbid(unsafe_code)]

pub mod generated;
mod plant;
pub mod random;
pub mod rk4;
mod state;
mod trials;

pub use plant::{Progress, StepOutcome, TrialPlant};
pub use state::State;
pub use trials::Trials;

/// A fixed-size array of reals whose items have names: configuration files, `adhdp-run --set` and
/// the FMUs use the names (`theta2`, `scale_dq1`), the code indexes it like the array it derefs to.
/// Serialized as a table of all its named items; a table may give only some of them, the others
/// keep their `Default` (which the type must implement).
#[macro_export]
macro_rules! named_reals {
    ($(#[$meta:meta])* $vis:vis struct $name:ident [$n:literal] { $($item:ident),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        $vis struct $name(pub [f64; $n]);

        impl $name {
            /// The item names, in index order.
            pub const NAMES: [&'static str; $n] = [$(stringify!($item)),+];
        }

        impl ::std::ops::Deref for $name {
            type Target = [f64; $n];
            fn deref(&self) -> &[f64; $n] {
                &self.0
            }
        }

        impl ::std::ops::DerefMut for $name {
            fn deref_mut(&mut self) -> &mut [f64; $n] {
                &mut self.0
            }
        }

        impl ::serde::Serialize for $name {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use ::serde::ser::SerializeStruct;
                let mut t = s.serialize_struct(stringify!($name), $n)?;
                for (name, value) in Self::NAMES.iter().zip(self.0) {
                    t.serialize_field(name, &value)?;
                }
                t.end()
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $name {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                // Binary formats (FMU state blobs) hold every item, in order; a configuration file
                // may give some of them by name.
                #[derive(::serde::Deserialize)]
                #[serde(rename = "Named")]
                struct Every {
                    $($item: f64),+
                }
                #[derive(::serde::Deserialize)]
                #[serde(deny_unknown_fields)]
                struct Named {
                    $(#[serde(default)] $item: Option<f64>),+
                }
                if !d.is_human_readable() {
                    let Every { $($item),+ } = Every::deserialize(d)?;
                    return Ok(Self([$($item),+]));
                }
                let Named { $($item),+ } = Named::deserialize(d)?;
                let mut out = <Self as Default>::default();
                for (slot, given) in out.0.iter_mut().zip([$($item),+]) {
                    if let Some(v) = given {
                        *slot = v;
                    }
                }
                Ok(out)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    crate::named_reals! {
        /// Two named items.
        struct Pair[2] { first, second }
    }

    impl Default for Pair {
        fn default() -> Self {
            Self([1.0, 2.0])
        }
    }

    #[test]
    fn named_reals_serialize_by_name_and_fill_missing_items_from_the_default() {
        let p = Pair([3.0, 4.0]);
        assert_eq!(serde_json::to_string(&p).unwrap(), r#"{"first":3.0,"second":4.0}"#);
        assert_eq!(serde_json::from_str::<Pair>(r#"{"second":5}"#).unwrap(), Pair([1.0, 5.0]));
        assert!(serde_json::from_str::<Pair>(r#"{"third":5}"#).is_err());
        assert_eq!(p[1], 4.0);
        // Binary formats (FMU state blobs) round-trip every item.
        let blob = postcard::to_allocvec(&p).unwrap();
        assert_eq!(postcard::from_bytes::<Pair>(&blob).unwrap(), p);
    }
}
