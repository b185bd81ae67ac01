//! The watch speed kept in the page's address (`speed=4`), so that watching again (a
//! reload, the R key, the "Watch again" link, a click on the finished field) keeps the speed
//! the viewer chose. Pure: the query strings in and out.

use swarm_core::watch_protocol::Speed;

/// The speed a query string (`?world=…&speed=16`, with or without the `?`) asks for.
pub fn speed_in(search: &str) -> Option<Speed> {
    pairs(search)
        .find_map(|kv| kv.strip_prefix("speed="))
        .and_then(|v| v.parse().ok())
        .and_then(Speed::from_ticks)
}

/// The query string with `speed` set (replacing any `speed=`; the other pairs kept in order).
pub fn with_speed(search: &str, speed: Speed) -> String {
    let kept = pairs(search).filter(|kv| !kv.starts_with("speed="));
    let all: Vec<String> = kept
        .map(str::to_owned)
        .chain([format!("speed={}", speed.ticks())])
        .collect();
    format!("?{}", all.join("&"))
}

fn pairs(search: &str) -> impl Iterator<Item = &str> {
    search.trim_start_matches('?').split('&').filter(|kv| !kv.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_speed_is_read_and_replaced_keeping_the_rest() {
        assert_eq!(speed_in("?world=journal-maze&speed=16"), Some(Speed::X16));
        assert_eq!(speed_in("speed=4"), Some(Speed::X4));
        assert_eq!(speed_in("?speed=3"), None, "not a speed offered");
        assert_eq!(speed_in(""), None);
        assert_eq!(with_speed("", Speed::X4), "?speed=4");
        assert_eq!(
            with_speed("?world=lab-mean&speed=16&seed=2", Speed::X1),
            "?world=lab-mean&seed=2&speed=1"
        );
    }
}
