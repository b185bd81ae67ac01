//! `--database-url` of the research tools that work on the store (import-legacy,
//! withdraw): the same flag, variable and default as `serve`'s.

#[derive(clap::Args, Debug, Clone)]
pub struct StoreArg {
    /// The store (the same default as `serve`): sqlite://FILE, created if missing, or
    /// postgres://…; migrated if behind.
    #[arg(
        long,
        env = "DATABASE_URL",
        default_value = "sqlite://data/swarmcontrol.db",
        hide_env_values = true
    )]
    pub database_url: String,
}
