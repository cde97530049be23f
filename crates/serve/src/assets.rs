//! The page and its files, compiled into the binary from `crates/serve/assets/`: a fixed
//! table looked up by name, so no path a client gives is ever read from disk.

/// The page served at `/`.
pub(crate) const INDEX_HTML: &str = include_str!("../assets/index.html");

/// `(name, content type, bytes)` of every file under `/assets/`.
const ASSETS: [(&str, &str, &str); 4] = [
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/app.js"),
    ),
    (
        "app.css",
        "text/css; charset=utf-8",
        include_str!("../assets/app.css"),
    ),
    (
        "uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/uPlot.iife.min.js"),
    ),
    (
        "uPlot.min.css",
        "text/css; charset=utf-8",
        include_str!("../assets/uPlot.min.css"),
    ),
];

/// The content type and text of the asset `name`, or `None` when there is no such file.
pub(crate) fn asset(name: &str) -> Option<(&'static str, &'static str)> {
    ASSETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, ty, text)| (ty, text))
}

/// The names of the assets, for the 404 message.
pub(crate) fn names() -> Vec<&'static str> {
    ASSETS.iter().map(|(n, _, _)| *n).collect()
}
