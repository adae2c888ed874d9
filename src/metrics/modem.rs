//! A modem follower's channel statistics: what it sent and heard, and how
//! old its target's reports were when they arrived.

use std::sync::Arc;

use serde::Serialize;

use crate::modem::Channel;
use crate::sim::MeasurementView;

/// What a modem follower's summary says of its channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModemSummary {
    /// Bytes the follower sent.
    pub bytes_sent: u64,
    /// Bytes of the packets it decoded (from every broadcaster).
    pub bytes_received: u64,
    /// Packets of other vehicles on the channel.
    pub packets_heard: u64,
    /// Of them, the share lost, 0..1.
    pub packet_loss_fraction: f64,
    /// Reports of its target delivered.
    pub target_reports: u64,
    /// Mean age of a target report when it arrived, s (travel and airtime).
    pub report_age_mean_s: Option<f64>,
    /// Mean time between target reports, s.
    pub report_interval_mean_s: Option<f64>,
    /// Share of the time the channel carries a packet, `airtime / slot`.
    pub channel_utilisation: f64,
    /// Broadcasters sharing the channel.
    pub broadcasters: usize,
    /// Time between one broadcaster's slots, s: `broadcasters x slot_s`.
    pub cycle_s: f64,
}

/// The running sums behind a [`ModemSummary`].
#[derive(Debug, Clone)]
pub struct ModemAcc {
    channel: Arc<Channel>,
    bytes_sent: u64,
    bytes_received: u64,
    heard: u64,
    lost: u64,
    reports: u64,
    sum_age_s: f64,
    first_report_s: f64,
    last_report_s: f64,
}

impl ModemAcc {
    /// Sums for a follower on `channel`.
    pub fn new(channel: Arc<Channel>) -> ModemAcc {
        ModemAcc {
            channel,
            bytes_sent: 0,
            bytes_received: 0,
            heard: 0,
            lost: 0,
            reports: 0,
            sum_age_s: 0.0,
            first_report_s: f64::NAN,
            last_report_s: f64::NAN,
        }
    }

    /// One step's listening.
    pub fn on_listen(&mut self, p: &MeasurementView<'_>) {
        let m = p.measurements;
        self.bytes_sent += m.modem.bytes_sent;
        self.bytes_received += m.modem.bytes_received;
        self.heard += m.modem.packets_heard;
        self.lost += m.modem.packets_lost;
        for r in &m.reports {
            if self.reports == 0 {
                self.first_report_s = p.t_s;
            }
            self.reports += 1;
            self.sum_age_s += p.t_s - r.t_s;
            self.last_report_s = p.t_s;
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> ModemSummary {
        let c = &self.channel;
        ModemSummary {
            bytes_sent: self.bytes_sent,
            bytes_received: self.bytes_received,
            packets_heard: self.heard,
            packet_loss_fraction: if self.heard > 0 {
                self.lost as f64 / self.heard as f64
            } else {
                0.0
            },
            target_reports: self.reports,
            report_age_mean_s: (self.reports > 0).then(|| self.sum_age_s / self.reports as f64),
            report_interval_mean_s: (self.reports > 1)
                .then(|| (self.last_report_s - self.first_report_s) / (self.reports - 1) as f64),
            channel_utilisation: c.utilisation(),
            broadcasters: c.broadcasters.len(),
            cycle_s: c.broadcasters.len() as f64 * c.slot_s,
        }
    }
}
