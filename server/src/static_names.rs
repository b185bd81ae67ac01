//! Content-hashed names for the static files, so a browser keeps them for a year and asks
//! for nothing on a repeat visit, and a deploy's new files get new names.
//!
//! At start the server hashes each top-level entry of the static directory (`css/`, `js/`,
//! `pkg/`, `watch-pkg/`, `favicon.svg`, …: every file under it, names and bytes, SHA-256,
//! the first 16 hex digits) and serves `/static/h/<hash>/<entry>/…` as `/static/<entry>/…`
//! with `Cache-Control: public, max-age=31536000, immutable`. A hash that is not the
//! entry's current one is a 404: after a deploy, the old names are gone, so no browser runs
//! a module that disagrees with the server's replay. One hash per entry, not per file, so
//! that relative references keep working without rewriting anything: `play.js`'s
//! `import … from "./boot.js"`, the glue's `./snippets/…` and its
//! `new URL("swarm_client_bg.wasm", import.meta.url)` resolve under the same hashed
//! prefix. The unhashed names keep working, with `Cache-Control: no-cache` (the browser
//! revalidates them by their ETag). The pages name their files through [`url`]; HTML
//! responses get `Cache-Control: no-cache` (docs/decisions.md, "Loading").

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::header::{CACHE_CONTROL, CONTENT_TYPE};
use axum::http::uri::PathAndQuery;
use axum::http::{HeaderValue, StatusCode, Uri};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

/// What a hashed name is served with: a year, and never revalidated.
pub const IMMUTABLE: &str = "public, max-age=31536000, immutable";
/// What the unhashed static names and the pages are served with: stored, but asked for
/// again at every use.
pub const NO_CACHE: &str = "no-cache";

const PREFIX: &str = "/static/";
const HASHED: &str = "/static/h/";

/// The hash of each top-level entry of the static directory, as it was at start.
#[derive(Debug, Default)]
pub struct StaticNames {
    hashes: BTreeMap<String, String>,
}

impl StaticNames {
    /// Hashes `static_dir`'s entries (an unreadable or missing directory gives no hashes:
    /// every name stays as it is).
    pub fn compute(static_dir: &Path) -> Self {
        let mut hashes = BTreeMap::new();
        let Ok(entries) = std::fs::read_dir(static_dir) else {
            return Self { hashes };
        };
        for entry in entries.flatten() {
            let Ok(name) = entry.file_name().into_string() else {
                continue;
            };
            if name == "h" {
                continue; // the hashed prefix itself: never a real directory's name here
            }
            let mut hasher = Sha256::new();
            hash_tree(&entry.path(), "", &mut hasher);
            let digest = hasher.finalize();
            let hex: String = digest[..8].iter().map(|b| format!("{b:02x}")).collect();
            hashes.insert(name, hex);
        }
        Self { hashes }
    }

    /// The hashed URL of `path` (`/static/js/boot.js` → `/static/h/<hash>/js/boot.js`);
    /// `path` itself when it is not under `/static/` or its entry is unknown.
    pub fn url(&self, path: &str) -> String {
        let hashed = path.strip_prefix(PREFIX).and_then(|rest| {
            let entry = rest.split('/').next()?;
            let hash = self.hashes.get(entry)?;
            Some(format!("{HASHED}{hash}/{rest}"))
        });
        hashed.unwrap_or_else(|| path.to_owned())
    }

    /// The unhashed path of a hashed one whose hash is current, `Some(None)` for a path
    /// that is not hashed, `None` for a hashed path with a stale or unknown hash.
    fn unhashed(&self, path: &str) -> Option<Option<String>> {
        let Some(rest) = path.strip_prefix(HASHED) else {
            return Some(None);
        };
        let (hash, inner) = rest.split_once('/')?;
        let entry = inner.split('/').next()?;
        (self.hashes.get(entry).map(String::as_str) == Some(hash)).then(|| Some(format!("{PREFIX}{inner}")))
    }
}

