//! Every string the player reads, as pure functions so they are tested natively and the
//! canvas code only places them. The headline of a finished trial is the core's
//! (`swarm_core::trial_run::headline`), in the words of the server's end screen.

use swarm_core::game::InputModel;
use swarm_core::mouse::MouseController;

/// "137 robots", "1 robot".
pub fn robots_label(n: usize) -> String {
    if n == 1 {
        "1 robot".to_owned()
    } else {
        format!("{n} robots")
    }
}

/// How the player gives the game its input on this page, which the instructions name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Play {
    /// A keyboard game with a keyboard.
    Keys,
    /// A keyboard game on a touch screen, with the page's on-screen arrows under the field
    /// (shown by the CSS where the primary pointer is coarse: phones, tablets).
    OnScreenArrows,
    /// A mouse game (a finger does as the mouse).
    Pointer(MouseController),
}

impl Play {
    /// The way to play `input` on a page that shows the on-screen arrows or not.
    pub fn of(input: InputModel, on_screen_arrows: bool) -> Self {
        match input {
            InputModel::Keyboard { .. } if on_screen_arrows => Self::OnScreenArrows,
            InputModel::Keyboard { .. } => Self::Keys,
            InputModel::Mouse { controller } => Self::Pointer(controller),
        }
    }
}

/// The big instructions drawn over the scene before the first input, one entry per line.
pub fn overview_lines(n: usize, play: Play) -> [String; 3] {
    let all = if n == 1 {
        "the robot".to_owned()
    } else {
        format!("all {n} robots")
    };
    let move_them = if n == 1 {
        "to move the robot.".to_owned()
    } else {
        format!("to move {all} at once.")
    };
    match play {
        Play::Keys => [
            "Use the arrow keys (or WASD)".to_owned(),
            move_them,
            "Press an arrow key to start".to_owned(),
        ],
        Play::OnScreenArrows => [
            "Hold the arrows below the field".to_owned(),
            move_them,
            "Touch an arrow to start".to_owned(),
        ],
        Play::Pointer(controller) => [
            "Hold the mouse button (or touch)".to_owned(),
            format!("to {} {all}.", controller_verb(controller)),
            "Press on the field to start".to_owned(),
        ],
    }
}

/// What holding the pointer does to the robots, for the overview.
fn controller_verb(controller: MouseController) -> &'static str {
    match controller {
        MouseController::Attractive => "pull",
        MouseController::Repulsive => "push away",
        MouseController::Global => "steer",
    }
}

/// The overview in one sentence, for #game-status; a mouse game's first names the
/// controller the player was assigned.
pub fn overview_status(n: usize, play: Play) -> String {
    let [a, b, c] = overview_lines(n, play);
    match play {
        Play::Pointer(controller) => format!("{}. {a} {b} {c}.", controller_label(controller)),
        _ => format!("{a} {b} {c}."),
    }
}

/// The controller a mouse game runs, as its corner plate names it: "Attractive controller".
pub fn controller_label(controller: MouseController) -> &'static str {
    match controller {
        MouseController::Attractive => "Attractive controller",
        MouseController::Repulsive => "Repulsive controller",
        MouseController::Global => "Global controller",
    }
}

/// The sandbox's reminder that nothing is recorded.
pub const SANDBOX_NOTE: &str = "Sandbox: this game is not recorded.";

/// Simulated seconds with one decimal: "12.3" (the core's one formatter, as the server's
/// end screen shows it).
pub fn seconds(ticks: u32) -> String {
    swarm_core::time::format_seconds(ticks)
}

/// The timer in the canvas corner: "Time: 12.3 s".
pub fn timer(ticks: u32) -> String {
    format!("Time: {} s", seconds(ticks))
}

/// `#game-status` while a game runs (a live region: it changes with the phase only).
pub const RUNNING_STATUS: &str = "The game is running; the time is shown on the field.";

/// How to leave a pause.
fn resume_line(play: Play) -> &'static str {
    match play {
        Play::Keys => "Press an arrow key to continue.",
        Play::OnScreenArrows => "Touch an arrow to continue.",
        Play::Pointer(_) => "Press on the field to continue.",
    }
}

/// The pause overlay: "Are you still there?" and the countdown.
pub fn pause_lines(seconds_left: u32, play: Play) -> [String; 3] {
    [
        "Are you still there?".to_owned(),
        resume_line(play).to_owned(),
        format!("The trial ends in {seconds_left} s."),
    ]
}

/// The pause after the page was hidden: it has no countdown.
pub fn hidden_pause_lines(play: Play) -> [String; 2] {
    [
        "Paused while the page was hidden.".to_owned(),
        resume_line(play).to_owned(),
    ]
}

pub const SAVING: &str = "Saving…";
pub const SAVED: &str = "Saved.";
pub const PLAY_AGAIN: &str = "Press Enter or click the game to play again.";

/// `message` ending in a full stop (unless it ends a sentence already).
fn sentence(message: &str) -> String {
    let message = message.trim_end();
    let stop = if message.ends_with(['.', '!', '?']) { "" } else { "." };
    format!("{message}{stop}")
}

