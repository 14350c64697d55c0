//! Options with a fixed set of values, declared once with their names, codes and meanings.

/// An option with a fixed set of values. Each value has a name (configuration files,
/// `adhdp-run --set`, docs/learners.md) and a code (its index in [`Choice::ITEMS`], the Integer value of
/// the FMU parameter); configuration files may give either. Binary formats (FMU state blobs)
/// store the code.
pub trait Choice: Copy + PartialEq + Sized + 'static {
    /// (value, name, meaning), in code order.
    const ITEMS: &'static [(Self, &'static str, &'static str)];

    fn code(self) -> i32 {
        Self::ITEMS.iter().position(|(v, ..)| *v == self).map_or(0, |i| i as i32)
    }

    fn from_code(code: i32) -> Option<Self> {
        usize::try_from(code).ok().and_then(|i| Self::ITEMS.get(i)).map(|(v, ..)| *v)
    }

    fn name(self) -> &'static str {
        Self::ITEMS.iter().find(|(v, ..)| *v == self).map_or("?", |(_, n, _)| n)
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::ITEMS.iter().find(|(_, n, _)| *n == name).map(|(v, ..)| *v)
    }

    /// "0 = name, 1 = name, ...", for error messages.
    fn listing() -> String {
        let items: Vec<String> = Self::ITEMS.iter().enumerate().map(|(i, (_, n, _))| format!("{i} = {n}")).collect();
        items.join(", ")
    }
}

/// Declares an enum with its items' names and meanings, and implements [`Choice`] and serde for
/// it: each variant is written once, with its docs, its name and its meaning. The enum derives
/// what a choice is (Clone, Copy, Debug, PartialEq, Eq); `#[derive(Default)]` with a `#[default]`
/// variant gives it a default.
macro_rules! choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident {
            $($(#[$vmeta:meta])* $variant:ident = $name:literal : $meaning:literal),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis enum $ty {
            $($(#[$vmeta])* $variant),+
        }

        impl $crate::choice::Choice for $ty {
            const ITEMS: &'static [(Self, &'static str, &'static str)] = &[$(($ty::$variant, $name, $meaning)),+];
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use $crate::choice::Choice;
                if s.is_human_readable() { s.serialize_str(self.name()) } else { s.serialize_u32(self.code() as u32) }
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                if d.is_human_readable() {
                    d.deserialize_any($crate::choice::ChoiceVisitor::<$ty>(std::marker::PhantomData))
                } else {
                    d.deserialize_u32($crate::choice::ChoiceVisitor::<$ty>(std::marker::PhantomData))
                }
            }
        }
    };
}
pub(crate) use choice;

/// Accepts a name or a code.
pub struct ChoiceVisitor<T>(pub std::marker::PhantomData<T>);

impl<T: Choice> serde::de::Visitor<'_> for ChoiceVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "one of {}", T::listing())
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
        T::from_name(v).ok_or_else(|| E::custom(format!("'{v}' is not one of {}", T::listing())))
    }

    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<T, E> {
        i32::try_from(v)
            .ok()
            .and_then(T::from_code)
            .ok_or_else(|| E::custom(format!("{v} is not one of {}", T::listing())))
    }

    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<T, E> {
        self.visit_i64(i64::try_from(v).unwrap_or(i64::MAX))
    }
}
