//! Queries assembled at run time: from constant fragments only (the filters choose which
//! fragments), every value a bound parameter, so `AssertSqlSafe` holds wherever these run.

/// A value bound into a query built at run time.
#[derive(Clone, Debug)]
pub enum Bind {
    Text(String),
    Int(i64),
    Float(f64),
}

/// Binds every value of a run-time query, in order.
macro_rules! bind_all {
    ($query:expr, $binds:expr) => {{
        let mut q = $query;
        for b in $binds {
            q = match b {
                $crate::trials::sql::Bind::Text(t) => q.bind(t),
                $crate::trials::sql::Bind::Int(i) => q.bind(i),
                $crate::trials::sql::Bind::Float(f) => q.bind(f),
            };
        }
        q
    }};
}
pub(crate) use bind_all;
