//! How the results pages write numbers: plain text, escaped where it is spliced.

/// Numbers in tables: three decimals, one for large values (sums of squares), scientific
/// notation for tiny ones; "–" for undefined, "∞" for infinite.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_infinite() { "∞".into() } else { "–".into() };
    }
    let a = v.abs();
    if a >= 1000.0 {
        format!("{v:.1}")
    } else if a != 0.0 && a < 0.001 {
        format!("{v:.3e}")
    } else {
        format!("{v:.3}")
    }
}

pub fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), fmt_num)
}

/// Results in the per-level table (seconds, or percent saved): a tenth is the precision
/// that matters to a reader (the JSON has every digit).
pub fn fmt_result(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |s| format!("{s:.1}"))
}

/// A p-value as a statistics package prints it, with the relation: "= 0.0123", or
/// "< 0.0001 (4.2e-11)" for small ones (the value itself kept for the curious).
pub fn fmt_p(p: f64) -> String {
    if p < 1e-4 {
        format!("< 0.0001 ({p:.2e})")
    } else {
        format!("= {p:.4}")
    }
}

/// A share (0 to 1) as a percentage with one decimal: "26.0 %".
pub fn fmt_percent(share: f64) -> String {
    format!("{:.1} %", 100.0 * share)
}

/// How many times one result is another's: "4.2 times" (a tenth, as the results are given).
pub fn fmt_times(ratio: f64) -> String {
    format!("{ratio:.1} times")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_a_statistics_package_prints_them() {
        assert_eq!(fmt_num(1234.56), "1234.6");
        assert_eq!(fmt_num(0.00001234), "1.234e-5");
        assert_eq!(fmt_num(f64::NAN), "–");
        assert_eq!(fmt_opt(None), "–");
        assert_eq!(fmt_result(Some(51.66)), "51.7");
        assert_eq!(fmt_p(0.01234), "= 0.0123");
        assert_eq!(fmt_p(4.2e-11), "< 0.0001 (4.20e-11)");
        assert_eq!(fmt_percent(213.0 / 819.0), "26.0 %");
        assert_eq!(fmt_times(57.3 / 13.64), "4.2 times");
    }
}
