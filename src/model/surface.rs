//! A control surface (a rudder, the stern planes): its deflection limit and,
//! with a servo ([`Fin`]), the lag and rate limit between the command and the
//! angle the hull sees.

use super::fin::Fin;

/// A control surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Largest deflection, rad (infinite: none, as the appendix's follower).
    pub limit_rad: f64,
    /// The servo (None: ideal, the surface is the saturated command, as in
    /// the appendix).
    pub servo: Option<Fin>,
}

impl Surface {
    /// An ideal surface limited to `limit_rad`.
    pub const fn ideal(limit_rad: f64) -> Surface {
        Surface {
            limit_rad,
            servo: None,
        }
    }

    /// A surface moved by `fin`, limited to `limit_rad`.
    pub const fn servo(limit_rad: f64, fin: Fin) -> Surface {
        Surface {
            limit_rad,
            servo: Some(fin),
        }
    }

    /// The command `d` saturated at the limit, sign kept.
    #[inline]
    pub fn saturate(&self, d: f64) -> f64 {
        if d.abs() > self.limit_rad {
            self.limit_rad * d.signum()
        } else {
            d
        }
    }

    /// The angle the hull sees over a step commanded `command_rad`: the
    /// saturated command, or with a servo its mean angle over the step
    /// ([`Fin::step`]), the servo moved to the step's end.
    #[inline]
    pub fn step(&mut self, command_rad: f64) -> f64 {
        let d = self.saturate(command_rad);
        match &mut self.servo {
            Some(fin) => fin.step(d),
            None => d,
        }
    }

    /// Whether the surface is a servo.
    pub fn is_servo(&self) -> bool {
        self.servo.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ideal_surface_is_the_saturated_command() {
        let mut s = Surface::ideal(0.2);
        assert_eq!(s.step(0.1), 0.1);
        assert_eq!(s.step(-0.5), -0.2);
        let mut free = Surface::ideal(f64::INFINITY);
        assert_eq!(free.step(3.0), 3.0);
    }
}
