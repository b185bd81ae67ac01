//! Every trial people started on this site, and how each one ended: the counts behind a
//! results page's attrition table (`crate::analysis::attrition` groups and tests them).
//! Each start has exactly one [`Fate`]: its record won; was abandoned at the time limit,
//! idle, or by leaving the page (or, verified before end reasons were stored, for a reason
//! not recorded); was rejected by the replay; awaits verification; or there is no record,
//! [`Fate::NeverReported`] once [`NEVER_REPORTED_AFTER_MINUTES`] have passed since the
//! start and [`Fate::Running`] before. Imported rows (no starts) and the automatic
//! controller's trials (registered after they end) have no part in it.
//!
//! Two reads, so a view over a million trials reads no million rows. Over every day and
//! everyone, the verified records come from the in-memory tables (`crate::analysis::cache`
//! holds them anyway) and [`unfinished`] reads the rest, which are few, from two partial
//! indexes. A date range (days of the start) or "only mine" is answered by [`of_starts`],
//! one query over those starts joined with their records.

use sqlx::{AnyPool, AssertSqlSafe, Row};
use swarm_core::game::ParameterValue;
use time::OffsetDateTime;

use super::analysable::push_days_of;
use super::columns::JsonText;
use super::filters::ResultsFilter;
use super::kinds::{EndReason, Outcome, Status, HUMAN_SOURCE, PEOPLES_START, UNREPORTED_START, UNVERIFIED};
use super::sql::{bind_all, Bind};

/// A start without a record is "never reported" this long after it, "still running" before.
/// A person's trial lasts at most 15 minutes of play (every game's length limit) plus its
/// idle pause (10 s without input, then 30 s to come back); the hour leaves room for the
/// overview before the first input, pauses resumed, and the outbox's retries. A record that
/// arrives later still counts: its start then moves to how the trial ended.
pub const NEVER_REPORTED_AFTER_MINUTES: i64 = 60;

/// How a start ended, as far as the server knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fate {
    Won,
    TimeLimit,
    Idle,
    Left,
    /// Abandoned, verified before records stated an end reason (and the replay filled one in).
    ReasonNotRecorded,
    Rejected,
    Pending,
    NeverReported,
    Running,
    /// Its participant withdrew: the trial is deleted, only its level and day are counted
    /// (`super::withdrawn`).
    Withdrawn,
}

impl Fate {
    /// The fate of a start whose record is stored with `status`, `outcome` and `end_reason`;
    /// `None` for imported rows, which have no start.
    pub fn of_record(status: Status, outcome: Outcome, end_reason: Option<EndReason>) -> Option<Self> {
        Some(match (status, outcome, end_reason) {
            (Status::Imported, _, _) => return None,
            (Status::Pending, _, _) => Fate::Pending,
            (Status::Rejected, _, _) => Fate::Rejected,
            (Status::Verified, Outcome::Won, _) => Fate::Won,
            (Status::Verified, Outcome::Abandoned, Some(EndReason::TimeLimit)) => Fate::TimeLimit,
            (Status::Verified, Outcome::Abandoned, Some(EndReason::Idle)) => Fate::Idle,
            (Status::Verified, Outcome::Abandoned, Some(EndReason::Left)) => Fate::Left,
            (Status::Verified, Outcome::Abandoned, None) => Fate::ReasonNotRecorded,
        })
    }

    /// The fate of a start without a record: whether it is older than the threshold.
    fn unreported(stale: bool) -> Self {
        if stale {
            Fate::NeverReported
        } else {
            Fate::Running
        }
    }
}

/// Starts at one parameter value that met one fate: how many (starts whose parameter does
/// not parse are left out, as everywhere in the results).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FateCount {
    pub parameter: ParameterValue,
    pub fate: Fate,
    pub n: u64,
}

/// Starts before this instant without a record are never reported.
fn stale_before(now: OffsetDateTime) -> String {
    crate::timestamp::format(now - time::Duration::minutes(NEVER_REPORTED_AFTER_MINUTES))
}

fn count(n: i64) -> u64 {
    u64::try_from(n).unwrap_or(0)
}

