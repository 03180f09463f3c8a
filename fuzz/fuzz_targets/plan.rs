//! Planning on arbitrary small grids: bytes become a grid of up to 16 x 16 cells, a start
//! and a connectivity; `paper` and `best` must return a plan the independent validator
//! accepts, or an error for a blocked or outside start.
#![no_main]

use boustro::metrics::validate;
use boustro::{Cell, Connectivity, Grid, PlanError, PlanOptions, plan};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let [dims, start, flags, bits @ ..] = data else {
        return;
    };
    let rows = u32::from(dims >> 4) + 1;
    let cols = u32::from(dims & 15) + 1;
    let mut grid = Grid::new(rows, cols);
    for i in 0..(rows * cols) as usize {
        let free = bits.get(i / 8).is_none_or(|b| b >> (i % 8) & 1 == 1);
        grid.set_free(grid.cell(i), free);
    }
    // the start may be outside (rows and columns up to 16)
    let start = Cell::new(u32::from(start >> 4), u32::from(start & 15));
    let opts = PlanOptions {
        connectivity: if flags & 1 == 0 {
            Connectivity::Eight
        } else {
            Connectivity::Four
        },
        return_home: flags & 2 != 0,
        ..PlanOptions::default()
    };
    for name in ["paper", "best"] {
        match plan(&grid, start, name, &opts) {
            Ok(p) => {
                let v = validate(&grid, &p.path, p.length());
                assert!(
                    v.is_valid(),
                    "{name}: {}\n{grid:?}start {start}",
                    v.summary()
                );
                if opts.return_home {
                    assert_eq!(p.path.end(), start, "{name}: did not return home");
                }
            }
            Err(
                PlanError::StartOutside { .. }
                | PlanError::StartBlocked { .. }
                | PlanError::NoFreeCell,
            ) => {
                assert!(!grid.is_free(start));
            }
            Err(e) => panic!("{name}: unexpected error {e}\n{grid:?}start {start}"),
        }
    }
});
