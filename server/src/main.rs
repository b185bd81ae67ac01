//! `swarmcontrol`: the SwarmControl web server and its tools. Three wings:
//!
//! * the web: the router and its layers ([`app`]), the handlers ([`routes`]), the pages
//!   ([`views`], [`end_screen`]), participants, consent and recruitment;
//! * the domain and its store: the trials ([`trials`], written through their group-commit
//!   writer, `trials::writer`), their replay verification ([`verification`]) and analysis
//!   ([`analysis`]), the experiments, the imported data of 2013 ([`legacy`]), the database
//!   ([`db`]);
//! * the tools: [`cli`], one module per subcommand (`serve` among them) over the two above.

// The web.
mod address_hash;
mod app;
mod config;
mod consented;
mod decoded_length;
mod end_screen;
mod error;
mod forgetting;
mod participant;
mod rate_limit;
mod recruitment;
mod request_timeout;
mod researcher;
mod retention;
mod routes;
mod security;
mod shared_buckets;
mod stars;
mod state;
mod static_names;
mod stored_data;
mod views;

// The domain and its store; the drawings the pages and the tools share.
mod ai_worlds;
mod analysis;
mod db;
mod experiments;
mod legacy;
mod scene_svg;
mod svg;
mod timestamp;
mod trials;
mod verification;
mod withdrawal;
mod wording;

// The tools.
mod cli;

use clap::Parser;
use tracing_subscriber::EnvFilter;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cli = cli::Cli::parse();
    // Logs go to stderr: stdout carries only the "listening" line that scripts and tests read.
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")))
        .with_writer(std::io::stderr)
        .init();
    cli::run(cli.command)
}
