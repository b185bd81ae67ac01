//! The recruiting service's ids in a study link (`?PROLIFIC_PID=…&STUDY_ID=…&SESSION_ID=…`
//! from Prolific, `?workerId=…&hitId=…&assignmentId=…` from Mechanical Turk), read and
//! checked. Only a bounded, plain character set is accepted, so nothing a link carries can
//! be markup, a formula or a path; a link whose ids do not pass is refused with a page that
//! says so, rather than played unattributed (the participant could not be paid).

use axum::extract::{FromRequestParts, Query};
use axum::http::request::Parts;

use crate::error::PageError;

/// Longest id accepted. Prolific's are 24 characters, MTurk's at most 30 or so.
pub const MAX_ID_CHARS: usize = 64;

/// A recruiting service whose study links this site reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Service {
    Prolific,
    Mturk,
}

impl Service {
    pub const ALL: [Service; 2] = [Service::Prolific, Service::Mturk];

    /// As stored (`recruitments.service`) and downloaded.
    pub fn name(self) -> &'static str {
        match self {
            Service::Prolific => "prolific",
            Service::Mturk => "mturk",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// As shown to participants.
    pub fn title(self) -> &'static str {
        match self {
            Service::Prolific => "Prolific",
            Service::Mturk => "Mechanical Turk",
        }
    }

    /// The query parameters the service puts into a study link: the participant's id, the
    /// study's, and the submission's (Prolific's session, MTurk's assignment), spelled
    /// exactly as the services spell them.
    pub(super) fn parameters(self) -> [&'static str; 3] {
        match self {
            Service::Prolific => ["PROLIFIC_PID", "STUDY_ID", "SESSION_ID"],
            Service::Mturk => ["workerId", "hitId", "assignmentId"],
        }
    }
}

/// What MTurk passes as the assignment while a worker only previews a HIT.
const MTURK_PREVIEW: &str = "ASSIGNMENT_ID_NOT_AVAILABLE";

/// A participant sent by a recruiting service, with the ids that make their trials
/// attributable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Referral {
    pub service: Service,
    /// PROLIFIC_PID or workerId.
    pub participant: String,
    /// STUDY_ID or hitId.
    pub study: Option<String>,
    /// SESSION_ID or assignmentId.
    pub session: Option<String>,
}

fn valid_id(value: &str) -> bool {
    !value.is_empty()
        && value.len() <= MAX_ID_CHARS
        && value
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

/// The message of a refused link. It names the parameter, never repeats its value, and
/// tells the participant what to do.
fn refused(why: String, service: Service) -> String {
    format!(
        "{why} Please open the study again from {}; if this keeps happening, contact the researchers. Nothing was stored.",
        service.title()
    )
}

/// The one value of parameter `name` in `pairs`, if present.
fn single<'p>(pairs: &'p [(String, String)], name: &str, service: Service) -> Result<Option<&'p str>, String> {
    let mut values = pairs.iter().filter(|(n, _)| n == name).map(|(_, v)| v.as_str());
    let first = values.next();
    if values.next().is_some() {
        return Err(refused(format!("This link gives {name} more than once."), service));
    }
    Ok(first)
}

impl Referral {
    /// The referral in a query string's pairs: `None` when no service's participant id is
    /// in it (a study or session id alone names nobody and is ignored), an error saying what
    /// is wrong when an id is present but not acceptable.
    pub fn from_pairs(pairs: &[(String, String)]) -> Result<Option<Self>, String> {
        let mut found = None;
        for service in Service::ALL {
            let [id_name, study_name, session_name] = service.parameters();
            let Some(participant) = single(pairs, id_name, service)? else {
                continue;
            };
            if let Some(other) = found.as_ref().map(|r: &Referral| r.service) {
                return Err(refused(
                    format!(
                        "This link carries participant ids of both {} and {}.",
                        other.title(),
                        service.title()
                    ),
                    service,
                ));
            }
            let checked = |name: &str, value: &str| {
                if valid_id(value) {
                    Ok(value.to_owned())
                } else {
                    Err(refused(
                        format!(
                            "This link's {name} is not an id this site accepts: it must be 1 to {MAX_ID_CHARS} letters, digits, '-' or '_'."
                        ),
                        service,
                    ))
                }
            };
            let participant = checked(id_name, participant)?;
            let study = single(pairs, study_name, service)?
                .map(|v| checked(study_name, v))
                .transpose()?;
            let session = single(pairs, session_name, service)?
                .filter(|v| !(service == Service::Mturk && *v == MTURK_PREVIEW))
                .map(|v| checked(session_name, v))
                .transpose()?;
            found = Some(Referral {
                service,
                participant,
                study,
                session,
            });
        }
        Ok(found)
    }
}

