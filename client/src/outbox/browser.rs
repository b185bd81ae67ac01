//! The outbox's browser plumbing: `localStorage` (or the page's memory when the browser
//! stores nothing), the fetch of each attempt and the `setTimeout` that wakes the next one.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

use swarm_core::trial_protocol::Submission;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::queue::*;
use crate::api;

type Watcher = Rc<dyn Fn(&Delivery)>;

#[derive(Default)]
struct Page {
    pacer: Pacer,
    flushing: bool,
    loaded: bool,
    /// Whoever on this page waits for a trial's answers.
    watchers: HashMap<String, Watcher>,
    /// Entries the browser would not store (storage disabled or full): this page only.
    memory: HashMap<String, Entry>,
    warned_memory: bool,
    timer: Option<i32>,
    wake: Option<Closure<dyn FnMut()>>,
}

thread_local! {
    static PAGE: RefCell<Page> = RefCell::new(Page::default());
}

fn now_ms() -> f64 {
    js_sys::Date::now()
}

fn local_storage() -> Result<web_sys::Storage, String> {
    let window = web_sys::window().ok_or("there is no browser window")?;
    match window.local_storage() {
        Ok(Some(storage)) => Ok(storage),
        Ok(None) => Err("this browser has no localStorage".to_owned()),
        Err(e) => Err(api::js_error_text(&e)),
    }
}

fn warn_memory_only(why: &str) {
    let first = PAGE.with(|p| !std::mem::replace(&mut p.borrow_mut().warned_memory, true));
    if first {
        web_sys::console::warn_1(
            &format!(
                "SwarmControl: this browser does not store data for this site ({why}); a trial the server has not acknowledged is kept only while this page is open"
            )
            .into(),
        );
    }
}

/// The queue as stored now (and whatever this page could only keep in memory).
fn load() -> Vec<Entry> {
    let mut entries = Vec::new();
    if let Ok(storage) = local_storage() {
        let count = storage.length().unwrap_or(0);
        let keys: Vec<String> = (0..count)
            .filter_map(|i| storage.key(i).ok().flatten())
            .filter(|k| k.starts_with(KEY_PREFIX))
            .collect();
        for key in keys {
            let Ok(Some(text)) = storage.get_item(&key) else {
                continue;
            };
            match Entry::decode(&key, &text) {
                Ok(entry) => entries.push(entry),
                Err(why) => {
                    web_sys::console::warn_1(&format!("SwarmControl: dropping the unreadable {key}: {why}").into());
                    let _ = storage.remove_item(&key);
                }
            }
        }
    }
    PAGE.with(|p| {
        for kept in p.borrow().memory.values() {
            entries.retain(|e| e.trial_id != kept.trial_id);
            entries.push(kept.clone());
        }
    });
    entries
}

/// Stores `entry`; returns whether it is in `localStorage` (else in this page's memory).
fn store(entry: &Entry) -> bool {
    let written = local_storage().and_then(|s| {
        s.set_item(&entry.key(), &entry.encode())
            .map_err(|e| api::js_error_text(&e))
    });
    PAGE.with(|p| {
        let mut page = p.borrow_mut();
        match &written {
            Ok(()) => page.memory.remove(&entry.trial_id),
            Err(_) => page.memory.insert(entry.trial_id.clone(), entry.clone()),
        }
    });
    if let Err(why) = &written {
        warn_memory_only(why);
    }
    written.is_ok()
}

fn forget(trial_id: &str) {
    if let Ok(storage) = local_storage() {
        let _ = storage.remove_item(&key_for(trial_id));
    }
    PAGE.with(|p| p.borrow_mut().memory.remove(trial_id));
}

/// Queues a finished trial's submission and sends it at once; `watcher` hears the answer of
/// every attempt until one is final (stored or refused). The entry is stored before the
/// request leaves.
pub fn submit(submission: &Submission, watcher: impl Fn(&Delivery) + 'static) {
    let trial_id = submission.trial_id.as_str();
    if !load().iter().any(|e| e.trial_id == trial_id) {
        store(&Entry::new(trial_id, api::submit_body(submission), now_ms()));
    }
    PAGE.with(|p| {
        let mut page = p.borrow_mut();
        page.watchers.insert(trial_id.to_owned(), Rc::new(watcher));
        page.pacer.submitted(trial_id);
    });
    flush();
}

