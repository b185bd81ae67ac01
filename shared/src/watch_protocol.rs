//! The words `/watch`'s page and the browser client share: the run's buttons and keys and
//! the overlays. Both ends are ours (the server writes them into the page as `data-watch`
//! and `data-overlay` attributes, the client reads them back), so they are enums with one
//! name each, written here once.

/// Simulated ticks per frame-clock tick (60 Hz): how fast a watched run goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Speed {
    X1,
    X4,
    X16,
}

impl Speed {
    pub const ALL: [Speed; 3] = [Speed::X1, Speed::X4, Speed::X16];

    pub fn ticks(self) -> u32 {
        match self {
            Speed::X1 => 1,
            Speed::X4 => 4,
            Speed::X16 => 16,
        }
    }

    pub fn from_ticks(ticks: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.ticks() == ticks)
    }
}

/// What a button or key of `/watch` does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WatchAction {
    /// Pause or resume.
    Pause,
    /// One tick, paused.
    Step,
    Speed(Speed),
    /// A human takes the swarm (a direction key).
    TakeOver,
    /// The human hands it back to the controller.
    HandBack,
    /// Watch again (a reload).
    Restart,
}

impl WatchAction {
    /// The page's buttons, in their order.
    pub const BUTTONS: [WatchAction; 7] = [
        WatchAction::Pause,
        WatchAction::Step,
        WatchAction::Speed(Speed::X1),
        WatchAction::Speed(Speed::X4),
        WatchAction::Speed(Speed::X16),
        WatchAction::HandBack,
        WatchAction::Restart,
    ];

    /// The name in `data-watch`.
    pub fn name(self) -> &'static str {
        match self {
            WatchAction::Pause => "pause",
            WatchAction::Step => "step",
            WatchAction::Speed(Speed::X1) => "speed-1",
            WatchAction::Speed(Speed::X4) => "speed-4",
            WatchAction::Speed(Speed::X16) => "speed-16",
            WatchAction::TakeOver => "take-over",
            WatchAction::HandBack => "hand-back",
            WatchAction::Restart => "restart",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::BUTTONS
            .into_iter()
            .chain([WatchAction::TakeOver])
            .find(|a| a.name() == name)
    }
}

/// What `/watch` can draw over the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Overlay {
    /// The planner's direction per cell.
    Policy,
    /// The region the controller works in, and its corner.
    Region,
    /// The swarm's mean, covariance ellipse and the variance thresholds.
    Statistics,
    /// The potential field around the object.
    Field,
    /// The control vector and the mode.
    Control,
}

impl Overlay {
    pub const ALL: [Overlay; 5] = [
        Overlay::Policy,
        Overlay::Region,
        Overlay::Statistics,
        Overlay::Field,
        Overlay::Control,
    ];

    /// The name in `data-overlay`.
    pub fn name(self) -> &'static str {
        match self {
            Overlay::Policy => "policy",
            Overlay::Region => "region",
            Overlay::Statistics => "statistics",
            Overlay::Field => "field",
            Overlay::Control => "control",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back() {
        for a in WatchAction::BUTTONS.into_iter().chain([WatchAction::TakeOver]) {
            assert_eq!(WatchAction::from_name(a.name()), Some(a));
        }
        for o in Overlay::ALL {
            assert_eq!(Overlay::from_name(o.name()), Some(o));
        }
        assert_eq!(WatchAction::from_name("speed-2"), None);
        assert_eq!(Speed::from_ticks(16), Some(Speed::X16));
        assert_eq!(Speed::from_ticks(8), None);
    }
}
