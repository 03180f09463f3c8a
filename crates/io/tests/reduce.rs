//! Inflation and tool-size reduction on small grids checked by hand, and against a
//! brute-force definition on random grids.

use boustro_grid::{Cell, Grid};
use boustro_io::MapMeta;
use boustro_io::reduce::{PartialCells, ReduceOptions, inflate, reduce};
use proptest::prelude::*;

fn g(text: &str) -> Grid {
    Grid::from_ascii(text).unwrap()
}

fn opts(k: u32, partial: PartialCells, r: u32) -> ReduceOptions {
    ReduceOptions {
        tool_cells: k,
        partial,
        inflate_cells: r,
    }
}

#[test]
fn inflation_is_a_disc() {
    let grid = g(".......\n.......\n.......\n...#...\n.......\n.......\n.......");
    // r = 2: the disc x^2 + y^2 <= 4 (13 cells), diagonal (1,1) in, (2,1) out
    assert_eq!(
        inflate(&grid, 2).to_ascii(),
        ".......\n...#...\n..###..\n.#####.\n..###..\n...#...\n.......\n"
    );
    assert_eq!(inflate(&grid, 2).obstacle_count(), 13);
    // r = 0 changes nothing; the map border is not an obstacle
    assert_eq!(inflate(&grid, 0), grid);
    let open = g("...\n...");
    assert_eq!(inflate(&open, 3), open);
}

#[test]
fn all_rule_keeps_only_fully_free_blocks() {
    // 4 x 6, k = 2: blocks (0,0) free, (0,1) has an obstacle, (0,2) free, row 1 free
    let grid = g("...#..\n......\n......\n......");
    let r = reduce(&grid, None, &opts(2, PartialCells::All, 0)).unwrap();
    assert_eq!(r.grid.to_ascii(), ".#.\n...\n");
    assert_eq!(r.fine_free, 23);
    assert_eq!(r.uncoverable, 3);
    assert_eq!(r.pad_rows, 0);
    // majority: 3 of 4 free is more than half
    let r = reduce(&grid, None, &opts(2, PartialCells::Majority, 0)).unwrap();
    assert_eq!(r.grid.to_ascii(), "...\n...\n");
    assert_eq!(r.uncoverable, 0);
}

#[test]
fn partial_blocks_align_to_the_bottom_left_origin() {
    // 3 rows, k = 2: the top coarse row holds fine row 0 plus one padding row outside the
    // map, so with the `all` rule it is blocked; the bottom coarse row holds rows 1-2
    let grid = g("...\n...\n...");
    let r = reduce(
        &grid,
        Some(&MapMeta::new(0.1, [0.0; 3])),
        &opts(2, PartialCells::All, 0),
    )
    .unwrap();
    assert_eq!((r.grid.rows(), r.grid.cols(), r.pad_rows), (2, 2, 1));
    assert_eq!(r.grid.to_ascii(), "##\n.#\n");
    // row 0 (3 cells) and column 2 of rows 1-2 (2 cells) are lost
    assert_eq!(r.uncoverable, 5);
    assert_eq!(r.fine_block(Cell::new(0, 0)), (0..1, 0..2));
    assert_eq!(r.fine_block(Cell::new(1, 1)), (1..3, 2..3));
    // any: every block with a free cell is free
    let r = reduce(&grid, None, &opts(2, PartialCells::Any, 0)).unwrap();
    assert_eq!(r.grid.to_ascii(), "..\n..\n");
    assert_eq!(r.uncoverable, 0);
}

