//! `--retention-days`: recruiting services' ids and user agents older than it are deleted
//! (the consent page names the period, `crate::stored_data`). A recruitment counts from its
//! last arrival: its row goes, and the trials it was tied to keep no link to it; a trial's
//! user agent counts from the trial's storing and is set to NULL. The trials themselves
//! (the research data) stay.

use sqlx::AnyPool;

use crate::timestamp;

#[derive(Debug, Default, PartialEq, Eq)]
pub struct Deleted {
    pub recruitments: u64,
    pub user_agents: u64,
}

impl Deleted {
    pub fn any(&self) -> bool {
        self.recruitments > 0 || self.user_agents > 0
    }
}

/// Deletes what is older than `days` days.
pub async fn delete_older_than(pool: &AnyPool, days: u32) -> sqlx::Result<Deleted> {
    let cutoff = timestamp::format(time::OffsetDateTime::now_utc() - time::Duration::days(i64::from(days)));
    let mut tx = pool.begin().await?;
    sqlx::query(
        "UPDATE trial_assignments SET recruitment_id = NULL WHERE recruitment_id IN \
         (SELECT id FROM recruitments WHERE last_seen_at < $1)",
    )
    .bind(&cutoff)
    .execute(&mut *tx)
    .await?;
    let recruitments = sqlx::query("DELETE FROM recruitments WHERE last_seen_at < $1")
        .bind(&cutoff)
        .execute(&mut *tx)
        .await?
        .rows_affected();
    let user_agents =
        sqlx::query("UPDATE trials SET user_agent = NULL WHERE user_agent IS NOT NULL AND created_at < $1")
            .bind(&cutoff)
            .execute(&mut *tx)
            .await?
            .rows_affected();
    tx.commit().await?;
    Ok(Deleted {
        recruitments,
        user_agents,
    })
}
