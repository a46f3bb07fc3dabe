//! How the report writes numbers.

/// A number with 4 significant digits, plain where readable, trailing zeros dropped.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 {
        return "0".into();
    }
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        trim(format!("{x:.decimals$}"))
    } else {
        let s = format!("{x:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim(m.to_string())),
            None => s,
        }
    }
}

/// A percentage with two decimals, as the paper prints them.
pub fn pct(x: f64) -> String {
    format!("{x:.2} %")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_four_significant_digits() {
        assert_eq!(num(18.2883), "18.29");
        assert_eq!(num(0.0008521), "8.521e-4");
        assert_eq!(num(0.001016), "0.001016");
        assert_eq!(num(0.00001234), "1.234e-5");
        assert_eq!(num(-30.05), "-30.05");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(123456.0), "1.235e5");
        assert_eq!(pct(30.054), "30.05 %");
    }
}
