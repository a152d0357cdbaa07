//! What the Results step shows, prepared once per trained model on the training
//! worker: the points with their errors and estimates, the before/after table, and
//! the learned Δω over (u, T).

pub mod points;
pub mod table;
pub mod train;
