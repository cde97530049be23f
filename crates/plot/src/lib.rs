//! walkspec-plot: what every walkspec chart shares, so the figures of `cargo xtask` and the
//! pictures of `walkspec explore` look alike and need no system font: the bundled DejaVu
//! Sans (`assets/DejaVuSans.ttf`, free to redistribute), registered once as plotters'
//! `sans-serif`, and the palette.

use std::sync::OnceLock;

use plotters::style::{FontStyle, RGBColor};

/// The bundled font (DejaVu Sans).
pub static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the bundled font as `sans-serif` (once per process; later calls return the
/// first call's outcome). Errors: the bundled font is unreadable (never, unless the file
/// was replaced).
pub fn register_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the bundled DejaVu Sans font is invalid".to_string())
    })
    .clone()
}

/// Colours of successive groups (matplotlib's "tab10" start), cycled.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

#[cfg(test)]
mod tests {
    #[test]
    fn the_bundled_font_registers() {
        assert_eq!(super::register_font(), Ok(()));
        assert_eq!(super::register_font(), Ok(()));
    }
}
