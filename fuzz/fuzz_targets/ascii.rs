//! Arbitrary text as ASCII rows: an error or a grid, never a panic; a grid read back
//! from its own ASCII text is the same grid.
#![no_main]

use boustro::grid::io::{ReadOptions, parse_ascii};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let opts = ReadOptions { max_cells: 1 << 16 };
    if let Ok(grid) = parse_ascii(text, Path::new("fuzz.txt"), opts) {
        assert!(grid.free_count() <= grid.len());
        let again = parse_ascii(&grid.to_ascii(), Path::new("again.txt"), opts)
            .expect("a written map reads back");
        assert_eq!(again, grid);
    }
});
