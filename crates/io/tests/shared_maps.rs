//! The real ROS and PNG maps in the shared folder (`BOUSTRO_SHARED_MAPS`, default
//! `../shared/maps` beside the workspace). Skipped with a message when absent.

use boustro_io::reduce::{ReduceOptions, reduce, tool_cells_for};
use boustro_io::{Format, LoadOptions, UnknownCells, load};

use boustro_testkit::{TempDir, shared};

#[test]
fn turtlebot3_reads_with_its_thresholds() {
    let Some(p) = shared("ros/turtlebot3/map.yaml") else {
        return;
    };
    let map = load(&p, &LoadOptions::default()).unwrap();
    assert_eq!(map.format, Format::Ros);
    assert_eq!((map.grid.rows(), map.grid.cols()), (384, 384));
    let meta = map.meta.unwrap();
    assert_eq!(
        (meta.resolution_m, meta.origin),
        (0.05, [-10.0, -10.0, 0.0])
    );
    let c = map.counts;
    assert_eq!(c.free + c.occupied + c.unknown, 384 * 384);
    // mostly unknown (205 is unknown with free_thresh 0.196)
    assert!(
        c.unknown > c.free && c.free > 1000 && c.occupied > 100,
        "{c:?}"
    );
    assert_eq!(map.grid.free_count(), c.free);
    let free = load(
        &p,
        &LoadOptions {
            unknown: UnknownCells::Free,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(free.grid.free_count(), c.free + c.unknown);
    // tool size 0.3 m = 6 cells: 64 x 64 coarse cells
    let k = tool_cells_for(0.3, meta.resolution_m).unwrap();
    let r = reduce(
        &map.grid,
        Some(&meta),
        &ReduceOptions {
            tool_cells: k,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!((r.grid.rows(), r.grid.cols()), (64, 64));
    assert!(r.grid.free_count() > 0 && r.uncoverable > 0 && r.uncoverable < c.free);
    assert_eq!(
        r.grid.free_count() * 36 + r.uncoverable,
        c.free,
        "every free fine cell is covered or counted"
    );
}

#[test]
fn depot_grey_205_is_free_there() {
    let Some(p) = shared("ros/depot/depot.yaml") else {
        return;
    };
    let map = load(&p, &LoadOptions::default()).unwrap();
    assert_eq!((map.grid.rows(), map.grid.cols()), (307, 604));
    let info = map.ros.as_ref().unwrap();
    assert_eq!(info.free_thresh, 0.25, "{info:?}");
    // with free_thresh 0.25 the grey 205 (p = 0.196) is free: nothing is unknown
    let c = map.counts;
    assert_eq!(c.unknown, 0, "{c:?}");
    assert!(c.free > c.occupied && c.free > 100_000, "{c:?}");
    // the same pixels with the TurtleBot3's 0.196 would leave the 205s unknown
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("0.25", "0.196");
    // removed when the test ends, passed or failed
    let dir = TempDir::new(&format!("boustro-io-depot-{}", std::process::id()));
    let image = p.parent().unwrap().join("depot.pgm");
    std::fs::write(
        dir.join("depot.yaml"),
        text.replace("depot.pgm", image.to_str().unwrap()),
    )
    .unwrap();
    let strict = load(&dir.join("depot.yaml"), &LoadOptions::default()).unwrap();
    // the image has 8894 pixels of grey 205
    assert_eq!(strict.counts.unknown, 8894, "{:?}", strict.counts);
    assert_eq!(strict.counts.unknown + strict.counts.free, c.free);
    assert_eq!(strict.counts.occupied, c.occupied);
}

#[test]
fn coverage_grid_png_rgba() {
    let Some(p) = shared("coverage/grid.yaml") else {
        return;
    };
    let map = load(&p, &LoadOptions::default()).unwrap();
    assert_eq!((map.grid.rows(), map.grid.cols()), (300, 300));
    assert_eq!(map.meta.unwrap().origin, [-5.0, -5.0, 0.0]);
    assert!(
        map.counts.free > 0 && map.counts.occupied > 0,
        "{:?}",
        map.counts
    );
    // the PNG alone, as a plain image, agrees on which cells are free
    let png = load(
        &p.with_file_name("grid.png"),
        &LoadOptions {
            resolution_m: Some(0.05),
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(png.format, Format::Image);
    assert_eq!(png.grid, map.grid);
}
