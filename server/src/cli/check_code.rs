//! `swarmcontrol check-code --secret SECRET --participant ID CODE`: whether CODE is the
//! completion code the participant with the recruiting service's id ID was shown under the
//! study's `--completion-secret` (`crate::recruitment::code`). Exit 0 and a sentence when it
//! is; 1 and a sentence when it is not, so a script can check a batch of submissions.

use crate::recruitment::code::{is_participant_code, CODE_CHARS};

#[derive(clap::Args)]
pub struct CheckCodeArgs {
    /// The study's `--completion-secret` (or the environment variable
    /// SWARMCONTROL_COMPLETION_SECRET, which keeps it out of `ps`).
    #[arg(long, env = "SWARMCONTROL_COMPLETION_SECRET", hide_env_values = true)]
    pub secret: String,
    /// The recruiting service's participant id (PROLIFIC_PID, MTurk's workerId).
    #[arg(long)]
    pub participant: String,
    /// The code the participant gave.
    pub code: String,
}

/// Prints whether the code is the participant's; `Err` (exit 1) when it is not.
pub fn run(args: &CheckCodeArgs) -> Result<(), String> {
    if is_participant_code(&args.secret, &args.participant, &args.code) {
        println!(
            "{} is the completion code of participant {}.",
            args.code.trim(),
            args.participant
        );
        Ok(())
    } else {
        Err(format!(
            "{:?} is not the completion code of participant {} under this secret (a code is {CODE_CHARS} characters, A-Z and 2-7).",
            args.code.trim(),
            args.participant
        ))
    }
}
