//! The outbox: every finished trial waits here, in the browser's `localStorage`, until the
//! server has acknowledged it, and is sent again with backoff, across page loads, until then.
//!
//! * A trial is stored **before** its first attempt, so closing the tab while the request
//!   is in flight loses nothing: the next page of the site sends it.
//! * Each queued trial has a key of its own, `swarmcontrol.outbox.v1.<trial id>`, holding
//!   an [`Entry`]: the exact body of `POST /api/trials` (sent byte for byte on every
//!   attempt: the server recognises a retry by the same record under the same trial id and
//!   answers it with the stored receipt, so a retry never makes a duplicate), the failed
//!   attempts so far and the time of the next one. A key per trial rather than one list:
//!   browsers do not lock `localStorage` across tabs, and two tabs rewriting one shared list
//!   could each drop the trial the other had just added; with a key each, a tab only ever
//!   writes its own trials' keys.
//! * The answers ([`classify`]): an acknowledgement (201 new, 200 already stored) takes the
//!   trial off the queue; no answer, 408, 429 and 5xx keep it for a later attempt
//!   ([`backoff_ms`], `Retry-After` honoured); the API's other refusals (404, 409, 413, 422)
//!   take it off and say why in the console, since sending the same body again can never
//!   succeed.
//! * A trial whose page goes away while it runs is stored as left and sent with a
//!   `keepalive` request that outlives the page ([`submit_on_leaving`]); its entry stays
//!   until the next page load sends it again and the server acknowledges it.
//! * Corrupt entries are dropped with a console warning; a browser that stores nothing
//!   (storage disabled, quota full) keeps the trials in the page's memory and says so.
//! * Every page that runs the client sends the whole queue once at load ([`page_loaded`]),
//!   then each trial when its backoff has run out, from a `setTimeout` (not the animation
//!   frames: those stop in a background tab and do not run on the landing page). One flush
//!   at a time per page.
//!
//! [`queue`] is the pure part (entries, backoff, what an answer means, which trial is due),
//! tested natively; [`browser`] is the storage, fetch and timer plumbing around it.

pub mod browser;
pub mod queue;

pub use browser::{page_loaded, submit, submit_on_leaving};
pub use queue::Delivery;
