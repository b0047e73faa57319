//! Number and polynomial formatting shared by the command's text reports: five significant digits, signed sums,
//! powers of `z⁻¹`.

/// Five significant digits, in plain notation for moderate magnitudes and scientific otherwise; no `-0`.
pub fn g5(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor();
    if (-3.0..6.0).contains(&e) {
        let decimals = (4.0 - e).max(0.0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        format!("{x:.4e}")
    }
}

/// Six decimals for a table column; a value that six decimals would show as zero but is not is written in scientific
/// notation, and an exact zero (also `-0`) as `0.000000`.
pub fn fixed6(x: f64) -> String {
    if x == 0.0 {
        "0.000000".into()
    } else if x.abs() < 5e-7 {
        format!("{x:.3e}")
    } else {
        format!("{x:.6}")
    }
}

/// A progress bar of `total` steps on stderr, `what` saying what is counted; hidden with `quiet` (--json), and by
/// indicatif when stderr is not a terminal.
pub fn progress_bar(total: u64, what: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(Some(total), indicatif::ProgressDrawTarget::stderr_with_hz(4));
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{spinner}} {what} {{human_pos}}/{{human_len}} [{{bar:30}}] {{percent:>3}}% eta {{eta}}"
    ))
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// A spinner on stderr with a message that changes by stage (the steps of a long identification), ticking on its
/// own; hidden with `quiet` (--json) and when stderr is not a terminal.
pub fn spinner(message: &str, quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    );
    bar.set_message(message.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// Terms joined with their signs (`a − b + c`, a leading `−` for a negative first term); `0` when there are none.
pub fn signed_sum(terms: impl Iterator<Item = (bool, String)>) -> String {
    let mut s = String::new();
    for (negative, term) in terms {
        if s.is_empty() {
            if negative {
                s.push('−');
            }
        } else {
            s.push_str(if negative { " − " } else { " + " });
        }
        s.push_str(&term);
    }
    if s.is_empty() { "0".into() } else { s }
}

/// `z⁻ⁱ` with superscript digits.
pub fn z_power(i: usize) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let exponent: String = i.to_string().chars().map(|c| DIGITS[c.to_digit(10).unwrap_or(0) as usize]).collect();
    format!("z⁻{exponent}")
}

#[cfg(test)]
mod tests {
    use super::{fixed6, g5, signed_sum, z_power};

    #[test]
    fn six_decimals_without_a_negative_zero_or_a_hidden_small_value() {
        assert_eq!(fixed6(-0.0), "0.000000");
        assert_eq!(fixed6(0.0), "0.000000");
        assert_eq!(fixed6(-0.0071), "-0.007100");
        assert_eq!(fixed6(-3.2e-9), "-3.200e-9");
    }

    #[test]
    fn five_significant_digits_without_a_negative_zero() {
        assert_eq!(g5(0.0), "0");
        assert_eq!(g5(-0.0), "0");
        assert_eq!(g5(24.3712), "24.371");
        assert_eq!(g5(-0.001234567), "-0.0012346");
        assert_eq!(g5(1.5), "1.5");
        assert_eq!(g5(123456.0), "123456");
        assert_eq!(g5(1.0e7), "1.0000e7");
        assert_eq!(g5(2.5e-5), "2.5000e-5");
        assert_eq!(g5(f64::INFINITY), "inf");
    }

    #[test]
    fn sums_carry_their_signs() {
        let terms = [(true, "a".to_string()), (false, "b".to_string()), (true, "c".to_string())];
        assert_eq!(signed_sum(terms.into_iter()), "−a + b − c");
        assert_eq!(signed_sum(std::iter::empty()), "0");
        assert_eq!(z_power(12), "z⁻¹²");
    }
}