/// The save failure as shown to the player; `message` is the server's own error text.
pub fn save_failed(message: &str) -> String {
    format!("Could not save: {}", sentence(message))
}

/// A trial the server has not acknowledged yet (`reason`: why the last attempt did not
/// get through), kept for later: on this device, or (`on_device` false, the browser stores
/// nothing) only while the page is open.
pub fn save_queued(reason: &str, on_device: bool) -> String {
    let kept = if on_device {
        "It is kept on this device and will be sent when the server is reachable."
    } else {
        "This browser cannot keep it, so leave this page open: it will be sent when the server is reachable."
    };
    format!("Not saved yet: {} {kept}", sentence(reason))
}

/// Greedy word wrap of `text` into lines no wider than `max` as measured by `width`
/// (the canvas's `measureText`). A single word wider than `max` gets a line of its own.
pub fn wrap(text: &str, max: f64, mut width: impl FnMut(&str) -> f64) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if line.is_empty() {
            line.push_str(word);
            continue;
        }
        let candidate = format!("{line} {word}");
        if width(&candidate) <= max {
            line = candidate;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_owned()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    const KEYS: Play = Play::Keys;

    #[test]
    fn overview_names_the_swarm_size_and_the_keys() {
        let lines = overview_lines(137, KEYS);
        assert_eq!(lines[0], "Use the arrow keys (or WASD)");
        assert_eq!(lines[1], "to move all 137 robots at once.");
        assert_eq!(lines[2], "Press an arrow key to start");
        assert_eq!(
            overview_status(137, KEYS),
            "Use the arrow keys (or WASD) to move all 137 robots at once. Press an arrow key to start."
        );
    }

    #[test]
    fn mouse_games_say_what_the_pointer_does() {
        let repulsive = Play::of(
            InputModel::Mouse {
                controller: MouseController::Repulsive,
            },
            true,
        );
        let lines = overview_lines(16, repulsive);
        assert_eq!(lines[0], "Hold the mouse button (or touch)");
        assert_eq!(lines[1], "to push away all 16 robots.");
        assert_eq!(
            overview_status(16, repulsive),
            "Repulsive controller. Hold the mouse button (or touch) to push away all 16 robots. Press on the field to start."
        );
        assert_eq!(pause_lines(9, repulsive)[1], "Press on the field to continue.");
        assert_eq!(pause_lines(9, KEYS)[1], "Press an arrow key to continue.");
        assert_eq!(hidden_pause_lines(repulsive)[1], "Press on the field to continue.");
        assert_eq!(hidden_pause_lines(KEYS)[0], "Paused while the page was hidden.");
    }

    #[test]
    fn on_a_touch_screen_a_keyboard_game_names_the_on_screen_arrows() {
        let keyboard = InputModel::Keyboard { ramp_ticks: 12 };
        assert_eq!(Play::of(keyboard, false), Play::Keys);
        let touch = Play::of(keyboard, true);
        assert_eq!(touch, Play::OnScreenArrows);
        assert_eq!(
            overview_status(137, touch),
            "Hold the arrows below the field to move all 137 robots at once. Touch an arrow to start."
        );
        assert!(overview_lines(1, touch).iter().all(|l| !l.contains("key")));
        assert_eq!(pause_lines(9, touch)[1], "Touch an arrow to continue.");
        assert_eq!(hidden_pause_lines(touch)[1], "Touch an arrow to continue.");
    }

    #[test]
    fn one_robot_is_singular() {
        assert_eq!(robots_label(1), "1 robot");
        assert_eq!(robots_label(500), "500 robots");
        assert_eq!(overview_lines(1, KEYS)[1], "to move the robot.");
    }

    #[test]
    fn timer_shows_simulated_tenths() {
        assert_eq!(timer(0), "Time: 0.0 s");
        assert_eq!(timer(738), "Time: 12.3 s");
        assert_eq!(timer(59), "Time: 1.0 s");
    }

    #[test]
    fn save_failure_is_a_sentence() {
        assert_eq!(
            save_failed("trial already submitted"),
            "Could not save: trial already submitted."
        );
        assert_eq!(save_failed("Bad record."), "Could not save: Bad record.");
    }

    #[test]
    fn a_queued_trial_says_where_it_is_kept() {
        assert_eq!(
            save_queued("could not reach the server (Failed to fetch)", true),
            "Not saved yet: could not reach the server (Failed to fetch). It is kept on this device and will be sent when the server is reachable."
        );
        assert!(save_queued("the server answered HTTP 503", false).contains("leave this page open"));
    }

    #[test]
    fn wrap_breaks_between_words() {
        let w = |s: &str| s.chars().count() as f64;
        assert_eq!(wrap("aa bb cc dd", 5.0, w), ["aa bb", "cc dd"]);
        assert_eq!(wrap("averylongword x", 5.0, w), ["averylongword", "x"]);
        assert!(wrap("   ", 5.0, w).is_empty());
    }
}
