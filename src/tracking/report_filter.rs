//! A modem follower's estimator: a constant-velocity Kalman filter on its
//! target's position reports, which arrive late and are stamped with the time
//! they were sent, its estimate propagated to the present.
//!
//! State `x = [X, Y, VX, VY]` (north, east) with the white-noise acceleration
//! motion of [`kalman`](super::kalman) (PSD `q`). A report is a measurement of
//! the whole state at its own time stamp `t_r`:
//!
//! ```text
//! z = [x_r, y_r, vx_r, vy_r],  H = I,  R = diag(sp^2, sp^2, sv^2, sv^2)
//! first report:   x = z, P = R
//! each report:    predict from the previous report's time to t_r, then
//!                 S = P + R,  x = z + R S^-1 (x - z),  P = R - R S^-1 R   (K = I - R S^-1)
//! estimate at t:  x_n, P_n of the newest report predicted by tau = min(t - t_n, coast_s):
//!                 p = p_n + v_n tau,  P = F P_n F' + Q(tau)
//! ```
//!
//! so a noise-free report (`R = 0`) is taken as it is (`K = I`) and the
//! estimate is that report dead-reckoned with its own velocity. After
//! `coast_s` without a report newer than the newest the target is lost and the
//! estimate stops.
//!
//! Out-of-sequence reports (stamped before the newest one processed) are
//! handled by reprocessing: the last [`HISTORY`] reports are kept in time
//! order with the filter's posterior after each; a late one is put in its
//! place and the filter re-run from there over it and the reports after it,
//! which is exactly the filter over the reports in time order (the exact
//! solution the approximate one-step updates are measured against: Bar-Shalom,
//! "Update with out-of-sequence measurements in tracking: exact solution",
//! IEEE Trans. AES 38(3), 2002). A report older than every one kept, once
//! [`HISTORY`] are kept or older ones have been let go of, is discarded.

use nalgebra::{Matrix4, Vector4};

use crate::model::Pose;
use crate::sensor::{Contact, Measurements, Report};

use super::kalman::CvKalman;
use super::{ContactState, Estimate, Estimator, TargetEstimate};

/// Reports kept for reprocessing an out-of-sequence one.
pub const HISTORY: usize = 16;

/// The filter's noise and coasting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportModel {
    /// Standard deviation of a report's position, per axis, m.
    pub position_sd_m: f64,
    /// Standard deviation of a report's velocity, per axis, m/s.
    pub velocity_sd_mps: f64,
    /// Power spectral density of the target's acceleration, per axis, m^2/s^3.
    pub accel_psd_m2_per_s3: f64,
    /// A target with no report for this long is lost, s.
    pub coast_s: f64,
}

/// One processed report and the filter after it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    /// The report's time stamp, s.
    t_s: f64,
    /// The report as a measurement.
    z: Vector4<f64>,
    /// The depth it gives, m.
    depth_m: f64,
    /// The filter after it, at `t_s`.
    after: CvKalman,
}

/// The Kalman filter on the target's reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFilter {
    model: ReportModel,
    r: Matrix4<f64>,
    /// The kept reports in time order (stable for equal stamps), `len` of them.
    nodes: [Node; HISTORY],
    len: usize,
    /// Some report has been let go of to make room.
    forgot: bool,
    out: TargetEstimate,
}

impl ReportFilter {
    /// A filter with no report yet.
    pub fn new(model: ReportModel) -> ReportFilter {
        let (sp, sv) = (model.position_sd_m, model.velocity_sd_mps);
        let r = Matrix4::from_diagonal(&Vector4::new(sp * sp, sp * sp, sv * sv, sv * sv));
        let none = Node {
            t_s: 0.0,
            z: Vector4::zeros(),
            depth_m: 0.0,
            after: CvKalman::at(0.0, Vector4::zeros(), r, model.accel_psd_m2_per_s3),
        };
        ReportFilter {
            model,
            r,
            nodes: [none; HISTORY],
            len: 0,
            forgot: false,
            out: TargetEstimate::default(),
        }
    }

    /// The filter after the newest report (at its time stamp).
    pub fn newest(&self) -> Option<&CvKalman> {
        self.len.checked_sub(1).map(|i| &self.nodes[i].after)
    }

