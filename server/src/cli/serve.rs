//! `swarmcontrol serve`: the web server. Checks the experiments folder, opens the store
//! (and imports the original site's export if asked), builds the shared state, starts the
//! replay verification and serves the router until told to stop. Its flags are
//! [`ServeConfig`].

use std::io::Write;

use crate::config::ServeConfig;
use crate::{analysis, app, db, experiments, legacy, state, verification};

/// Serves until Ctrl-C or SIGTERM; an error is why the server could not start.
pub async fn run(config: ServeConfig) -> Result<(), Box<dyn std::error::Error>> {
    // Before the store: a bad experiment file stops the start and changes nothing.
    if let Some(dir) = &config.experiments {
        let loaded = experiments::register_dir(dir)?;
        let names: Vec<&str> = loaded.iter().map(|g| g.name).collect();
        tracing::info!(folder = %dir.display(), experiments = ?names, "experiments loaded");
    }
    let store = db::connect(&config.store.database_url).await?;
    if let Some(file) = &config.import_legacy {
        let report = legacy::import_file(&store.pool, file)
            .await
            .map_err(|e| format!("--import-legacy: {e}"))?;
        eprint!("{report}"); // worded by `super::import_legacy`
    }
    let state = state::AppState::new(store.clone(), &config).await?;
    crate::forgetting::spawn(state.rate_limits.clone(), store.pool.clone(), config.retention_days);
    // Every definition served is kept by version, before any trial is assigned under it.
    experiments::store_versions(&store.pool).await?;
    analysis::cache::warm(state.results_cache.clone(), store.clone());
    let workers = config
        .verify_workers
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let (stop_verifying, stop) = tokio::sync::watch::channel(false);
    let verifying = verification::spawn(
        store.pool.clone(),
        state.trial_writer.clone(),
        state.verifier.clone(),
        workers,
        std::time::Duration::from_secs(config.verify_lease_seconds.max(1)),
        stop,
    );
    let app = app::router(state, &config.static_dir);
    let listener = tokio::net::TcpListener::bind(&config.addr).await?;
    let addr = listener.local_addr()?;
    let mut stdout = std::io::stdout().lock();
    writeln!(stdout, "SwarmControl listening on http://{addr}/")?;
    stdout.flush()?;
    drop(stdout);
    // The store's kind only: a PostgreSQL URL may carry a password.
    tracing::info!(%addr, store = store.backend.name(), static_dir = %config.static_dir.display(), "serving");

    // On SIGTERM: stop accepting, let the requests in flight finish (each is bounded by the
    // request timeout), then let the verifications running store their verdicts.
    let header_read_timeout = std::time::Duration::from_secs(config.header_read_timeout_seconds.max(1));
    super::connections::serve(listener, app, header_read_timeout, shutdown_signal()).await;
    let _ = stop_verifying.send(true);
    if let Err(e) = verifying.await {
        tracing::error!("verification task: {e}");
    }
    // Closing the pool checkpoints SQLite's WAL, so the database file is complete on its own.
    store.pool.close().await;
    tracing::info!("stopped");
    Ok(())
}

/// Resolves on Ctrl-C or SIGTERM (what `docker stop` and systemd send).
async fn shutdown_signal() {
    let ctrl_c = async {
        if let Err(e) = tokio::signal::ctrl_c().await {
            tracing::error!("cannot listen for Ctrl-C: {e}");
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(e) => {
                tracing::error!("cannot listen for SIGTERM: {e}");
                std::future::pending::<()>().await;
            }
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = terminate => {},
    }
    tracing::info!("shutting down");
}