/// Feeds every file under `path` (sorted, named relative to the entry) into `hasher`: the
/// name, the length, the bytes. Symbolic links are followed, as the static service does.
fn hash_tree(path: &Path, relative: &str, hasher: &mut Sha256) {
    if path.is_dir() {
        let Ok(entries) = std::fs::read_dir(path) else {
            return;
        };
        let mut names: Vec<String> = entries
            .flatten()
            .filter_map(|e| e.file_name().into_string().ok())
            .collect();
        names.sort();
        for name in names {
            hash_tree(&path.join(&name), &format!("{relative}/{name}"), hasher);
        }
    } else if let Ok(bytes) = std::fs::read(path) {
        hasher.update(relative.as_bytes());
        hasher.update([0]);
        hasher.update((bytes.len() as u64).to_le_bytes());
        hasher.update(&bytes);
    }
}

tokio::task_local! {
    static NAMES: Arc<StaticNames>;
}

/// The name the pages give a static file: hashed while a request of the server is being
/// answered, as it is outside one (a unit test rendering a page).
pub fn url(path: &str) -> String {
    NAMES
        .try_with(|names| names.url(path))
        .unwrap_or_else(|_| path.to_owned())
}

/// Middleware around every route: the names for [`url`], and `Cache-Control: no-cache`
/// on an HTML response that says nothing of caching (a page must be asked for again, so a
/// deploy's names reach the browser at its next load).
pub async fn scope(State(names): State<Arc<StaticNames>>, request: Request, next: Next) -> Response {
    let mut response = NAMES.scope(names, next.run(request)).await;
    let html = response
        .headers()
        .get(CONTENT_TYPE)
        .is_some_and(|t| t.as_bytes().starts_with(b"text/html"));
    if html {
        response
            .headers_mut()
            .entry(CACHE_CONTROL)
            .or_insert(HeaderValue::from_static(NO_CACHE));
    }
    response
}

/// Middleware of the static service: a current hashed name is served as its file, for a
/// year; a stale one is a 404; an unhashed name is served as before, `no-cache`.
pub async fn serve(State(names): State<Arc<StaticNames>>, mut request: Request, next: Next) -> Response {
    let Some(unhashed) = names.unhashed(request.uri().path()) else {
        return StatusCode::NOT_FOUND.into_response();
    };
    let cache = match unhashed {
        Some(path) => {
            let path_and_query = match request.uri().query() {
                Some(query) => format!("{path}?{query}"),
                None => path,
            };
            let mut parts = request.uri().clone().into_parts();
            let Ok(path_and_query) = PathAndQuery::try_from(path_and_query) else {
                return StatusCode::NOT_FOUND.into_response();
            };
            parts.path_and_query = Some(path_and_query);
            let Ok(uri) = Uri::from_parts(parts) else {
                return StatusCode::NOT_FOUND.into_response();
            };
            *request.uri_mut() = uri;
            IMMUTABLE
        }
        None => NO_CACHE,
    };
    let mut response = next.run(request).await;
    let status = response.status();
    if status.is_success() || status == StatusCode::NOT_MODIFIED {
        response
            .headers_mut()
            .insert(CACHE_CONTROL, HeaderValue::from_static(cache));
    }
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> StaticNames {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("js")).unwrap();
        std::fs::write(dir.path().join("js/a.js"), "a").unwrap();
        std::fs::write(dir.path().join("favicon.svg"), "<svg/>").unwrap();
        StaticNames::compute(dir.path())
    }

    #[test]
    fn a_known_entry_gets_its_hash_and_anything_else_stays() {
        let names = names();
        let boot = names.url("/static/js/boot.js");
        assert!(
            boot.starts_with("/static/h/") && boot.ends_with("/js/boot.js"),
            "{boot}"
        );
        assert_eq!(boot.len(), "/static/h//js/boot.js".len() + 16, "{boot}");
        assert_ne!(
            names.url("/static/favicon.svg").split('/').nth(3),
            boot.split('/').nth(3)
        );
        assert_eq!(names.url("/static/css/site.css"), "/static/css/site.css");
        assert_eq!(names.url("/preview/x"), "/preview/x");
        assert_eq!(names.unhashed(&boot), Some(Some("/static/js/boot.js".to_owned())));
        assert_eq!(names.unhashed("/static/h/0123456789abcdef/js/boot.js"), None);
        assert_eq!(names.unhashed("/static/js/boot.js"), Some(None));
    }

    #[test]
    fn outside_a_request_the_names_are_unhashed() {
        assert_eq!(url("/static/js/boot.js"), "/static/js/boot.js");
    }
}
