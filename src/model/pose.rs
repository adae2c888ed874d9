//! Where a vehicle is, as every stage and observer sees it ([`Pose`]), and
//! where it starts ([`Start`]), whatever its model.

/// Where a vehicle is and how it turns, as sensors, pilots and observers see it:
/// position (X north, Y east, m), heading clockwise from north (rad, not
/// wrapped) with its cosine and sine, and yaw rate (rad/s); with a vertical
/// plane, depth, pitch, heave and pitch rate (zero without). Derived from the
/// state once per step ([`State::pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// Heading, rad, clockwise from north.
    pub psi_rad: f64,
    /// cos(psi).
    pub cos_psi: f64,
    /// sin(psi).
    pub sin_psi: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
    /// Depth, m, positive down (0 for a model without a vertical plane).
    pub z_m: f64,
    /// Pitch, rad, positive nose up.
    pub theta_rad: f64,
    /// cos(theta).
    pub cos_theta: f64,
    /// sin(theta).
    pub sin_theta: f64,
    /// Heave velocity, m/s, positive down.
    pub w_mps: f64,
    /// Pitch rate, rad/s.
    pub q_radps: f64,
}

impl Default for Pose {
    fn default() -> Self {
        Pose {
            x_m: 0.0,
            y_m: 0.0,
            psi_rad: 0.0,
            cos_psi: 1.0,
            sin_psi: 0.0,
            r_radps: 0.0,
            z_m: 0.0,
            theta_rad: 0.0,
            cos_theta: 1.0,
            sin_theta: 0.0,
            w_mps: 0.0,
            q_radps: 0.0,
        }
    }
}

impl Pose {
    /// The pose of a vehicle in the horizontal plane: at (`x_m`, `y_m`),
    /// heading `psi_rad` (its cosine and sine by [`cos_sin`](crate::angle::cos_sin))
    /// and turning at `r_radps`; level, at the surface.
    #[inline]
    pub fn level(x_m: f64, y_m: f64, psi_rad: f64, r_radps: f64) -> Pose {
        let (cos_psi, sin_psi) = crate::angle::cos_sin(psi_rad);
        Pose {
            x_m,
            y_m,
            psi_rad,
            cos_psi,
            sin_psi,
            r_radps,
            ..Pose::default()
        }
    }

    /// The heading's (cos, sin).
    #[inline]
    pub fn trig(&self) -> (f64, f64) {
        (self.cos_psi, self.sin_psi)
    }

    /// The pitch's (cos, sin).
    #[inline]
    pub fn pitch_trig(&self) -> (f64, f64) {
        (self.cos_theta, self.sin_theta)
    }

    /// The horizontal distance to `other`, m: the separation of two
    /// vehicles, as the statistics and the environments measure it.
    #[inline]
    pub fn distance_m(&self, other: &Pose) -> f64 {
        let (dx, dy) = (other.x_m - self.x_m, other.y_m - self.y_m);
        (dx * dx + dy * dy).sqrt()
    }
}

/// Where a vehicle starts, whatever its model (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Start {
    /// North, m.
    pub x_m: f64,
    /// East, m.
    pub y_m: f64,
    /// Depth, m, positive down (0 without a vertical plane).
    pub z_m: f64,
    /// Heading, rad, clockwise from north.
    pub psi_rad: f64,
    /// Sway velocity, m/s.
    pub v_mps: f64,
    /// Yaw rate, rad/s.
    pub r_radps: f64,
    /// Forward speed through the water, m/s (for a model whose speed is a state).
    pub u_mps: f64,
}
