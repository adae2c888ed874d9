//! Built-in scenarios, shipped as TOML text (`shoal show NAME` prints one).

/// A built-in scenario.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name used on the command line.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// The scenario text.
    pub toml: &'static str,
}

/// All presets, the default first.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "thesis",
        summary: "the thesis mission, no current, exactly as Appendix A computes it",
        toml: include_str!("../../scenarios/thesis.toml"),
    },
    Preset {
        name: "thesis-current",
        summary: "the thesis mission with a 0.2 m/s current to the north (Figures 13-17)",
        toml: include_str!("../../scenarios/thesis-current.toml"),
    },
    Preset {
        name: "thesis-corrected",
        summary: "the thesis mission with the appendix's departures corrected and physical actuators: fin servos, surge from thrust, a continuous speed law (docs/fidelity.md, docs/actuators.md)",
        toml: include_str!("../../scenarios/thesis-corrected.toml"),
    },
    Preset {
        name: "thesis-corrected-ideal",
        summary: "thesis-corrected with the appendix's ideal actuators: rudder applied at once, speed set directly (docs/fidelity.md)",
        toml: include_str!("../../scenarios/thesis-corrected-ideal.toml"),
    },
    Preset {
        name: "thesis-sonar",
        summary: "the thesis mission with a realistic FLS and a Kalman tracker (docs/sonar.md), seeded",
        toml: include_str!("../../scenarios/thesis-sonar.toml"),
    },
    Preset {
        name: "thesis-depth",
        summary: "the thesis mission with a depth change on each leg, the follower 2 m above its leader",
        toml: include_str!("../../scenarios/thesis-depth.toml"),
    },
    Preset {
        name: "dive-wedge",
        summary: "wedge-5-ideal descending 40 m at 10 m altitude over a sloping seabed",
        toml: include_str!("../../scenarios/dive-wedge.toml"),
    },
    Preset {
        name: "lost-contact",
        summary: "the leader starts behind the follower, out of its sonar's view: search, acquire, follow",
        toml: include_str!("../../scenarios/lost-contact.toml"),
    },
    Preset {
        name: "wedge-5",
        summary: "a leader and four followers in a wedge on the thesis mission, with fin servos, surge from thrust and a smoothed slot law",
        toml: include_str!("../../scenarios/wedge-5.toml"),
    },
    Preset {
        name: "wedge-5-ideal",
        summary: "wedge-5 with the appendix's ideal actuators (rudder and speed as commanded)",
        toml: include_str!("../../scenarios/wedge-5-ideal.toml"),
    },
    Preset {
        name: "thesis-modem",
        summary: "the thesis mission, the follower on the leader's position reports over an acoustic modem",
        toml: include_str!("../../scenarios/thesis-modem.toml"),
    },
    Preset {
        name: "wedge-5-modem",
        summary: "wedge-5-ideal with every follower on the leader's reports over one shared acoustic modem channel",
        toml: include_str!("../../scenarios/wedge-5-modem.toml"),
    },
    Preset {
        name: "chain-10",
        summary: "ten vehicles in a column, each following the one ahead, on the thesis mission",
        toml: include_str!("../../scenarios/chain-10.toml"),
    },
    Preset {
        name: "obstacle-field",
        summary: "a leader and four followers in a wedge through a seeded field of rocks, avoiding them by sonar",
        toml: include_str!("../../scenarios/obstacle-field.toml"),
    },
    Preset {
        name: "pier",
        summary: "a column of five along a wall and round its end, each keeping off it by sonar",
        toml: include_str!("../../scenarios/pier.toml"),
    },
    Preset {
        name: "fleet-1000",
        summary: "a leader and 999 followers in a grid formation, 600 s, recorded every 5 s",
        toml: include_str!("../../scenarios/fleet-1000.toml"),
    },
];

/// The preset with this name.
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}
