//! Where the trial API and the end screen live. The route patterns are axum's (`{id}`); the
//! functions give the URL of one trial.

/// `POST`: a new trial (the server assigns its parameter and seed).
pub const START: &str = "/api/trials/start";
/// `POST`: a finished trial's submission.
pub const SUBMIT: &str = "/api/trials";
/// `GET`: one trial of the asking participant, as a [`super::TrialView`].
pub const TRIAL_ROUTE: &str = "/api/trials/{id}";
/// `GET`: a trial's verification status alone, as a [`super::messages::StatusView`].
pub const STATUS_ROUTE: &str = "/api/trials/{id}/status";
/// `GET`: the end screen of a saved trial, an HTML fragment.
pub const END_SCREEN_ROUTE: &str = "/trials/{id}/end";

/// `GET`: the replay page of a trial, played back in the browser by the same core: public
/// for a verified trial (its id is unguessable), its sender's alone while pending or
/// rejected, gone with a withdrawal.
pub const REPLAY_ROUTE: &str = "/trials/{id}/replay";

/// The prefix every API path shares (the server nests the API's router under it).
pub const API_PREFIX: &str = "/api";

pub fn trial(id: &str) -> String {
    TRIAL_ROUTE.replace("{id}", id)
}

pub fn status(id: &str) -> String {
    STATUS_ROUTE.replace("{id}", id)
}

pub fn end_screen(id: &str) -> String {
    END_SCREEN_ROUTE.replace("{id}", id)
}

pub fn replay(id: &str) -> String {
    REPLAY_ROUTE.replace("{id}", id)
}

/// A route pattern below [`API_PREFIX`], for the API's nested router.
pub fn within_api(route: &'static str) -> &'static str {
    route
        .strip_prefix(API_PREFIX)
        .expect("every trial API route is below /api")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trials_urls() {
        assert_eq!(trial("abc"), "/api/trials/abc");
        assert_eq!(status("abc"), "/api/trials/abc/status");
        assert_eq!(end_screen("abc"), "/trials/abc/end");
        assert_eq!(replay("abc"), "/trials/abc/replay");
        assert_eq!(within_api(START), "/trials/start");
        assert_eq!(within_api(SUBMIT), "/trials");
        assert_eq!(within_api(TRIAL_ROUTE), "/trials/{id}");
    }
}