/// Extractor: the referral of a page request's query string (refused with a 400 page).
pub struct Arrival(pub Option<Referral>);

impl<S: Send + Sync> FromRequestParts<S> for Arrival {
    type Rejection = PageError;

    async fn from_request_parts(parts: &mut Parts, _state: &S) -> Result<Self, Self::Rejection> {
        let Query(pairs) = Query::<Vec<(String, String)>>::try_from_uri(&parts.uri)
            .map_err(|e| PageError::BadRequest(format!("the query string cannot be read: {e}")))?;
        Referral::from_pairs(&pairs).map(Arrival).map_err(PageError::BadRequest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(q: &[(&str, &str)]) -> Vec<(String, String)> {
        q.iter().map(|(n, v)| ((*n).to_owned(), (*v).to_owned())).collect()
    }

    #[test]
    fn reads_prolific_and_mturk_links() {
        let prolific = Referral::from_pairs(&pairs(&[
            ("PROLIFIC_PID", "5f1e2d3c4b5a69788796a5b4"),
            ("STUDY_ID", "60aabbccddeeff0011223344"),
            ("SESSION_ID", "s-1_2"),
            ("clock", "manual"),
        ]))
        .unwrap()
        .unwrap();
        assert_eq!(prolific.service, Service::Prolific);
        assert_eq!(prolific.participant, "5f1e2d3c4b5a69788796a5b4");
        assert_eq!(prolific.study.as_deref(), Some("60aabbccddeeff0011223344"));
        assert_eq!(prolific.session.as_deref(), Some("s-1_2"));

        let mturk = Referral::from_pairs(&pairs(&[
            ("workerId", "A1B2C3D4E5F6G7"),
            ("assignmentId", "3ZY8KE4ISJ2I6Q6Q6J0MPKQ0X0QQVE"),
        ]))
        .unwrap()
        .unwrap();
        assert_eq!(mturk.service, Service::Mturk);
        assert_eq!(mturk.study, None);
        assert_eq!(mturk.session.as_deref(), Some("3ZY8KE4ISJ2I6Q6Q6J0MPKQ0X0QQVE"));
    }

    #[test]
    fn no_participant_id_is_no_referral() {
        assert_eq!(Referral::from_pairs(&[]).unwrap(), None);
        assert_eq!(
            Referral::from_pairs(&pairs(&[("STUDY_ID", "<b>"), ("hitId", "x")])).unwrap(),
            None
        );
        // Case matters: the services spell their parameters exactly so.
        assert_eq!(Referral::from_pairs(&pairs(&[("prolific_pid", "abc")])).unwrap(), None);
    }

    #[test]
    fn an_mturk_preview_has_no_assignment() {
        let r = Referral::from_pairs(&pairs(&[("workerId", "W1"), ("assignmentId", MTURK_PREVIEW)]))
            .unwrap()
            .unwrap();
        assert_eq!(r.session, None);
    }

    #[test]
    fn bad_ids_are_refused_without_repeating_them() {
        let long = "a".repeat(MAX_ID_CHARS + 1);
        for q in [
            vec![("PROLIFIC_PID", "")],
            vec![("PROLIFIC_PID", long.as_str())],
            vec![("PROLIFIC_PID", "{{%PROLIFIC_PID%}}")],
            vec![("PROLIFIC_PID", "<script>")],
            vec![("PROLIFIC_PID", "a b")],
            vec![("PROLIFIC_PID", "é")],
            vec![("PROLIFIC_PID", "ok"), ("STUDY_ID", "x'y")],
            vec![("workerId", "ok"), ("assignmentId", "a/b")],
            vec![("PROLIFIC_PID", "a"), ("PROLIFIC_PID", "b")],
            vec![("PROLIFIC_PID", "a"), ("workerId", "b")],
        ] {
            let err = Referral::from_pairs(&pairs(&q)).unwrap_err();
            assert!(err.contains("Nothing was stored"), "{q:?}: {err}");
            assert!(!err.contains("<script>") && !err.contains("{{%"), "{err}");
        }
        let at_limit = "a".repeat(MAX_ID_CHARS);
        assert!(Referral::from_pairs(&pairs(&[("PROLIFIC_PID", at_limit.as_str())]))
            .unwrap()
            .is_some());
    }
}
