//! `swarmcontrol`: the SwarmControl web server.

mod ai_worlds;
mod analysis;
mod app;
mod check_experiment;
mod config;
mod consented;
mod db;
mod decoded_length;
mod end_screen;
mod error;
mod experiments;
mod lab;
mod legacy;
mod participant;
mod rate_limit;
mod recruitment;
mod request_timeout;
mod researcher;
mod routes;
mod scene_svg;
mod security;
mod shared_buckets;
mod stars;
mod state;
mod svg;
mod sweep;
mod timestamp;
mod trials;
mod verification;
mod views;

use std::io::Write;

use clap::{Parser, Subcommand};
use tracing_subscriber::EnvFilter;

use crate::config::ServeConfig;

#[derive(Parser)]
#[command(
    name = "swarmcontrol",
    version,
    about = "SwarmControl: steer robot swarms in the browser"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Runs the web server.
    Serve(ServeConfig),
    /// Imports the original SwarmControl.net's CSV export (show_results1014.csv) into the
    /// database, skipping rows already imported, and prints a report.
    ImportLegacy(legacy::ImportArgs),
    /// Runs the automatic controller headless in the journal maze, many trials on every
    /// core: the paper's table (--preset all) and its parameter sweeps (comma-separated
    /// --robots, --noise, --damping, --shape). Writes a CSV per trial and prints a summary.
    Sweep(sweep::SweepArgs),
    /// The paper's §VI control-law simulations in the open box (mean PD, the variance law,
    /// the hybrid), seeded and on every core: CSVs, an SVG and a Markdown summary per run.
    Lab(lab::LabArgs),
    /// Checks an experiment file as the server would at start (docs/experiments.md) and
    /// draws its start scene at sampled levels (the ends and some between) into an SVG.
    CheckExperiment(check_experiment::CheckArgs),
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = Cli::parse();
    // Logs go to stderr: stdout carries only the "listening" line that scripts and tests read.
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")))
        .with_writer(std::io::stderr)
        .init();
    let runtime = tokio::runtime::Runtime::new()?;
    match cli.command {
        Command::Serve(config) => {
            // The reason in words (a bad experiment file names its file and field), not Debug.
            if let Err(e) = runtime.block_on(serve(config)) {
                eprintln!("swarmcontrol serve: {e}");
                std::process::exit(1);
            }
            Ok(())
        }
        Command::Sweep(args) => {
            if let Err(e) = sweep::run(&args) {
                eprintln!("swarmcontrol sweep: {e}");
                std::process::exit(2);
            }
            Ok(())
        }
        Command::Lab(args) => {
            if let Err(e) = lab::run(&args) {
                eprintln!("swarmcontrol lab: {e}");
                std::process::exit(2);
            }
            Ok(())
        }
        Command::CheckExperiment(args) => match check_experiment::run(&args) {
            Ok(summary) => {
                print!("{summary}");
                Ok(())
            }
            Err(e) => {
                eprintln!("swarmcontrol check-experiment: {e}");
                std::process::exit(1);
            }
        },
        Command::ImportLegacy(args) => {
            if let Err(e) = runtime.block_on(legacy::run(&args)) {
                eprintln!("swarmcontrol import-legacy: {e}");
                std::process::exit(1);
            }
            Ok(())
        }
    }
}

async fn serve(config: ServeConfig) -> Result<(), Box<dyn std::error::Error>> {
    // Before the store: a bad experiment file stops the start and changes nothing.
    if let Some(dir) = &config.experiments {
        let loaded = experiments::register_dir(dir)?;
        let names: Vec<&str> = loaded.iter().map(|g| g.name).collect();
        tracing::info!(folder = %dir.display(), experiments = ?names, "experiments loaded");
    }
    let store = db::connect(&config.database_url).await?;
    if let Some(file) = &config.import_legacy {
        let report = legacy::import_file(&store.pool, file)
            .await
            .map_err(|e| format!("--import-legacy: {e}"))?;
        eprint!("{report}");
    }
    let state = state::AppState::new(store.clone(), &config)?;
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
    axum::serve(
        listener,
        app.into_make_service_with_connect_info::<std::net::SocketAddr>(),
    )
    .with_graceful_shutdown(shutdown_signal())
    .await?;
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
