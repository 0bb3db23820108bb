//! Physical parameters of the robot (the paper's Table 1 and the symbols of eq. 8).

use crate::{Accepted, Real};

/// Physical parameters of a differential-drive robot, the symbols of eq. 8.
///
/// [`RobotParams::paper`] gives Table 1: `L = 0.15 m, R = 0.03 m, m = 4.5 kg, I = 3 kg m^2`, with
/// `d = 0` and `I_w = 0` as the paper states.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct RobotParams<T> {
    /// Half of the track width `L` (m).
    pub half_track: T,
    /// Wheel radius `R` (m).
    pub wheel_radius: T,
    /// Total mass `m` (kg).
    pub mass: T,
    /// Platform mass without wheels and actuators `m_c` (kg).
    pub platform_mass: T,
    /// Total moment of inertia about the vertical axis `I` (kg m^2).
    pub inertia: T,
    /// Moment of inertia of each wheel about its axle `I_w` (kg m^2).
    pub wheel_inertia: T,
    /// Distance `d` from the centre of mass to the middle of the wheel axle (m).
    pub com_offset: T,
}

impl<T: Real> RobotParams<T> {
    /// The paper's robot (Table 1): `L = 0.15 m, R = 0.03 m, m = m_c = 4.5 kg, I = 3 kg m^2,
    /// I_w = 0, d = 0`.
    ///
    /// ```
    /// let p = waylay_core::RobotParams::<f64>::paper();
    /// assert_eq!((p.half_track, p.wheel_radius, p.mass, p.inertia), (0.15, 0.03, 4.5, 3.0));
    /// ```
    pub fn paper() -> Self {
        let p = crate::paper::ROBOT;
        Self {
            half_track: T::lit(p.half_track),
            wheel_radius: T::lit(p.wheel_radius),
            mass: T::lit(p.mass),
            platform_mass: T::lit(p.mass),
            inertia: T::lit(p.inertia),
            wheel_inertia: T::ZERO,
            com_offset: T::ZERO,
        }
    }

    /// Effective translational mass `m + 2 I_w / R^2` (kg), the factor of `v'` in eq. 8.
    #[inline]
    pub fn effective_mass(&self) -> T {
        self.mass + T::TWO * self.wheel_inertia / self.wheel_radius.sq()
    }

    /// Effective rotational inertia `I + 2 L^2 I_w / R^2` (kg m^2), the factor of `w'` in eq. 8.
    #[inline]
    pub fn effective_inertia(&self) -> T {
        self.inertia + T::TWO * self.half_track.sq() * self.wheel_inertia / self.wheel_radius.sq()
    }

    /// Checks that every parameter is a physical magnitude ([`RobotField::accepted`]: lengths,
    /// masses and inertias in `[1e-6, 1e6]`, `I_w` in `[0, 1e6]`, `d` in `[-1e6, 1e6]`, and
    /// `m_c <= m`); returns the first offending field.
    pub fn check(&self) -> Result<(), RobotField> {
        for field in RobotField::ALL {
            // Compared in `T`: on an M4F a step of the C ABI checks its robot in hardware floats.
            let x = field.of(self);
            let within = field.accepted().range().is_some_and(|(lo, hi)| x >= T::lit(lo) && x <= T::lit(hi));
            if !within {
                return Err(field);
            }
        }
        if self.platform_mass > self.mass {
            return Err(RobotField::PlatformMass);
        }
        Ok(())
    }
}

/// A parameter of [`RobotParams`], as [`RobotParams::check`] names the first one it refuses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotField {
    /// `L` (m).
    HalfTrack,
    /// `R` (m).
    WheelRadius,
    /// `m` (kg).
    Mass,
    /// `m_c` (kg).
    PlatformMass,
    /// `I` (kg m^2).
    Inertia,
    /// `I_w` (kg m^2).
    WheelInertia,
    /// `d` (m).
    ComOffset,
}

impl RobotField {
    /// Every field, in the order [`RobotParams::check`] checks them.
    pub const ALL: [Self; 7] = [
        Self::HalfTrack,
        Self::WheelRadius,
        Self::Mass,
        Self::PlatformMass,
        Self::Inertia,
        Self::WheelInertia,
        Self::ComOffset,
    ];

    /// The field's name in [`RobotParams`].
    pub const fn name(self) -> &'static str {
        match self {
            Self::HalfTrack => "half_track",
            Self::WheelRadius => "wheel_radius",
            Self::Mass => "mass",
            Self::PlatformMass => "platform_mass",
            Self::Inertia => "inertia",
            Self::WheelInertia => "wheel_inertia",
            Self::ComOffset => "com_offset",
        }
    }

    /// The range [`RobotParams::check`] accepts it in, in its unit ([`RobotField::unit`]);
    /// `platform_mass` must also be at most `mass`.
    pub const fn accepted(self) -> Accepted {
        match self {
            Self::WheelInertia => Accepted::MagnitudeOrZero,
            Self::ComOffset => Accepted::SignedMagnitude,
            _ => Accepted::Magnitude,
        }
    }

    /// Its unit.
    pub const fn unit(self) -> &'static str {
        match self {
            Self::HalfTrack | Self::WheelRadius | Self::ComOffset => "m",
            Self::Mass | Self::PlatformMass => "kg",
            Self::Inertia | Self::WheelInertia => "kg m^2",
        }
    }

    /// What [`RobotParams::check`] accepts for it, in words with its unit.
    pub fn describe(self) -> impl core::fmt::Display {
        struct Described(RobotField);
        impl core::fmt::Display for Described {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                let also = if self.0 == RobotField::PlatformMass { ", at most mass" } else { "" };
                write!(f, "{}{also} ({})", self.0.accepted(), self.0.unit())
            }
        }
        Described(self)
    }

    /// Its value in `p`.
    pub fn of<T: Copy>(self, p: &RobotParams<T>) -> T {
        match self {
            Self::HalfTrack => p.half_track,
            Self::WheelRadius => p.wheel_radius,
            Self::Mass => p.mass,
            Self::PlatformMass => p.platform_mass,
            Self::Inertia => p.inertia,
            Self::WheelInertia => p.wheel_inertia,
            Self::ComOffset => p.com_offset,
        }
    }
}

impl<T: Real> Default for RobotParams<T> {
    fn default() -> Self {
        Self::paper()
    }
}
