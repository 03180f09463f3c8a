//! The shared ROS and PNG maps planned end to end at a tool size: the validator passes on
//! the coarse grid, waypoints lie on free coarse cells in the map frame, and the writers
//! produce what a robot stack can read. Skipped with a message when the shared maps
//! (`BOUSTRO_SHARED_MAPS`, default `../shared/maps` beside the workspace) are absent.

use boustro::output::{
    PngOptions, WaypointMode, path_geojson, plan_json_with_map, plan_png, ros_path_yaml, waypoints,
    waypoints_csv,
};
use boustro::robot::reduce::{ReduceOptions, inflate_cells_for, reduce, tool_cells_for};
use boustro::robot::start_in_largest_area;
use boustro::robot::{LoadOptions, load};
use boustro::{PlanOptions, metrics};

use boustro_testkit::shared;

fn plan_at(rel: &str, tool_m: f64, inflate_m: f64) {
    let Some(path) = shared(rel) else { return };
    let map = load(&path, &LoadOptions::default()).unwrap();
    let meta = map.meta.unwrap();
    let opts = ReduceOptions {
        tool_cells: tool_cells_for(tool_m, meta.resolution_m).unwrap(),
        inflate_cells: inflate_cells_for(inflate_m, meta.resolution_m).unwrap(),
        ..ReduceOptions::default()
    };
    let r = reduce(&map.grid, Some(&meta), &opts).unwrap();
    let coarse_meta = r.meta.unwrap();
    let start = start_in_largest_area(&r.grid).expect("a free coarse cell");
    // the planners whose transitions never cross obstacles (the straight-line baselines do,
    // by design, as in the paper's Table 4)
    for name in ["paper", "astar-assisted"] {
        let plan = boustro::plan(&r.grid, start, name, &PlanOptions::default()).unwrap();
        let v = metrics::validate(&r.grid, &plan.path, plan.length());
        assert!(v.is_valid(), "{rel} {name}: {}", v.summary());
        let report = metrics::Report::new(&r.grid, &plan.path);
        assert!(
            report.coverage_pct == 100.0,
            "{rel} {name}: {}",
            report.coverage_pct
        );
        eprintln!(
            "{rel} {name}: fine {}x{} ({} free), coarse {}x{} ({} free, k = {}), uncoverable {} fine cells, length {:.2} / LB {:.2} = {:.3}",
            map.grid.rows(),
            map.grid.cols(),
            map.grid.free_count(),
            r.grid.rows(),
            r.grid.cols(),
            r.grid.free_count(),
            r.tool_cells,
            r.uncoverable,
            report.total_path,
            report.lower_bound,
            report.length_over_lower_bound
        );
        // every waypoint is the centre of a free coarse cell, and inside the fine map's area
        let wps = waypoints(
            &plan.path.cells,
            r.grid.rows(),
            &coarse_meta,
            WaypointMode::All,
        );
        assert_eq!(wps.len(), plan.path.cells.len());
        for w in &wps {
            let c = coarse_meta
                .cell_at(r.grid.rows(), r.grid.cols(), w.x, w.y)
                .expect("inside the coarse grid");
            assert!(r.grid.is_free(c));
            let f = meta
                .cell_at(map.grid.rows(), map.grid.cols(), w.x, w.y)
                .expect("inside the fine map");
            assert!(map.grid.is_free(f), "waypoint over a free fine cell");
        }
        let turns = waypoints(
            &plan.path.cells,
            r.grid.rows(),
            &coarse_meta,
            WaypointMode::Turns,
        );
        assert!(turns.len() < wps.len() && turns.len() >= 2);
        assert_eq!(turns.first(), wps.first());
        assert_eq!(
            (turns.last().unwrap().x, turns.last().unwrap().y),
            (wps.last().unwrap().x, wps.last().unwrap().y)
        );
        if name == "paper" {
            let json: serde_json::Value = serde_json::from_str(&plan_json_with_map(
                &r.grid,
                &plan,
                Some((&coarse_meta, WaypointMode::Turns)),
            ))
            .unwrap();
            assert_eq!(json["valid"], true);
            assert_eq!(json["origin"], serde_json::json!(meta.origin));
            assert_eq!(json["waypoints"].as_array().unwrap().len(), turns.len());
            let csv = waypoints_csv(&turns);
            assert_eq!(csv.lines().count(), turns.len() + 1);
            let ros = ros_path_yaml(&turns, "map");
            assert_eq!(ros.matches("position:").count(), turns.len());
            let geo: serde_json::Value = serde_json::from_str(&path_geojson(&turns)).unwrap();
            assert_eq!(
                geo["geometry"]["coordinates"].as_array().unwrap().len(),
                turns.len()
            );
            let png = plan_png(&r.grid, &plan, &PngOptions::default()).unwrap();
            assert!(png.len() < 300_000, "{} bytes", png.len());
        }
    }
}

#[test]
fn turtlebot3_at_30_cm() {
    plan_at("ros/turtlebot3/map.yaml", 0.3, 0.0);
}

#[test]
fn turtlebot3_at_20_cm_with_clearance() {
    plan_at("ros/turtlebot3/map.yaml", 0.2, 0.1);
}

#[test]
fn depot_at_30_cm() {
    plan_at("ros/depot/depot.yaml", 0.3, 0.0);
}

#[test]
fn coverage_grid_png_at_25_cm() {
    plan_at("coverage/grid.yaml", 0.25, 0.05);
}