/// Queues the trial of a page that is going away and sends it with a request that outlives
/// the page ([`api::post_submission_keepalive`]). Nobody on this page hears the answer: the
/// entry stays stored, and the next page load sends it again (the same body is answered
/// 200 with its receipt if this one arrived), so it is delivered even when the browser
/// dropped the request or the body was too large for it.
pub fn submit_on_leaving(submission: &Submission) {
    let body = api::submit_body(submission);
    store(&Entry::new(&submission.trial_id, body.clone(), now_ms()));
    api::post_submission_keepalive(&body);
}

/// Sends the trials kept from earlier visits; once per page, from each entry point.
pub fn page_loaded() {
    let first = PAGE.with(|p| {
        let mut page = p.borrow_mut();
        let first = !std::mem::replace(&mut page.loaded, true);
        if first {
            page.pacer.page_loaded();
        }
        first
    });
    if first {
        flush();
    }
}

/// Starts a round unless one is running (a running round sees what was queued meanwhile).
fn flush() {
    let start = PAGE.with(|p| !std::mem::replace(&mut p.borrow_mut().flushing, true));
    if start {
        wasm_bindgen_futures::spawn_local(run_round());
    }
}

async fn run_round() {
    loop {
        let entries = load();
        let Some(entry) = PAGE.with(|p| p.borrow_mut().pacer.pick(&entries, now_ms())) else {
            break;
        };
        let reply = api::post_submission(&entry.body).await;
        let verdict = classify(&entry.trial_id, &reply);
        let on_device = match &verdict {
            Verdict::Acknowledged(_) => {
                forget(&entry.trial_id);
                true
            }
            Verdict::Refused(reason) => {
                forget(&entry.trial_id);
                web_sys::console::error_1(
                    &format!(
                        "SwarmControl: the server refused trial {}, dropped from the queue (sending it again cannot succeed): {reason}",
                        entry.trial_id
                    )
                    .into(),
                );
                true
            }
            // Stored again even if another tab delivered it meanwhile: then the next attempt
            // gets the stored receipt (200) and this page learns the trial is safe.
            Verdict::Retry { reason, retry_after_ms } => {
                let next = entry.failed(now_ms(), *retry_after_ms);
                web_sys::console::warn_1(
                    &format!(
                        "SwarmControl: trial {} not sent yet ({reason}); attempt {} in {:.0} s",
                        entry.trial_id,
                        next.attempts + 1,
                        (next.next_attempt_ms - now_ms()) / 1000.0
                    )
                    .into(),
                );
                store(&next)
            }
        };
        notify(&entry, Delivery::from_verdict(verdict, on_device));
    }
    PAGE.with(|p| p.borrow_mut().flushing = false);
    schedule();
}

fn notify(entry: &Entry, delivery: Delivery) {
    let watcher = PAGE.with(|p| {
        let mut page = p.borrow_mut();
        if delivery.is_final() {
            page.watchers.remove(&entry.trial_id)
        } else {
            page.watchers.get(&entry.trial_id).cloned()
        }
    });
    match watcher {
        Some(watcher) => watcher(&delivery),
        None if matches!(delivery, Delivery::Stored(_)) => web_sys::console::info_1(
            &format!(
                "SwarmControl: trial {} (kept since {}) is stored now",
                entry.trial_id,
                js_sys::Date::new(&entry.queued_at_ms.into()).to_iso_string()
            )
            .into(),
        ),
        None => {}
    }
}

/// Sets the one timer of the page to the next due trial (or none: the queue is empty).
fn schedule() {
    let entries = load();
    let Some(window) = web_sys::window() else { return };
    PAGE.with(|p| {
        let mut page = p.borrow_mut();
        if let Some(handle) = page.timer.take() {
            window.clear_timeout_with_handle(handle);
        }
        let now = now_ms();
        let Some(at) = page.pacer.wake_at(&entries, now) else {
            return;
        };
        let wake = page.wake.get_or_insert_with(|| {
            Closure::new(|| {
                PAGE.with(|p| p.borrow_mut().timer = None);
                flush();
            })
        });
        let delay = (at - now).min(f64::from(i32::MAX)) as i32;
        match window.set_timeout_with_callback_and_timeout_and_arguments_0(wake.as_ref().unchecked_ref(), delay) {
            Ok(handle) => page.timer = Some(handle),
            Err(e) => web_sys::console::error_2(&"SwarmControl: cannot set the outbox timer:".into(), &e),
        }
    });
}