#[test]
fn coarse_centres_are_block_centres_in_the_map_frame() {
    let fine = MapMeta::new(0.05, [-10.0, -10.0, 0.4]);
    let grid = Grid::try_new(13, 8, 1000).unwrap();
    let r = reduce(&grid, Some(&fine), &opts(3, PartialCells::All, 0)).unwrap();
    let coarse = r.meta.unwrap();
    assert!((coarse.resolution_m - 0.15).abs() < 1e-12);
    for c in
        (0..r.grid.rows()).flat_map(|row| (0..r.grid.cols()).map(move |col| Cell::new(row, col)))
    {
        // the block's centre in fine rows, including rows of padding outside the map
        let k = 3.0;
        let top = c.row as f64 * k - r.pad_rows as f64;
        let fine_row_centre = top + (k - 1.0) / 2.0;
        let fine_col_centre = c.col as f64 * k + (k - 1.0) / 2.0;
        let lx = (fine_col_centre + 0.5) * 0.05;
        let ly = (13.0 - 1.0 - fine_row_centre + 0.5) * 0.05;
        let (ex, ey) = fine.local_to_map(lx, ly);
        let (x, y) = coarse.cell_centre(r.grid.rows(), c);
        assert!(
            (x - ex).abs() < 1e-9 && (y - ey).abs() < 1e-9,
            "{c}: {x},{y} vs {ex},{ey}"
        );
    }
}

#[test]
fn inflation_then_coarsening() {
    // one obstacle in the middle of 6 x 6; inflate 1 then k = 2
    let grid = g("......\n......\n..#...\n......\n......\n......");
    let r = reduce(&grid, None, &opts(2, PartialCells::All, 1)).unwrap();
    assert_eq!(r.inflated, 4);
    // inflated cells (1,2), (2,1), (2,3), (3,2) plus the obstacle touch blocks (0,1), (1,0), (1,1)
    assert_eq!(r.grid.to_ascii(), ".#.\n##.\n...\n");
    // originally free cells in those blocks: 4 + 4 + 3
    assert_eq!(r.uncoverable, 11);
}

fn grid_strategy() -> impl Strategy<Value = Grid> {
    (1u32..20, 1u32..20).prop_flat_map(|(rows, cols)| {
        proptest::collection::vec(proptest::bool::weighted(0.8), (rows * cols) as usize).prop_map(
            move |bits| {
                let mut g = Grid::new(rows, cols);
                for (i, free) in bits.into_iter().enumerate() {
                    if free {
                        g.set_free(g.cell(i), true);
                    }
                }
                g
            },
        )
    })
}

proptest! {
    #[test]
    fn inflation_matches_brute_force(grid in grid_strategy(), r in 0u32..5) {
        let out = inflate(&grid, r);
        let obstacles: Vec<Cell> = (0..grid.len()).map(|i| grid.cell(i)).filter(|&c| !grid.is_free(c)).collect();
        for i in 0..grid.len() {
            let c = grid.cell(i);
            let expected = grid.is_free(c) && obstacles.iter().all(|&o| o.dist2(c) > (r as u64).pow(2));
            prop_assert_eq!(out.is_free(c), expected, "cell {}", c);
        }
    }

    #[test]
    fn reduction_matches_its_definition(grid in grid_strategy(), k in 1u32..5, rule in 0u8..3) {
        let partial = [PartialCells::All, PartialCells::Majority, PartialCells::Any][rule as usize];
        let r = reduce(&grid, None, &opts(k, partial, 0)).unwrap();
        let mut uncoverable = 0;
        for i in 0..r.grid.len() {
            let c = r.grid.cell(i);
            let (rows, cols) = r.fine_block(c);
            let free = rows.clone().flat_map(|fr| cols.clone().map(move |fc| Cell::new(fr, fc)))
                .filter(|&f| grid.is_free(f)).count() as u32;
            let expected = match partial {
                PartialCells::All => free == k * k,
                PartialCells::Majority => 2 * free > k * k,
                PartialCells::Any => free > 0,
            };
            prop_assert_eq!(r.grid.is_free(c), expected, "coarse {}", c);
            if !expected {
                uncoverable += free as usize;
            }
        }
        prop_assert_eq!(r.uncoverable, uncoverable);
        prop_assert_eq!(r.grid.rows(), grid.rows().div_ceil(k));
        prop_assert_eq!(r.pad_rows + grid.rows(), r.grid.rows() * k);
    }
}
