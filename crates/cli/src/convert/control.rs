//! Controllers and desired-heading strategies from their sections.

use super::Check;
use crate::error::{CliResult, InputError};
use crate::schema::{ControllerSection, HeadingSection, Lambda2Mode, StrategyName};
use std::path::Path;
use waylay_core::{
    Backstepping, Controller, HeadingStrategy, InterceptHeading, Kanayama, Lambda2, LineOfSight,
    ShuntingModel, SlidingMode,
};

pub(super) fn controller_of(
    c: &Check<'_>,
    section: &ControllerSection,
) -> Result<Controller<f64>, InputError> {
    Ok(match *section {
        ControllerSection::SlidingMode {
            g1,
            g2,
            phi,
            lambda1,
            lambda2,
            lambda3,
            lambda2_mode,
            kappa,
            singularity_margin,
        } => {
            let lambda2 = match lambda2_mode {
                Lambda2Mode::Fixed => Lambda2::Fixed(lambda2),
                Lambda2Mode::StateDependent => {
                    if !(0.0..=1.0).contains(&kappa) {
                        return Err(c.fail("controller.kappa", kappa, "a number in [0, 1]"));
                    }
                    Lambda2::StateDependent { kappa }
                }
            };
            for (k, v) in [("g1", g1), ("g2", g2), ("lambda2", lambda2_value(lambda2))] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            for (k, v) in [
                ("phi", phi),
                ("lambda1", lambda1),
                ("lambda3", lambda3),
                ("singularity_margin", singularity_margin),
            ] {
                c.positive(&format!("controller.{k}"), v)?;
            }
            Controller::SlidingMode(SlidingMode {
                phi,
                lambda1,
                lambda2,
                lambda3,
                g1,
                g2,
                singularity_margin,
            })
        }
        ControllerSection::Backstepping { k1, k2, k3, a, b, d } => {
            let d = d.unwrap_or(b);
            for (k, v) in [("k1", k1), ("k2", k2), ("k3", k3), ("a", a)] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            c.positive("controller.b", b)?;
            c.positive("controller.d", d)?;
            Controller::Backstepping(Backstepping {
                k1,
                k2,
                k3,
                shunting: ShuntingModel { a, b, d },
                v_x: 0.0,
            })
        }
        ControllerSection::Kanayama { kx, ky, ktheta } => {
            for (k, v) in [("kx", kx), ("ky", ky), ("ktheta", ktheta)] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            Controller::Kanayama(Kanayama { kx, ky, ktheta })
        }
    })
}

fn lambda2_value(l: Lambda2<f64>) -> f64 {
    match l {
        Lambda2::Fixed(v) => v,
        Lambda2::StateDependent { .. } => 0.0,
    }
}

/// The controller of a `[controller]` section (validated).
pub fn controller(path: &Path, src: &str, section: &ControllerSection) -> CliResult<Controller<f64>> {
    Ok(controller_of(&Check { path, src }, section)?)
}

/// The core strategy of a `[heading]` section with `strategy` in place of its own.
pub fn strategy(h: &HeadingSection, name: StrategyName) -> HeadingStrategy<f64> {
    let blend = |default: Option<f64>| match h.blend_radius {
        Some(r) if r > 0.0 => Some(r),
        Some(_) => None,
        None => default,
    };
    match name {
        StrategyName::Reference => HeadingStrategy::Reference,
        StrategyName::LineOfSight => HeadingStrategy::LineOfSight(LineOfSight { blend_radius: blend(None) }),
        StrategyName::Intercept => HeadingStrategy::Intercept(InterceptHeading {
            min_speed: h.min_speed,
            nominal_speed: h.nominal_speed,
            blend_radius: blend(Some(0.05)),
        }),
    }
}
