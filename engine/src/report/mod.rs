//! What a person sees of a run (feature `report`): PNG charts of its metrics and terminal
//! progress bars. Kept behind a feature so crates that only play games build without plotters
//! and indicatif.

pub mod plot;
pub mod progress;
