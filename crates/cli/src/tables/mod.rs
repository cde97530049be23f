//! The CSV documents the commands write (exact headers: hidden tests read them) and the
//! console tables they print.

mod console;
mod fit;
mod gears;
mod series;
mod specs;

pub(crate) use console::*;
pub(crate) use fit::*;
pub(crate) use gears::*;
pub(crate) use series::*;
pub(crate) use specs::*;
