//! Cover one zone of a ROS map around a keep-out strip, from the robot's pose to its
//! dock; stop halfway, put a box in the way, and resume.
//!
//! ```text
//! cargo run -p boustro --example zones_resume -- [MAP.yaml REGION.geojson KEEPOUT.geojson] [OUT_DIR]
//! ```
//!
//! Without map arguments it plans the shared TurtleBot3 map (`$BOUSTRO_SHARED_MAPS`,
//! default `../shared/maps` beside the workspace) with the zones in `docs/examples/`, at
//! a 0.2 m tool, and writes `zones.png` and `zones-resumed.png` to OUT_DIR (default: the
//! system's temporary folder); when that map is absent it says so and exits successfully.
// an example: it shows its results on stdout
#![allow(clippy::print_stdout)]

use boustro::metrics::validate_with;
use boustro::output::{PngOptions, plan_png};
use boustro::robot::reduce::{ReduceOptions, reduce, tool_cells_for};
use boustro::robot::zones::{ZoneKind, load_zone};
use boustro::robot::{LoadOptions, load};
use boustro::{Cell, Leftover, PlanOptions, Zones, plan_with_zones, replan};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (map, region, keepout, out) = if args.len() >= 3 {
        (
            PathBuf::from(&args[0]),
            PathBuf::from(&args[1]),
            PathBuf::from(&args[2]),
            args.get(3).map(PathBuf::from),
        )
    } else {
        let map = boustro::grid::io::shared_maps_dir(&root).join("ros/turtlebot3/map.yaml");
        if !map.exists() {
            println!(
                "SKIPPED: {} not found; give a map: zones_resume MAP.yaml REGION.geojson KEEPOUT.geojson [OUT_DIR]",
                map.display()
            );
            return Ok(());
        }
        let ex = root.join("docs/examples");
        (
            map,
            ex.join("turtlebot3-west.geojson"),
            ex.join("turtlebot3-keepout.geojson"),
            args.first().map(PathBuf::from),
        )
    };
    let out = out.unwrap_or_else(std::env::temp_dir);

    // 1. the map at a 0.2 m tool, and the zones onto its planned grid
    let fine = load(&map, &LoadOptions::default())?;
    let fine_meta = fine.meta.ok_or("the map has no resolution")?;
    let k = tool_cells_for(0.2, fine_meta.resolution_m)?;
    let coarse = reduce(
        &fine.grid,
        Some(&fine_meta),
        &ReduceOptions {
            tool_cells: k,
            ..Default::default()
        },
    )?;
    let (grid, meta) = (&coarse.grid, coarse.meta.ok_or("no frame")?);
    let (rows, cols) = (fine.grid.rows(), fine.grid.cols());
    let zone = |path: &PathBuf, kind| -> Result<Vec<bool>, Box<dyn std::error::Error>> {
        let m = load_zone(path, kind, rows, cols, Some(&fine_meta))?;
        Ok(m.on_planned(kind, &coarse).as_slice().to_vec())
    };
    let zones = Zones {
        region: Some(zone(&region, ZoneKind::Region)?),
        keepout: Some(zone(&keepout, ZoneKind::Keepout)?),
        stay_inside: false,
    };

    // 2. from the robot's pose to its dock (map-frame metres)
    let cell = |x: f64, y: f64| {
        meta.cell_at(grid.rows(), grid.cols(), x, y)
            .ok_or("off the map")
    };
    let (start, dock) = (cell(1.5, 1.5)?, cell(1.5, -1.5)?);
    let opts = PlanOptions {
        end: Some(dock),
        ..PlanOptions::default()
    };
    let plan = plan_with_zones(grid, start, "best", &opts, &zones)?;
    let v = validate_with(grid, &plan.path, plan.length(), &plan.rules());
    let (cover, transit) = plan.cover_and_transit_lengths(grid);
    println!(
        "plan:    {} waypoints, cover {:.1} m, transit {:.1} m; {}",
        plan.path.cells.len(),
        cover * meta.resolution_m,
        transit * meta.resolution_m,
        v.summary()
    );
    std::fs::write(
        out.join("zones.png"),
        plan_png(grid, &plan, &PngOptions::default())?,
    )?;

    // 3. stopped halfway; a box is put down a little further along the walk
    let half = plan.path.cells.len() / 2;
    let flags = plan.cover_flags(grid);
    let mut to_cover = vec![false; grid.len()];
    let mut covered = vec![false; grid.len()];
    for (k, c) in plan
        .path
        .cells
        .iter()
        .enumerate()
        .filter(|&(k, _)| flags[k])
    {
        to_cover[grid.index(*c)] = true;
        covered[grid.index(*c)] |= k <= half;
    }
    let mut now = grid.clone();
    let b = plan.path.cells[(half + 12).min(plan.path.cells.len() - 1)];
    for r in b.row.saturating_sub(1)..=b.row + 1 {
        for c in b.col.saturating_sub(1)..=b.col + 1 {
            if Cell::new(r, c) != plan.path.cells[half] && now.contains(Cell::new(r, c)) {
                now.set_free(Cell::new(r, c), false);
            }
        }
    }
    let left = Leftover {
        to_cover: &to_cover,
        covered: &covered,
        ahead: &plan.path.cells[half + 1..],
    };
    let r = replan(&now, &left, plan.path.cells[half], "best", &opts, &zones)?;
    let v = validate_with(&now, &r.plan.path, r.plan.length(), &r.plan.rules());
    let (cover, transit) = r.plan.cover_and_transit_lengths(&now);
    println!(
        "resumed: {} cells left, {} newly blocked, {} unreachable; cover {:.1} m, transit {:.1} m; {}",
        r.remaining,
        r.newly_blocked.len(),
        r.plan.unreachable.len(),
        cover * meta.resolution_m,
        transit * meta.resolution_m,
        v.summary()
    );
    std::fs::write(
        out.join("zones-resumed.png"),
        plan_png(&now, &r.plan, &PngOptions::default())?,
    )?;
    println!(
        "wrote {} and zones-resumed.png",
        out.join("zones.png").display()
    );
    Ok(())
}
