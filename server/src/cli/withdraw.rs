//! `swarmcontrol withdraw --participant ID` or `--recruiter-participant ID`: a participant's
//! withdrawal asked of the researcher (`crate::withdrawal`), by our id (the `participant`
//! cookie's value, on their `/my-data` page) or by the recruiting service's (a Prolific or
//! MTurk participant who writes with their id: every participant of ours who arrived with
//! it). Prints what was deleted; exit 1 when nobody had the id.

use crate::db;
use crate::withdrawal::{self, recruitments};

/// Arguments of `swarmcontrol withdraw`: exactly one of the two ids.
#[derive(clap::Args, Debug, Clone)]
pub struct WithdrawArgs {
    /// Our participant id (a UUID: the cookie's value, shown on /my-data).
    #[arg(
        long,
        required_unless_present = "recruiter_participant",
        conflicts_with = "recruiter_participant"
    )]
    pub participant: Option<String>,

    /// A recruiting service's participant id (PROLIFIC_PID, MTurk's workerId): every
    /// participant who arrived with it is withdrawn.
    #[arg(long)]
    pub recruiter_participant: Option<String>,

    #[command(flatten)]
    pub store: crate::config::StoreArg,
}

pub async fn run(args: &WithdrawArgs) -> Result<(), Box<dyn std::error::Error>> {
    let store = db::connect(&args.store.database_url).await?;
    let ids = match (&args.participant, &args.recruiter_participant) {
        (Some(id), _) => vec![id.clone()],
        (None, Some(external)) => recruitments::participants_with(&store.pool, external).await?,
        (None, None) => unreachable!("clap requires one of the two"),
    };
    let mut withdrawn = 0;
    for id in &ids {
        let deleted = withdrawal::withdraw(&store, id).await?;
        withdrawn += deleted.participants;
        println!("withdrew participant {id}: deleted {deleted}");
    }
    store.pool.close().await;
    if withdrawn == 0 {
        return Err(match &args.recruiter_participant {
            Some(external) => format!("no participant arrived with recruiter id {external:?}; nothing was deleted"),
            None => format!("there is no participant {:?}; nothing was deleted", ids[0]),
        }
        .into());
    }
    Ok(())
}
