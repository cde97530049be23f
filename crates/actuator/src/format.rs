//! Numbers in words: the significant-digit format of the crate's messages.

/// A number in 4 significant digits, plain notation for 1e-3 <= |x| < 1e6, else
/// scientific: the format of this crate's messages ([`crate::GearRange::empty_reason`]) and
/// of the walkspec command line's tables, so that the two read alike.
///
/// ```
/// assert_eq!(walkspec_actuator::sig(123.456), "123.5");
/// assert_eq!(walkspec_actuator::sig(0.0), "0");
/// assert_eq!(walkspec_actuator::sig(2.5e-5), "2.500e-5");
/// ```
pub fn sig(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mag = x.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (3 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}
