//! Load a ROS map_server map, plan a coverage path for a 30 cm tool, write waypoints.
//!
//! ```text
//! cargo run -p boustro --example ros_waypoints -- [MAP.yaml] [TOOL_METRES] [OUT.csv]
//! ```
//!
//! Without arguments it plans the shared TurtleBot3 map (`$BOUSTRO_SHARED_MAPS`, default
//! `../shared/maps` beside the workspace) and writes the CSV to the system's temporary
//! folder; when that map is absent it says so and exits successfully.
// an example: it shows its results on stdout
#![allow(clippy::print_stdout)]

use boustro::output::{WaypointMode, waypoints, waypoints_csv};
use boustro::robot::reduce::{ReduceOptions, reduce, tool_cells_for};
use boustro::robot::{LoadOptions, load, start_in_largest_area};
use boustro::{PlanOptions, metrics};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let map = match args.next() {
        Some(p) => PathBuf::from(p),
        None => {
            let base = boustro::grid::io::shared_maps_dir(
                &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.."),
            );
            let p = base.join("ros/turtlebot3/map.yaml");
            if !p.exists() {
                println!(
                    "SKIPPED: {} not found; give a map: ros_waypoints MAP.yaml [TOOL_METRES] [OUT.csv]",
                    p.display()
                );
                return Ok(());
            }
            p
        }
    };
    let tool_m: f64 = args.next().map(|t| t.parse()).transpose()?.unwrap_or(0.3);
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("boustro_waypoints.csv"));

    // 1. read the map: grid plus map frame (resolution, origin), unknown cells blocked
    let fine = load(&map, &LoadOptions::default())?;
    let meta = fine.meta.ok_or("the map has no resolution")?;
    println!(
        "{}: {} x {} cells of {} m, {} free, {} unknown",
        map.display(),
        fine.grid.rows(),
        fine.grid.cols(),
        meta.resolution_m,
        fine.counts.free,
        fine.counts.unknown
    );

    // 2. one planned cell per tool footprint
    let k = tool_cells_for(tool_m, meta.resolution_m)?;
    let coarse = reduce(
        &fine.grid,
        Some(&meta),
        &ReduceOptions {
            tool_cells: k,
            ..ReduceOptions::default()
        },
    )?;
    let coarse_meta = coarse.meta.ok_or("no coarse frame")?;
    println!(
        "tool {tool_m} m = {k} x {k} cells: planning on {} x {} cells; {:.2} m² of free space is uncoverable",
        coarse.grid.rows(),
        coarse.grid.cols(),
        coarse.uncoverable_m2(&meta)
    );

    // 3. plan and check with the independent validator
    let start = start_in_largest_area(&coarse.grid).ok_or("no free planned cell")?;
    let plan = boustro::plan(&coarse.grid, start, "paper", &PlanOptions::default())?;
    let report = metrics::Report::new(&coarse.grid, &plan.path);
    let verdict = metrics::validate(&coarse.grid, &plan.path, plan.length());
    println!(
        "path: {} cells, {:.2} m, length / lower bound {:.3}; {}",
        plan.path.cells.len(),
        report.total_path * coarse_meta.resolution_m,
        report.length_over_lower_bound,
        verdict.summary()
    );

    // 4. waypoints in the map frame, turning points only
    let wps = waypoints(
        &plan.path.cells,
        coarse.grid.rows(),
        &coarse_meta,
        WaypointMode::Turns,
    );
    std::fs::write(&out, waypoints_csv(&wps))?;
    println!("{} waypoints written to {}", wps.len(), out.display());
    for w in wps.iter().take(3) {
        println!("  x {:8.3}  y {:8.3}  yaw {:7.4}", w.x, w.y, w.yaw);
    }
    Ok(())
}