    /// Takes one report; false when it is too old to be placed.
    fn take(&mut self, rep: &Report) -> bool {
        let t = rep.t_s;
        // After every kept report with a stamp at or before it.
        let at = self.nodes[..self.len].partition_point(|n| n.t_s <= t);
        if at == 0 && (self.forgot || self.len == HISTORY) {
            return false;
        }
        let at = if self.len == HISTORY {
            self.nodes.copy_within(1.., 0);
            self.len -= 1;
            self.forgot = true;
            at - 1
        } else {
            at
        };
        self.nodes.copy_within(at..self.len, at + 1);
        self.len += 1;
        self.nodes[at].t_s = t;
        self.nodes[at].z = Vector4::new(rep.x_m, rep.y_m, rep.vx_mps, rep.vy_mps);
        self.nodes[at].depth_m = rep.z_m;
        for i in at..self.len {
            self.refilter(i);
        }
        true
    }

    /// The filter after node `i` from the one after node `i - 1`.
    fn refilter(&mut self, i: usize) {
        let (t_s, z) = (self.nodes[i].t_s, self.nodes[i].z);
        let q = self.model.accel_psd_m2_per_s3;
        self.nodes[i].after = if i == 0 {
            CvKalman::at(t_s, z, self.r, q)
        } else {
            let prev = &self.nodes[i - 1].after;
            let (x, p) = prev.predicted(t_s - prev.t_s);
            let mut k = CvKalman::at(t_s, x, p, q);
            k.update_state(&z, &self.r);
            k
        };
    }
}

impl Estimator for ReportFilter {
    #[inline]
    fn update(&mut self, t_s: f64, _dt_s: f64, own: &Pose, m: &Measurements) {
        let mut fresh = false;
        for r in &m.reports {
            fresh |= self.take(r);
        }
        let Some(k) = self.newest() else {
            self.out.contact = ContactState::Unseen;
            return;
        };
        let age_s = t_s - k.t_s;
        let lost = age_s > self.model.coast_s;
        let (x, p) = k.predicted(age_s.min(self.model.coast_s));
        let e = Estimate {
            t_s,
            x_m: x[0],
            y_m: x[1],
            vx_mps: x[2],
            vy_mps: x[3],
        };
        let (dx, dy) = (e.x_m - own.x_m, e.y_m - own.y_m);
        let relative = Contact {
            range_m: (dy * dy + dx * dx).sqrt(),
            bearing_rad: crate::angle::atan2(dy, dx) - own.psi_rad,
            dx_m: dx,
            dy_m: dy,
            // A report carries a horizontal position only.
            dz_m: 0.0,
        };
        self.out.state = Some(e);
        self.out.covariance = Some(p);
        // The newest report's depth (a report carries the sender's gauge).
        self.out.z_m = (!lost).then(|| self.nodes[self.len - 1].depth_m);
        self.out.lost = lost;
        self.out.relative = (!lost).then_some(relative);
        self.out.estimated = Some(relative);
        self.out.contact = if lost {
            ContactState::Unseen
        } else if fresh {
            ContactState::Reported
        } else {
            ContactState::Reckoned
        };
    }

