//! `X-Decoded-Length` on the wasm bundle: the size of the module as the browser's stream
//! yields it. The bundle goes out brotli- or gzip-compressed, so `Content-Length` is the
//! compressed size while the page counts decompressed bytes; with this header the load bar
//! divides like by like and shows a true percentage (and the wire size beside it).

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::HeaderValue;
use axum::middleware::Next;
use axum::response::Response;

pub const HEADER: &str = "x-decoded-length";

/// Adds the header to successful responses for `/static/….wasm`, from the file on disk
/// under `static_dir`.
pub async fn add(State(static_dir): State<Arc<PathBuf>>, request: Request, next: Next) -> Response {
    let file = request
        .uri()
        .path()
        .strip_prefix("/static/")
        .filter(|p| p.ends_with(".wasm"))
        .map(|p| static_dir.join(p));
    let mut response = next.run(request).await;
    if let Some(file) = file.filter(|f| response.status().is_success() && stays_inside(f, &static_dir)) {
        if let Ok(meta) = std::fs::metadata(&file) {
            response.headers_mut().insert(HEADER, HeaderValue::from(meta.len()));
        }
    }
    response
}

/// No `..` or root in the joined path (the static service has refused those already; this
/// keeps the metadata call from looking anywhere else regardless).
fn stays_inside(file: &Path, dir: &Path) -> bool {
    file.strip_prefix(dir)
        .is_ok_and(|rest| rest.components().all(|c| matches!(c, Component::Normal(_))))
}
