//! Arbitrary bytes as a PNG or PGM image: an error or a map, never a panic or an abort;
//! the grid has one cell per pixel and every error is one line.
#![no_main]

use boustro::robot::{LoadOptions, load_image_from_bytes};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    // a limit of 2^16 pixels keeps decoding cheap; the checks before it are the same
    let opts = LoadOptions {
        max_cells: 1 << 16,
        ..LoadOptions::default()
    };
    match load_image_from_bytes(data, Path::new("fuzz.img"), &opts) {
        Ok(map) => {
            let c = map.counts;
            assert_eq!(c.free + c.occupied + c.unknown, map.grid.len());
            assert!(map.grid.len() as u64 <= opts.max_cells);
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
