//! Arbitrary text as a Moving AI map: an error or a grid, never a panic; a grid read
//! back from its own Moving AI text is the same grid.
#![no_main]

use boustro::grid::io::{ReadOptions, parse_movingai, to_movingai};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // a small limit keeps a claimed size from costing memory; the limit logic is the same
    let opts = ReadOptions { max_cells: 1 << 16 };
    if let Ok(grid) = parse_movingai(text, Path::new("fuzz.map"), opts) {
        let again = parse_movingai(&to_movingai(&grid), Path::new("again.map"), opts)
            .expect("a written map reads back");
        assert_eq!(again, grid);
    }
});
