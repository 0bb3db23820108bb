//! A law's parameters written once, and what follows from them: the reflection that scenario
//! files, sweeps and tuners use ([`Parameters`]), and its errors.
//!
//! Each of waylay's laws lists its parameters in one table ([`law_params!`]): a row is a spec
//! (name, unit, default, accepted and typical range), how to read the value and how to set it.
//! The law's `SPECS`, its names, `param`, `set_param` and `check` all come from that table, so
//! a law of one's own (firmware's) implements only [`KinematicController`](super::KinematicController).

use crate::spec::{Accepted, ParamSpec};
use crate::Real;
use core::fmt;

/// The tunable side of a controller: its parameters by name, for scenario files, sweeps and
/// tuners. Waylay's laws derive it from their table; [`Controller`](super::Controller) forwards
/// it to the law it holds.
pub trait Parameters<T: Real> {
    /// The names of the tunable parameters (the specs' and any alias, such as backstepping's
    /// `bd`).
    fn param_names(&self) -> &'static [&'static str];
    /// The value of a named parameter (`None` when unknown, or not in use as configured).
    fn param(&self, name: &str) -> Option<T>;
    /// Sets a named parameter.
    fn set_param(&mut self, name: &str, value: T) -> Result<(), ParamError>;
    /// Checks the parameters; the error names the offending one and the accepted range.
    fn check(&self) -> Result<(), ParamError>;
    /// The specs of the parameters (name, unit, default, accepted range).
    fn specs(&self) -> &'static [ParamSpec];
}

impl<T: Real, C: Parameters<T> + ?Sized> Parameters<T> for &mut C {
    fn param_names(&self) -> &'static [&'static str] {
        (**self).param_names()
    }
    fn param(&self, name: &str) -> Option<T> {
        (**self).param(name)
    }
    fn set_param(&mut self, name: &str, value: T) -> Result<(), ParamError> {
        (**self).set_param(name, value)
    }
    fn check(&self) -> Result<(), ParamError> {
        (**self).check()
    }
    fn specs(&self) -> &'static [ParamSpec] {
        (**self).specs()
    }
}

/// How a table's row reads its parameter from the law (`None`: not in use as configured).
pub type Get<C, T> = fn(&C) -> Option<T>;
/// How a table's row sets its parameter on the law.
pub type Set<C, T> = fn(&mut C, T);
/// A row's reader and setter.
pub type Access<C, T> = (Get<C, T>, Set<C, T>);
/// Another name for a parameter (no spec of its own), with its reader and setter.
pub type Alias<C, T> = (&'static str, Get<C, T>, Set<C, T>);

/// The reader and setter of parameter `name`: the row of `specs` of that name (`access` holds
/// the rows' accessors in the same order), or else the alias of that name.
pub(crate) fn accessor<C, T>(
    specs: &[ParamSpec],
    access: &'static [Access<C, T>],
    aliases: &'static [Alias<C, T>],
    name: &str,
) -> Option<Access<C, T>> {
    specs
        .iter()
        .zip(access)
        .find(|(s, _)| s.name == name)
        .map(|(_, a)| *a)
        .or_else(|| aliases.iter().find(|a| a.0 == name).map(|a| (a.1, a.2)))
}

/// Writes a law's parameters once: `LAW, "name" { spec => get, set; ... } aliases { "name" =>
/// get, set; ... } invariants check`, where `get` is a [`Get`], `set` a [`Set`] and `check` a
/// `fn(&LAW) -> Result<(), ParamError>` for what the specs' ranges cannot say. It makes the
/// law's public `SPECS` (with the attributes given first) and its [`Parameters`].
macro_rules! law_params {
    (
        $(#[$attr:meta])*
        $law:ident, $controller:literal
        { $( $spec:expr => $get:expr, $set:expr; )* }
        aliases { $( $alias:literal => $aget:expr, $aset:expr; )* }
        invariants $invariants:expr
    ) => {
        impl<T> $law<T> {
            $(#[$attr])*
            pub const SPECS: &'static [$crate::spec::ParamSpec] = &[$($spec),*];
        }

        impl<T: $crate::Real> $law<T> {
            const NAMES: &'static [&'static str] = &[$($spec.name,)* $($alias,)*];
            const ACCESS: &'static [$crate::control::Access<Self, T>] = &[$(($get, $set),)*];
            const ALIASES: &'static [$crate::control::Alias<Self, T>] = &[$(($alias, $aget, $aset),)*];
            const INVARIANTS: fn(&Self) -> Result<(), $crate::ParamError> = $invariants;

            fn accessor(name: &str) -> Option<$crate::control::Access<Self, T>> {
                $crate::control::params::accessor(Self::SPECS, Self::ACCESS, Self::ALIASES, name)
            }
        }

        impl<T: $crate::Real> $crate::control::Parameters<T> for $law<T> {
            fn param_names(&self) -> &'static [&'static str] {
                Self::NAMES
            }
            fn param(&self, name: &str) -> Option<T> {
                Self::accessor(name).and_then(|(get, _)| get(self))
            }
            fn set_param(&mut self, name: &str, value: T) -> Result<(), $crate::ParamError> {
                let (_, set) = Self::accessor(name)
                    .ok_or($crate::ParamError::Unknown { controller: $controller, accepted: Self::NAMES })?;
                set(self, value);
                Ok(())
            }
            fn check(&self) -> Result<(), $crate::ParamError> {
                $crate::control::params::check_specs(Self::SPECS, &|n| self.param(n).map($crate::Real::to_f64))?;
                (Self::INVARIANTS)(self)
            }
            fn specs(&self) -> &'static [$crate::spec::ParamSpec] {
                Self::SPECS
            }
        }
    };
}
pub(crate) use law_params;

/// A controller parameter that is unknown or out of range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParamError {
    /// No parameter of this name; `accepted` lists the names.
    Unknown {
        /// The controller.
        controller: &'static str,
        /// The names it accepts.
        accepted: &'static [&'static str],
    },
    /// A value outside its accepted range.
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range.
        accepted: Accepted,
    },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown { controller, accepted } => {
                write!(f, "unknown parameter for {controller}; accepted: ")?;
                for (i, n) in accepted.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    f.write_str(n)?;
                }
                Ok(())
            }
            Self::OutOfRange { name, value, accepted } => {
                write!(f, "{name} = {} is not accepted: expected {accepted}", crate::spec::Num(*value))
            }
        }
    }
}

/// Checks every parameter of `specs` that `value` reports (those it returns `None` for are not in
/// use with the controller's current mode).
pub(crate) fn check_specs(
    specs: &'static [ParamSpec],
    value: &dyn Fn(&str) -> Option<f64>,
) -> Result<(), ParamError> {
    for s in specs {
        if let Some(v) = value(s.name) {
            s.check(v)?;
        }
    }
    Ok(())
}
