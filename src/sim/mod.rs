//! A physically grounded simulator of the paper's rate-table-in-thermal-chamber experiment.
