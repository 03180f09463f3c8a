//! A* against the optimal lengths published with the Moving AI benchmark scenarios
//! (8-connected, diagonal sqrt(2), no corner cutting). The maps are read from
//! `$BOUSTRO_SHARED_MAPS` (default: `../shared/maps` beside the workspace); the test skips
//! with a message when that folder is absent.

use boustro_astar::{AStar, Heuristic};
use boustro_grid::io::{ReadOptions, read_map};
use boustro_grid::{Cell, Connectivity};

use boustro_testkit::shared_maps;

struct Scenario {
    start: Cell,
    goal: Cell,
    optimal: f64,
}

fn scenarios(path: &std::path::Path) -> Vec<Scenario> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 9, "{}: {l:?}", path.display());
            let n = |i: usize| f[i].trim().parse::<u32>().unwrap();
            Scenario {
                // x is the column, y the row
                start: Cell::new(n(5), n(4)),
                goal: Cell::new(n(7), n(6)),
                optimal: f[8].trim().parse().unwrap(),
            }
        })
        .collect()
}

/// Check every `step`-th scenario of one map; returns how many were checked.
fn check(map: &str, scen: &str, step: usize) -> usize {
    let Some(dir) = shared_maps() else { return 0 };
    let grid = read_map(&dir.join(map), ReadOptions::default()).unwrap();
    let scens = scenarios(&dir.join(scen));
    let mut checked = 0;
    for heuristic in [Heuristic::Euclidean, Heuristic::Octile] {
        let mut search = AStar::new(&grid, Connectivity::Eight).with_heuristic(heuristic);
        for (k, s) in scens.iter().enumerate().filter(|(k, _)| k % step == 0) {
            let got = search.route(s.start, s.goal).unwrap();
            if s.optimal == 0.0 && s.start != s.goal {
                assert!(
                    got.is_none(),
                    "{map} #{k}: expected unreachable, got {got:?}"
                );
            } else {
                let r =
                    got.unwrap_or_else(|| panic!("{map} #{k}: no path, expected {}", s.optimal));
                let len = r.length.to_f64();
                assert!(
                    (len - s.optimal).abs() <= 1e-5 * s.optimal.max(1.0),
                    "{map} #{k} {:?}: got {len}, expected {}",
                    (s.start, s.goal),
                    s.optimal
                );
                for w in r.cells.windows(2) {
                    assert!(grid.can_step(w[0], w[1], Connectivity::Eight));
                }
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn arena_every_scenario() {
    check("movingai/arena.map", "movingai/arena.map.scen", 1);
}

#[test]
fn den201d_every_scenario() {
    check("movingai/den201d.map", "movingai/den201d.map.scen", 1);
}

#[test]
fn den312d_every_scenario() {
    check("movingai/den312d.map", "movingai/den312d.map.scen", 1);
}

#[test]
fn rmtst01_every_scenario_including_unreachable() {
    check("movingai/rmtst01.map", "movingai/rmtst01.map.scen", 1);
}

#[test]
fn mapf_32x32_every_scenario() {
    for name in [
        "empty-32-32",
        "random-32-32-10",
        "maze-32-32-2",
        "room-32-32-4",
    ] {
        check(
            &format!("mapf/{name}.map"),
            &format!("mapf/{name}-random-1.scen"),
            1,
        );
    }
}

#[test]
fn boston_sample_crlf() {
    check(
        "movingai/Boston_0_256.map",
        "movingai/Boston_0_256.map.scen",
        10,
    );
}

#[test]
fn maze512_sample() {
    check(
        "movingai/maze512-32-9.map",
        "movingai/maze512-32-9.map.scen",
        40,
    );
}
