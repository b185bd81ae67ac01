//! What a download may hold: a download streams its rows from one pooled database
//! connection, kept until the last row is sent, so a client that stops reading would keep
//! the connection for as long as it liked, and a few such clients would leave every other
//! request (submissions among them) waiting for the pool. So downloads get a small number
//! of streams of their own (`--download-streams`, of the pool's 8 connections) and each
//! piece must be taken by the client within `--download-send-timeout-seconds`.

use std::sync::Arc;
use std::time::Duration;

use axum::http::{HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use tokio::sync::{mpsc, OwnedSemaphorePermit, Semaphore};

use crate::error::ApiError;

/// What a client told "too many downloads" waits before trying again: a download of a
/// large study takes seconds.
const RETRY_AFTER_SECONDS: u32 = 10;

/// The downloads of one server.
pub struct DownloadLimit {
    streams: Arc<Semaphore>,
    allowed: usize,
    per_send: Duration,
}

impl DownloadLimit {
    /// `streams` at once (at least 1), each piece sent within `per_send`.
    pub fn new(streams: usize, per_send: Duration) -> Self {
        let allowed = streams.max(1);
        Self {
            streams: Arc::new(Semaphore::new(allowed)),
            allowed,
            per_send,
        }
    }

    /// A stream for one more download, or the 429 to answer when all are taken.
    pub fn start(&self) -> Result<Stream, TooManyDownloads> {
        match self.streams.clone().try_acquire_owned() {
            Ok(permit) => Ok(Stream {
                _permit: permit,
                per_send: self.per_send,
            }),
            Err(_) => Err(TooManyDownloads { allowed: self.allowed }),
        }
    }
}

/// One running download: its place among the streams, given back when it is dropped (the
/// download's task ends, whether finished, failed or timed out).
pub struct Stream {
    _permit: OwnedSemaphorePermit,
    per_send: Duration,
}

/// Why a download stopped sending.
#[derive(Debug, PartialEq, Eq)]
pub enum Ended {
    /// The client went away.
    Gone,
    /// The client took nothing for the send timeout.
    Stalled,
}

impl Stream {
    /// Hands `item` to the response body, waiting at most the send timeout for the client
    /// to take what was handed before.
    pub async fn send<T>(&self, tx: &mpsc::Sender<T>, item: T) -> Result<(), Ended> {
        match tokio::time::timeout(self.per_send, tx.send(item)).await {
            Ok(Ok(())) => Ok(()),
            Ok(Err(_)) => Err(Ended::Gone),
            Err(_) => Err(Ended::Stalled),
        }
    }
}

/// All download streams are taken: 429 with `Retry-After` and a JSON message.
#[derive(Debug)]
pub struct TooManyDownloads {
    allowed: usize,
}

impl IntoResponse for TooManyDownloads {
    fn into_response(self) -> Response {
        let message = format!(
            "too many downloads at once (at most {} streamed at a time); try again in {RETRY_AFTER_SECONDS} s",
            self.allowed
        );
        let mut response = ApiError::new(StatusCode::TOO_MANY_REQUESTS, message).into_response();
        response
            .headers_mut()
            .insert("retry-after", HeaderValue::from(RETRY_AFTER_SECONDS));
        response
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn streams_are_bounded_and_given_back() {
        let limit = DownloadLimit::new(2, Duration::from_secs(1));
        let a = limit.start().unwrap();
        let _b = limit.start().unwrap();
        assert!(limit.start().is_err(), "a third at once");
        drop(a);
        assert!(limit.start().is_ok(), "the first's place is free again");
    }

    #[tokio::test]
    async fn a_client_that_takes_nothing_ends_the_stream() {
        let limit = DownloadLimit::new(1, Duration::from_millis(50));
        let stream = limit.start().unwrap();
        let (tx, mut rx) = mpsc::channel(1);
        assert_eq!(stream.send(&tx, 1).await, Ok(()));
        assert_eq!(stream.send(&tx, 2).await, Err(Ended::Stalled), "the channel is full");
        assert_eq!(rx.recv().await, Some(1));
        drop(rx);
        assert_eq!(stream.send(&tx, 3).await, Err(Ended::Gone));
    }
}
