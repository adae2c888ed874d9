//! Horizontal kinematics (thesis Eq. 17, with the appendix's signs).

/// Velocity over ground, m/s, from the water-relative motion plus the current:
/// `Xdot = Uc + U cos(psi) - v sin(psi)`, `Ydot = Vc + U sin(psi) + v cos(psi)`.
///
/// The text's Eq. 17 has a sign typo in the sway term; the appendix (used here) is
/// right. `cos_psi`/`sin_psi` are passed in so callers compute them once per step;
/// `current_mps` is (north, east).
#[inline]
pub fn kinematics(
    current_mps: (f64, f64),
    speed_mps: f64,
    v_mps: f64,
    cos_psi: f64,
    sin_psi: f64,
) -> (f64, f64) {
    (
        current_mps.0 + speed_mps * cos_psi - v_mps * sin_psi,
        current_mps.1 + speed_mps * sin_psi + v_mps * cos_psi,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_north_with_no_sway_moves_north_at_speed() {
        assert_eq!(kinematics((0.0, 0.0), 1.5, 0.0, 1.0, 0.0), (1.5, 0.0));
    }

    #[test]
    fn sway_to_starboard_on_a_north_heading_moves_east() {
        // Body y axis points to starboard: heading north, starboard is east.
        assert_eq!(kinematics((0.0, 0.0), 0.0, 0.3, 1.0, 0.0), (0.0, 0.3));
    }

    #[test]
    fn current_adds_over_ground() {
        let (xd, yd) = kinematics((0.2, -0.1), 1.0, 0.0, 0.0, 1.0);
        assert!((xd - 0.2).abs() < 1e-15 && (yd - 0.9).abs() < 1e-15);
    }
}
