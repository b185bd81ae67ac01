//! Everything the site stores about one participant, read for them: `/my-data` shows it
//! in words and `/my-data.json` is the copy they may take (their right of access and to
//! portability). The trials are the research download's rows
//! (`crate::analysis::download::Trial`), input logs and recruiter ids included.

use serde_json::{json, Value};
use sqlx::AnyPool;

use super::recruitments::{self, Recruitment};
use crate::analysis::download::{self, Trial};
use crate::trials::own;

pub struct StoredData {
    /// Our pseudonymous id, the `participant` cookie's value.
    pub id: String,
    pub created_at: String,
    pub consented_at: Option<String>,
    pub recruitments: Vec<Recruitment>,
    pub user_agents: Vec<String>,
    pub trials: Vec<Trial>,
}

/// What is stored about participant `id`.
pub async fn read(pool: &AnyPool, id: &str) -> sqlx::Result<StoredData> {
    let row: Option<(String, Option<String>)> =
        sqlx::query_as("SELECT created_at, consented_at FROM participants WHERE id = $1")
            .bind(id)
            .fetch_optional(pool)
            .await?;
    let (created_at, consented_at) = row.unwrap_or_default();
    Ok(StoredData {
        id: id.to_owned(),
        created_at,
        consented_at,
        recruitments: recruitments::of_participant(pool, id).await?,
        user_agents: own::user_agents(pool, id).await?,
        trials: download::participant_trials(pool, id).await?,
    })
}

impl StoredData {
    /// The download: the participant, their recruiter ids and browsers, and every trial
    /// with the research download's fields and its input log.
    pub fn json(&self) -> Value {
        json!({
            "participant": {
                "id": self.id,
                "created_at": self.created_at,
                "consented_at": self.consented_at,
            },
            "recruitments": self.recruitments,
            "user_agents": self.user_agents,
            "trials": self.trials.iter().map(|t| t.json(true)).collect::<Vec<_>>(),
        })
    }
}
