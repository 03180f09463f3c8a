//! A start cell that suits a robot map: the grid crate's rule, re-exported here where
//! robot maps are read.

pub use boustro_grid::components::start_in_largest_area;