/// People's starts of `game` (every day, everyone) that are not verified records: records
/// awaiting verification or rejected by it (partial index `trials_unverified`, whose
/// condition the query repeats word for word), and starts without a record (partial index
/// `trial_assignments_unreported`, likewise), per parameter the stale ones and all of them.
/// The verified ones are the in-memory tables'. Both parts group in their index's order, so
/// SQLite needs no sort: grouped by parameter first, the first part would rather scan
/// `trials_results` (every trial of the game) for its order.
pub async fn unfinished(pool: &AnyPool, game: &str, now: OffsetDateTime) -> sqlx::Result<Vec<FateCount>> {
    let sql = format!(
        "SELECT parameter, status, 0 AS stale, COUNT(*) AS n FROM trials \
         WHERE game = $1 AND {UNVERIFIED} AND {HUMAN_SOURCE} GROUP BY status, parameter \
         UNION ALL \
         SELECT parameter, NULL AS status, SUM(CASE WHEN created_at < $2 THEN 1 ELSE 0 END) AS stale, COUNT(*) AS n \
         FROM trial_assignments WHERE game = $1 AND {UNREPORTED_START} GROUP BY parameter"
    );
    let rows = sqlx::query(AssertSqlSafe(sql))
        .bind(game)
        .bind(stale_before(now))
        .fetch_all(pool)
        .await?;
    let mut out = Vec::with_capacity(rows.len() + 8);
    for row in rows {
        let Ok(parameter) = JsonText::<ParameterValue>::parse(&row.try_get::<String, _>("parameter")?) else {
            continue;
        };
        let n = count(row.try_get("n")?);
        let mut push = |fate, n| {
            if n > 0 {
                out.push(FateCount {
                    parameter: parameter.clone(),
                    fate,
                    n,
                });
            }
        };
        match row.try_get::<Option<String>, _>("status")? {
            None => {
                let stale = count(row.try_get("stale")?);
                push(Fate::unreported(true), stale);
                push(Fate::unreported(false), n.saturating_sub(stale));
            }
            Some(s) if s == Status::Pending.as_str() => push(Fate::Pending, n),
            Some(_) => push(Fate::Rejected, n),
        }
    }
    Ok(out)
}

/// People's starts of `game` that `filter` selects (its days, on the start; "only mine"),
/// each with its record if there is one, counted by fate. For a filter the in-memory tables
/// cannot answer: a date range goes through `trial_assignments_started`, "only mine"
/// through the participant's own starts.
pub async fn of_starts(
    pool: &AnyPool,
    game: &str,
    filter: &ResultsFilter,
    participant: &str,
    now: OffsetDateTime,
) -> sqlx::Result<Vec<FateCount>> {
    // `a.` throughout: both tables have a controller and a created_at.
    let mut sql = format!(
        "SELECT a.parameter, t.status, t.outcome, t.end_reason, \
         CASE WHEN t.id IS NULL AND a.created_at < ? THEN 1 ELSE 0 END AS stale, COUNT(*) AS n \
         FROM trial_assignments a LEFT JOIN trials t ON t.id = a.trial_id \
         WHERE a.game = ? AND a.{PEOPLES_START}"
    );
    let mut binds = vec![Bind::Text(stale_before(now)), Bind::Text(game.to_owned())];
    push_days_of("a.created_at", &mut sql, &mut binds, filter);
    if filter.mine {
        sql.push_str(" AND a.participant_id = ?");
        binds.push(Bind::Text(participant.to_owned()));
    }
    sql.push_str(" GROUP BY a.parameter, t.status, t.outcome, t.end_reason, stale");
    let rows = bind_all!(sqlx::query(AssertSqlSafe(crate::db::numbered(&sql))), binds)
        .fetch_all(pool)
        .await?;
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let status: Option<String> = row.try_get("status")?;
        let fate = match status {
            None => Fate::unreported(row.try_get::<i64, _>("stale")? == 1),
            Some(status) => {
                let outcome: String = row.try_get("outcome")?;
                let end_reason: Option<String> = row.try_get("end_reason")?;
                let (Some(status), Some(outcome)) = (Status::from_name(&status), Outcome::from_name(&outcome)) else {
                    continue;
                };
                let Some(fate) = Fate::of_record(status, outcome, end_reason.as_deref().and_then(EndReason::from_name))
                else {
                    continue;
                };
                fate
            }
        };
        let Ok(parameter) = JsonText::parse(&row.try_get::<String, _>("parameter")?) else {
            continue;
        };
        out.push(FateCount {
            parameter,
            fate,
            n: count(row.try_get("n")?),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stored_record_has_one_fate() {
        use EndReason::*;
        let verified = |o, r| Fate::of_record(Status::Verified, o, r);
        assert_eq!(verified(Outcome::Won, None), Some(Fate::Won));
        assert_eq!(verified(Outcome::Abandoned, Some(TimeLimit)), Some(Fate::TimeLimit));
        assert_eq!(verified(Outcome::Abandoned, Some(Idle)), Some(Fate::Idle));
        assert_eq!(verified(Outcome::Abandoned, Some(Left)), Some(Fate::Left));
        assert_eq!(verified(Outcome::Abandoned, None), Some(Fate::ReasonNotRecorded));
        assert_eq!(
            Fate::of_record(Status::Pending, Outcome::Won, None),
            Some(Fate::Pending)
        );
        assert_eq!(
            Fate::of_record(Status::Rejected, Outcome::Abandoned, Some(Left)),
            Some(Fate::Rejected)
        );
        assert_eq!(Fate::of_record(Status::Imported, Outcome::Won, None), None);
    }

    #[test]
    fn an_hour_after_its_start_a_start_without_a_record_is_never_reported() {
        let now = time::macros::datetime!(2026-12-19 12:30:00 UTC);
        assert_eq!(stale_before(now), "2026-12-19T11:30:00.000Z");
        assert_eq!(Fate::unreported(true), Fate::NeverReported);
        assert_eq!(Fate::unreported(false), Fate::Running);
    }
}