    #[inline]
    fn estimate(&self) -> &TargetEstimate {
        &self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{State, VehicleState};

    fn model(sp: f64, sv: f64, q: f64, coast_s: f64) -> ReportModel {
        ReportModel {
            position_sd_m: sp,
            velocity_sd_mps: sv,
            accel_psd_m2_per_s3: q,
            coast_s,
        }
    }

    fn report(t_s: f64, x_m: f64, vx_mps: f64) -> Report {
        Report {
            from: 0,
            t_s,
            x_m,
            y_m: 5.0,
            psi_rad: 0.0,
            vx_mps,
            vy_mps: 0.0,
            z_m: 0.0,
        }
    }

    fn with(reports: &[Report]) -> Measurements {
        let mut m = Measurements::default();
        m.reports.extend_from_slice(reports);
        m
    }

    fn own() -> Pose {
        VehicleState::default().pose()
    }

    /// The estimate's state and covariance at `t_s` after these steps, each
    /// a time and the reports delivered in it.
    fn run(f: &mut ReportFilter, steps: &[(f64, &[Report])]) -> (Estimate, Matrix4<f64>) {
        for &(t, reps) in steps {
            f.update(t, 0.5, &own(), &with(reps));
        }
        (
            f.estimate().state.unwrap(),
            f.estimate().covariance.unwrap(),
        )
    }

    #[test]
    fn the_estimate_carries_the_newest_reports_depth_until_the_target_is_lost() {
        let mut d = ReportFilter::new(model(0.1, 0.05, 0.01, 10.0));
        let at = |t_s: f64, z_m: f64| Report {
            z_m,
            ..report(t_s, 10.0, 1.5)
        };
        d.update(1.0, 0.5, &own(), &with(&[at(0.5, 12.5)]));
        assert_eq!(d.estimate().z_m, Some(12.5));
        // A late report stamped before the newest does not replace its depth.
        d.update(3.0, 0.5, &own(), &with(&[at(2.5, 14.0), at(1.5, 13.0)]));
        assert_eq!(d.estimate().z_m, Some(14.0));
        d.update(12.0, 0.5, &own(), &Measurements::default());
        assert_eq!(d.estimate().z_m, Some(14.0), "9.5 s old: still held");
        d.update(13.0, 0.5, &own(), &Measurements::default());
        assert!(d.estimate().lost);
        assert_eq!(d.estimate().z_m, None);
    }

    #[test]
    fn a_noise_free_report_is_reckoned_forward_with_its_velocity_then_stops() {
        let mut d = ReportFilter::new(model(0.0, 0.0, 1.0, 10.0));
        d.update(0.0, 0.5, &own(), &Measurements::default());
        assert_eq!(d.estimate().contact, ContactState::Unseen);
        assert!(d.estimate().state.is_none());
        // Sent at 2 s from x = 10 at 1.5 m/s north, 0.5 m/s west; heard at 3 s.
        let r = Report {
            vy_mps: -0.5,
            ..report(2.0, 10.0, 1.5)
        };
        d.update(3.0, 0.5, &own(), &with(&[r]));
        let e = d.estimate();
        assert_eq!(e.contact, ContactState::Reported);
        let s = e.state.unwrap();
        assert_eq!((s.x_m, s.y_m, s.vx_mps, s.vy_mps), (11.5, 4.5, 1.5, -0.5));
        let c = e.relative.unwrap();
        assert!((c.range_m - (11.5f64 * 11.5 + 4.5 * 4.5).sqrt()).abs() < 1e-12);
        // A second noise-free report is taken as it is (K = I), exactly.
        let r2 = Report {
            vy_mps: 0.25,
            ..report(4.0, 13.25, 1.0)
        };
        d.update(4.0, 0.5, &own(), &with(&[r2]));
        let s = d.estimate().state.unwrap();
        assert_eq!((s.x_m, s.y_m, s.vx_mps, s.vy_mps), (13.25, 5.0, 1.0, 0.25));
        assert_eq!(d.estimate().covariance.unwrap(), Matrix4::zeros());
        // 6 s later, no report: 13.25 + 1 x 6.
        d.update(10.0, 0.5, &own(), &Measurements::default());
        assert_eq!(d.estimate().contact, ContactState::Reckoned);
        assert_eq!(d.estimate().state.unwrap().x_m, 19.25);
        // Past the coast: lost, held at 10 s after the report.
        d.update(20.0, 0.5, &own(), &Measurements::default());
        let e = d.estimate();
        assert!(e.lost && e.relative.is_none());
        assert_eq!(e.contact, ContactState::Unseen);
        assert_eq!(e.state.unwrap().x_m, 23.25);
    }

    // By hand, per axis, sp = 1 m, sv = 0.1 m/s, q = 0.003 m^2/s^3: report A
    // at 0 s (x 0, v 1) starts the filter at P = diag(1, 0.01); predicted to
    // 10 s: x 10, v 1, P = [1 + 100 0.01 + q 1000/3, 0.1 + q 50; ., 0.01 + 10 q]
    // = [3, 0.25; 0.25, 0.04]. Report B at 10 s (x 12, v 1.1): S = P + R =
    // [4, 0.25; 0.25, 0.05], |S| = 0.1375, R S^-1 = [0.05, -0.25; -0.0025,
    // 0.04] / 0.1375; x - z = (-2, -0.1), so x+ = (12 - 0.075 / 0.1375,
    // 1.1 + 0.001 / 0.1375) = (126/11, 609/550) and P+ = R - R S^-1 R =
    // [7/11, 1/55; 1/55, 39/5500]. At 12 s: x = 126/11 + 2 609/550 =
    // 3759/275, P = [7/11 + 4/55 + 4 39/5500 + 8 q/3, 1/55 + 2 39/5500 + 2 q;
    // ., 39/5500 + 2 q] = [41/55, 211/5500; ., 18/1375].
    const HAND_X_12: f64 = 3759.0 / 275.0;

    fn hand_model() -> ReportModel {
        model(1.0, 0.1, 0.003, 60.0)
    }

    fn hand_a() -> Report {
        report(0.0, 0.0, 1.0)
    }

    fn hand_b() -> Report {
        report(10.0, 12.0, 1.1)
    }

    #[test]
    fn a_late_report_gives_the_estimate_of_the_same_report_on_time_by_hand() {
        let mut on_time = ReportFilter::new(hand_model());
        let (a, pa) = run(
            &mut on_time,
            &[(0.0, &[hand_a()]), (10.0, &[hand_b()]), (12.0, &[])],
        );
        let mut late = ReportFilter::new(hand_model());
        let (b, pb) = run(&mut late, &[(0.0, &[hand_a()]), (12.0, &[hand_b()])]);
        for (e, p) in [(a, pa), (b, pb)] {
            assert!((e.x_m - HAND_X_12).abs() < 1e-12, "{}", e.x_m);
            assert!((e.vx_mps - 609.0 / 550.0).abs() < 1e-12);
            assert!((e.y_m - 5.0).abs() < 1e-12 && e.vy_mps.abs() < 1e-12);
            assert!((p[(0, 0)] - 41.0 / 55.0).abs() < 1e-12);
            assert!((p[(0, 2)] - 211.0 / 5500.0).abs() < 1e-12);
            assert!((p[(2, 0)] - 211.0 / 5500.0).abs() < 1e-12);
            assert!((p[(2, 2)] - 18.0 / 1375.0).abs() < 1e-12);
            assert!(p[(0, 1)].abs() < 1e-15 && p[(0, 3)].abs() < 1e-15);
        }
        // The east axis has the same variances (its reports agree, y = 5).
        assert!((pa[(1, 1)] - 41.0 / 55.0).abs() < 1e-12);
        assert_eq!(late.estimate().contact, ContactState::Reported);
        assert_eq!(on_time.estimate().contact, ContactState::Reckoned);
    }

    #[test]
    fn between_reports_the_estimate_moves_at_the_filtered_velocity() {
        let mut f = ReportFilter::new(hand_model());
        run(&mut f, &[(0.0, &[hand_a()]), (10.0, &[hand_b()])]);
        let (x0, v0) = (126.0 / 11.0, 609.0 / 550.0);
        for tau in [0.0, 0.5, 2.0, 7.25] {
            let (e, p) = run(&mut f, &[(10.0 + tau, &[])]);
            assert!((e.x_m - (x0 + v0 * tau)).abs() < 1e-12, "{tau}");
            assert!((e.vx_mps - v0).abs() < 1e-12);
            // P_xx = 7/11 + 2 tau / 55 + tau^2 39/5500 + q tau^3 / 3.
            let pxx =
                7.0 / 11.0 + 2.0 * tau / 55.0 + tau * tau * 39.0 / 5500.0 + 0.001 * tau.powi(3);
            assert!((p[(0, 0)] - pxx).abs() < 1e-12, "{tau}");
        }
    }

    /// Reports of a target turning slowly, each with its own offsets.
    fn wandering(i: usize) -> Report {
        let t = 7.5 * i as f64;
        Report {
            from: 0,
            t_s: t,
            x_m: 1.5 * t + (i as f64 * 1.7).sin(),
            y_m: 0.01 * t * t + (i as f64 * 0.3).cos(),
            psi_rad: 0.0,
            vx_mps: 1.5 + 0.1 * (i as f64 * 2.1).sin(),
            vy_mps: 0.02 * t,
            z_m: 0.0,
        }
    }

    #[test]
    fn reports_out_of_order_give_the_estimate_of_the_reports_in_order() {
        let m = model(0.7, 0.08, 0.02, 1e9);
        let mut in_order = ReportFilter::new(m);
        for i in 0..12 {
            run(&mut in_order, &[(7.5 * i as f64 + 2.0, &[wandering(i)])]);
        }
        let (a, pa) = run(&mut in_order, &[(100.0, &[])]);
        // The same reports, the pair 4 and 5 swapped, 9 held back until the
        // end and 2 and 3 delivered together newest first.
        let order: [&[usize]; 10] = [
            &[0],
            &[1],
            &[3, 2],
            &[5],
            &[4],
            &[6],
            &[7],
            &[8],
            &[10],
            &[11],
        ];
        let mut shuffled = ReportFilter::new(m);
        for (s, idx) in order.iter().enumerate() {
            let reps: Vec<Report> = idx.iter().map(|&i| wandering(i)).collect();
            run(&mut shuffled, &[(7.5 * s as f64 + 2.0, &reps)]);
        }
        let (b, pb) = run(&mut shuffled, &[(100.0, &[wandering(9)])]);
        for (u, w) in [
            (a.x_m, b.x_m),
            (a.y_m, b.y_m),
            (a.vx_mps, b.vx_mps),
            (a.vy_mps, b.vy_mps),
        ] {
            assert!((u - w).abs() < 1e-12, "{u} vs {w}");
        }
        assert!((pa - pb).abs().max() < 1e-12);
        // The late report moved the estimate: it was used.
        let mut without = ReportFilter::new(m);
        for i in (0..12).filter(|&i| i != 9) {
            run(&mut without, &[(7.5 * i as f64 + 2.0, &[wandering(i)])]);
        }
        let (c, _) = run(&mut without, &[(100.0, &[])]);
        assert!((c.x_m - a.x_m).abs() > 1e-6);
    }

    #[test]
    fn a_report_older_than_the_history_is_discarded() {
        let m = model(0.7, 0.08, 0.02, 1e9);
        let mut f = ReportFilter::new(m);
        for i in 1..=HISTORY + 1 {
            run(&mut f, &[(7.5 * i as f64, &[wandering(i)])]);
        }
        let before = f.clone();
        // Report 1 has been let go of; report 0 is older than every one kept.
        f.update(200.0, 0.5, &own(), &with(&[wandering(0)]));
        let mut g = before.clone();
        g.update(200.0, 0.5, &own(), &Measurements::default());
        assert_eq!(f.estimate(), g.estimate());
        assert_eq!(f.estimate().contact, ContactState::Reckoned);
        // One between the kept ones is taken.
        let mut h = before;
        h.update(200.0, 0.5, &own(), &with(&[report(7.5 * 5.5, 0.0, 0.0)]));
        assert_eq!(h.estimate().contact, ContactState::Reported);
        assert_ne!(h.estimate().state, g.estimate().state);
    }

    // Steady state by hand, per axis: reports every T = 2 s, position sd
    // sqrt(2) m (r = 2 m^2), velocity exact (sv = 0), q = 1.5 m^2/s^3. With
    // the velocity exact the posterior is P = diag(p, 0), and the
    // prediction M = F P F' + Q = [p + q T^3/3, q T^2/2; q T^2/2, q T]
    // = [p + 4, 3; 3, 3]. The position given the exact velocity has variance
    // m = M_xx - M_xv^2 / M_vv = p + q T^3 / 12 = p + 1, combined with the
    // report's: p = r m / (m + r), so p^2 + p - 2 = 0, p = 1 m^2. Then
    // M = [5, 3; 3, 3], S = M + R = [7, 3; 3, 3], |S| = 12, and
    // K = M S^-1 = [5, 3; 3, 3] [3, -3; -3, 7] / 12 = [1/2, 1/2; 0, 1].
    #[test]
    fn the_steady_state_covariance_and_gain_match_the_hand_figures() {
        let m = model(2f64.sqrt(), 0.0, 1.5, 1e9);
        let mut f = ReportFilter::new(m);
        let straight = |i: usize| Report {
            from: 0,
            t_s: 2.0 * i as f64,
            x_m: 3.0 * i as f64,
            y_m: -(i as f64),
            psi_rad: 0.0,
            vx_mps: 1.5,
            vy_mps: -0.5,
            z_m: 0.0,
        };
        for i in 0..60 {
            run(&mut f, &[(2.0 * i as f64, &[straight(i)])]);
        }
        let (_, p) = run(&mut f, &[(118.0, &[])]);
        let want = Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 0.0, 0.0));
        assert!((p - want).abs().max() < 1e-12, "{p}");
        // The prediction to the next report, M = [5, 3; 3, 3].
        let (_, mp) = f.newest().unwrap().predicted(2.0);
        assert!((mp[(0, 0)] - 5.0).abs() < 1e-12 && (mp[(0, 2)] - 3.0).abs() < 1e-12);
        assert!((mp[(2, 2)] - 3.0).abs() < 1e-12 && (mp[(1, 1)] - 5.0).abs() < 1e-12);
        // The gain, from the response to a report off the track: 1 m north
        // moves the estimate 1/2 m; 1 m/s north moves it 1/2 m and its
        // velocity 1 m/s.
        let on = straight(60);
        for (dx, dv, want_dx, want_dv) in [(1.0, 0.0, 0.5, 0.0), (0.0, 1.0, 0.5, 1.0)] {
            let mut g = f.clone();
            let off = Report {
                x_m: on.x_m + dx,
                vx_mps: on.vx_mps + dv,
                ..on
            };
            let (e, _) = run(&mut g, &[(120.0, &[off])]);
            assert!(
                (e.x_m - (on.x_m + want_dx)).abs() < 1e-12,
                "{}",
                e.x_m - on.x_m
            );
            assert!((e.vx_mps - (on.vx_mps + want_dv)).abs() < 1e-12);
            assert!((e.y_m - on.y_m).abs() < 1e-12);
        }
    }
}
