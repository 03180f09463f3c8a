//! `cargo xtask lkh-reference`: how far `best` is from the shortest cover walks known.
//!
//! docs/planners.md measures `best` against the Held-Karp bound, a lower bound whose
//! slack (how far below the shortest walk it stays) differs from map to map. LKH
//! (Helsgaun's Lin-Kernighan heuristic, the state of the art for the travelling
//! salesman) gives the other side: a walk through the same cells from the same start
//! under the same geodesic metric, as short as LKH finds. Between the two lies the
//! shortest walk, so `best / LKH` is what is left to gain and `LKH / HK` what no planner
//! can gain. LKH runs through the `elkai` Python package, installed by this task into a
//! venv under `target/`; it is free for academic and non-commercial use only, so it is a
//! yardstick here, never a dependency. Writes docs/lkh-reference.md; takes minutes a
//! map; not in CI.

use anyhow::{Context, Result, bail, ensure};
use boustro::astar::AStar;
use boustro::grid::Length;
use boustro::grid::io::{ReadOptions, read_map, shared_maps_dir};
use boustro::grid::path::{CoveragePath, LegKind};
use boustro::metrics::{Report, held_karp_bound, validate};
use boustro::{Cell, Connectivity, Effort, Grid, PlanOptions, default_start, generate};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The `elkai` release the venv gets (LKH-3 inside).
const ELKAI: &str = "elkai==2.0.1";

/// Rounds of Held-Karp ascent (as docs/planners.md).
const HK_ROUNDS: usize = 3000;

/// LKH works on integers: a straight step costs this much.
const SCALE: f64 = 1000.0;

/// One map: its name, grid and start.
struct Case {
    name: String,
    grid: Grid,
    start: Cell,
}

/// A generated family: its name, its maker by seed and the seeds.
type Family = (&'static str, fn(u64) -> Grid, &'static [u64]);

/// The maps: those of the Held-Karp table where `best` is furthest from the bound, and
/// the 50 x 50 map of docs/performance.md (random 20 %, seed 1).
fn cases(root: &Path) -> Result<Vec<Case>> {
    let mut out = Vec::new();
    let shared = shared_maps_dir(root);
    let room = shared.join("mapf/room-32-32-4.map");
    if room.is_file() {
        let grid = read_map(&room, ReadOptions::default())?;
        let start = default_start(&grid).context("room-32-32-4 has no free cell")?;
        out.push(Case {
            name: "room-32-32-4".into(),
            grid,
            start,
        });
    } else {
        eprintln!("SKIPPED: {} not found", room.display());
    }
    let families: [Family; 3] = [
        ("random20", |s| generate::random(50, 50, 0.2, s), &[1, 2, 3]),
        ("random30", |s| generate::random(50, 50, 0.3, s), &[2, 3]),
        ("rooms", |s| generate::rooms(49, 49, 5, s), &[2, 3]),
    ];
    for (family, make, seeds) in families {
        for &seed in seeds {
            let grid = make(seed);
            let start = generate::start_in_largest_component(&grid).context("no free cell")?;
            out.push(Case {
                name: format!("{family} s{seed}"),
                grid,
                start,
            });
        }
    }
    Ok(out)
}

/// The cells reachable from `start` (`start` first, then row-major) and the shortest
/// legal walk between every pair of them (row-major table). Exact lengths, for LKH's
/// weights and the validator's length check: the metrics crate's Held-Karp table rounds
/// down to `f32` (right for a bound) and is private to it.
fn geodesic(grid: &Grid, start: Cell, conn: Connectivity) -> (Vec<Cell>, Vec<Length>) {
    let reach = boustro::grid::components::reachable(grid, start);
    let mut cells = vec![start];
    cells.extend(
        (0..grid.len())
            .filter(|&i| reach[i] && i != grid.index(start))
            .map(|i| grid.cell(i)),
    );
    let n = cells.len();
    let mut id = vec![usize::MAX; grid.len()];
    for (k, &c) in cells.iter().enumerate() {
        id[grid.index(c)] = k;
    }
    let mut table = vec![Length::ZERO; n * n];
    let mut dist: Vec<Option<Length>> = vec![None; n];
    let mut heap = BinaryHeap::new();
    for src in 0..n {
        dist.fill(None);
        dist[src] = Some(Length::ZERO);
        heap.push(Reverse((0u64, src)));
        while let Some(Reverse((bits, u))) = heap.pop() {
            let du = dist[u].unwrap_or(Length::ZERO);
            if f64::from_bits(bits) > du.to_f64() {
                continue;
            }
            for (c, len) in grid.neighbours(cells[u], conn) {
                let v = id[grid.index(c)];
                let dv = du + len;
                if dist[v].is_none_or(|d| dv.to_f64() < d.to_f64()) {
                    dist[v] = Some(dv);
                    // non-negative floats order as their bit patterns
                    heap.push(Reverse((dv.to_f64().to_bits(), v)));
                }
            }
        }
        for (v, d) in dist.iter().enumerate() {
            table[src * n + v] = d.unwrap_or(Length::ZERO);
        }
    }
    (cells, table)
}

/// The open path from cell 0 as a TSPLIB problem: a closed tour through the cells and
/// one extra node joined to every cell at no cost, with `big` on every other link of
/// cell 0, so that the shortest tour goes extra node, cell 0, ..., last cell, extra node.
fn problem(table: &[Length], n: usize) -> String {
    let w = |d: Length| (d.to_f64() * SCALE).round() as u64;
    let big = 4 * table.iter().map(|&d| w(d)).max().unwrap_or(0) + 1;
    let mut text = format!(
        "TYPE : TSP\nDIMENSION : {}\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n",
        n + 1
    );
    for a in 0..=n {
        let row: Vec<String> = (0..=n)
            .map(|b| {
                if a == n || b == n || a == b {
                    0
                } else if a == 0 || b == 0 {
                    w(table[a * n + b]) + big
                } else {
                    w(table[a * n + b])
                }
            })
            .map(|x| x.to_string())
            .collect();
        text.push_str(&row.join(" "));
        text.push('\n');
    }
    text.push_str("EOF\n");
    text
}

/// The open path from node 0 in a tour (0-based) of the cells `0..n` and the extra
/// node `n`: the tour cut at the extra node, turned to start at 0. An error if `tour`
/// is no such tour or does not put node 0 next to the extra node.
fn open_path(tour: &[usize], n: usize) -> Result<Vec<usize>> {
    let mut seen = vec![false; n + 1];
    ensure!(
        tour.len() == n + 1,
        "a tour of {} nodes, not {}",
        tour.len(),
        n + 1
    );
    for &v in tour {
        ensure!(v <= n && !seen[v], "node {v} twice or out of range");
        seen[v] = true;
    }
    let k = tour.iter().position(|&v| v == n).unwrap_or(0);
    let mut path: Vec<usize> = tour[k + 1..].iter().chain(&tour[..k]).copied().collect();
    if path.first() != Some(&0) {
        path.reverse();
    }
    ensure!(
        path.first() == Some(&0),
        "the tour does not join node 0 to the extra node"
    );
    Ok(path)
}

/// The length of the walk through `path` (cell ids) under `table`.
fn path_length(table: &[Length], n: usize, path: &[usize]) -> f64 {
    path.windows(2)
        .map(|w| table[w[0] * n + w[1]].to_f64())
        .sum()
}

/// The cover walk through `path` (cell ids into `cells`), each link walked the shortest
/// way, checked by the validator against `length`; an error if it fails.
fn check_walk(grid: &Grid, cells: &[Cell], path: &[usize], length: f64) -> Result<()> {
    let mut astar = AStar::new(grid, Connectivity::Eight);
    let mut walk = CoveragePath::new(cells[path[0]], Connectivity::Eight);
    for w in path.windows(2) {
        let route = astar
            .route(cells[w[0]], cells[w[1]])?
            .context("no way between two reachable cells")?;
        walk.push_leg(LegKind::Sweep { segment: 1 }, &route.cells);
    }
    let v = validate(grid, &walk, length);
    ensure!(
        v.is_valid(),
        "LKH's walk fails the validator: {}",
        v.summary()
    );
    Ok(())
}

/// The venv's Python with `elkai`, made under `target/lkh-venv` if missing.
fn python(root: &Path) -> Result<PathBuf> {
    let venv = root.join("target/lkh-venv");
    let py = venv.join("bin/python");
    let ok = |py: &Path| {
        Command::new(py)
            .args(["-c", "import elkai"])
            .status()
            .is_ok_and(|s| s.success())
    };
    if py.is_file() && ok(&py) {
        return Ok(py);
    }
    let status = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&venv)
        .status()
        .context("python3 -m venv")?;
    ensure!(
        status.success(),
        "python3 -m venv {} failed",
        venv.display()
    );
    let status = Command::new(&py)
        .args(["-m", "pip", "install", "-q", ELKAI])
        .status()
        .context("pip install")?;
    ensure!(status.success(), "pip install {ELKAI} failed");
    ensure!(ok(&py), "elkai does not import in {}", venv.display());
    Ok(py)
}

/// LKH's tour (0-based) for the TSPLIB problem in `file`: `runs` runs, seed 1.
fn lkh(py: &Path, file: &Path, runs: usize) -> Result<Vec<usize>> {
    let script = "import sys, elkai._elkai as e\n\
                  p = open(sys.argv[1]).read()\n\
                  t = e.solve_problem(f'RUNS = {sys.argv[2]}\\nSEED = 1\\nPROBLEM_FILE = :stdin:\\n', p)\n\
                  print(' '.join(str(v - 1) for v in t))\n";
    let out = Command::new(py)
        .args(["-c", script])
        .arg(file)
        .arg(runs.to_string())
        .output()
        .context("running LKH")?;
    if !out.status.success() {
        bail!("LKH failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|v| v.parse().context("LKH's tour"))
        .collect()
}

/// `best`'s walk length at `effort` and `turn_weight`, and its length / LB.
fn best(case: &Case, effort: Effort, turn_weight: f64) -> Result<(f64, f64)> {
    let opts = PlanOptions {
        effort,
        turn_weight,
        ..PlanOptions::default()
    };
    let p = boustro::plan_default(&case.grid, case.start, &opts)?;
    let r = Report::new(&case.grid, &p.path);
    Ok((p.length(), r.length_over_lower_bound))
}

/// Plan every map with LKH (`runs` runs) and `best`; the Markdown page.
pub fn run(root: &Path, runs: usize) -> Result<String> {
    let py = python(root)?;
    let dir = root.join("target/lkh-reference");
    std::fs::create_dir_all(&dir)?;
    let mut rows = String::new();
    for case in cases(root)? {
        eprintln!("{}", case.name);
        let (cells, table) = geodesic(&case.grid, case.start, Connectivity::Eight);
        let n = cells.len();
        let file = dir.join(format!("{}.tsp", case.name.replace(' ', "-")));
        std::fs::write(&file, problem(&table, n))?;
        let t = Instant::now();
        let tour = lkh(&py, &file, runs)?;
        let secs = t.elapsed().as_secs_f64();
        let path = open_path(&tour, n)?;
        let lkh_length = path_length(&table, n, &path);
        check_walk(&case.grid, &cells, &path, lkh_length)?;
        let lb = (n - 1) as f64;
        let (default, default_lb) = best(&case, Effort::Normal, 0.0)?;
        let (shortest, _) = best(&case, Effort::Normal, 1e-6)?;
        let (thorough, _) = best(&case, Effort::Thorough, 1e-6)?;
        let hk = held_karp_bound(
            &case.grid,
            case.start,
            Connectivity::Eight,
            shortest.min(thorough),
            HK_ROUNDS,
        )
        .context("Held-Karp bound")?;
        rows.push_str(&format!(
            "| {} | {n} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} ({:.3}) | {:.3} | {secs:.0} s |\n",
            case.name,
            hk / lb,
            lkh_length / lb,
            lkh_length / hk,
            default_lb,
            default / lkh_length,
            shortest / lkh_length,
            thorough / lkh_length,
        ));
    }
    Ok(format!(
        "# `best` against the shortest walks known (LKH)\n\n\
         Generated by `cargo xtask lkh-reference --runs {runs}`; do not edit.\n\n\
         The Held-Karp bound HK of docs/planners.md is a lower bound: no walk is shorter, \
         but the shortest walk may be longer. LKH-3 (Helsgaun's Lin-Kernighan heuristic, \
         through the `elkai` Python package, {runs} run(s), seed 1) gives the other side: \
         an open travelling-salesman path from the same start through the same cells under \
         the same geodesic metric (8-connected, no corner cutting), as short as LKH finds \
         it; walking each link the shortest way makes it a cover walk of that length (each \
         one passes the validator). So \
         the shortest walk lies between HK and LKH: `LKH / HK` bounds what any planner can \
         still gain over LKH, and `best / LKH` shows what `best` leaves. `best`: the walk it \
         returns at the default effort (by the 5 % rule it may be up to 5 % longer than the \
         shortest it found, for fewer turns than `paper`'s) and, in brackets, the shortest \
         it found (`--turn-weight 0.000001`); `thorough`: the shortest at `--effort \
         thorough`. HK: {HK_ROUNDS} rounds. LKH time: one core, for scale only (LKH is not \
         limited by work as `best` is). The maps: those of the Held-Karp table where `best` \
         is furthest from the bound, and docs/performance.md's 50 x 50 map (random20 s1).\n\n\
         | map | cells | HK / LB | LKH / LB | LKH / HK | best / LB | best / LKH | thorough / LKH | LKH time |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n{rows}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table holds A*'s lengths, and cell 0 is the start.
    #[test]
    fn the_geodesic_table_holds_the_shortest_walks() {
        let grid = Grid::from_ascii("....#\n.##..\n...#.\n#....").unwrap();
        let start = Cell::new(2, 1);
        let (cells, table) = geodesic(&grid, start, Connectivity::Eight);
        assert_eq!(cells[0], start);
        assert_eq!(cells.len(), grid.free_count());
        let n = cells.len();
        let mut astar = AStar::new(&grid, Connectivity::Eight);
        for (a, &ca) in cells.iter().enumerate() {
            for (b, &cb) in cells.iter().enumerate() {
                let want = astar.length(ca, cb).unwrap().unwrap();
                assert_eq!(table[a * n + b], want, "{ca:?} -> {cb:?}");
            }
        }
    }

    /// A tour through the extra node turns into the open path from node 0 either way
    /// round; tours that are no tour, or do not join 0 to the extra node, are errors.
    #[test]
    fn a_tour_cut_at_the_extra_node_is_the_open_path_from_the_start() {
        assert_eq!(open_path(&[2, 0, 3, 1], 3).unwrap(), vec![0, 2, 1]);
        assert_eq!(open_path(&[1, 2, 0, 3], 3).unwrap(), vec![0, 2, 1]);
        assert!(open_path(&[1, 0, 2, 3], 3).is_err());
        assert!(open_path(&[0, 0, 1, 3], 3).is_err());
        assert!(open_path(&[0, 1, 3], 3).is_err());
    }

    /// The problem is a full matrix of n + 1 nodes, the extra node free to reach, and
    /// every link of cell 0 but the one to the extra node dearer than any tour saves.
    #[test]
    fn the_problem_fixes_the_start_next_to_the_extra_node() {
        let grid = Grid::from_ascii("...").unwrap();
        let (cells, table) = geodesic(&grid, Cell::new(0, 0), Connectivity::Four);
        let text = problem(&table, cells.len());
        let rows: Vec<Vec<u64>> = text
            .lines()
            .skip_while(|l| !l.starts_with("EDGE_WEIGHT_SECTION"))
            .skip(1)
            .take_while(|l| *l != "EOF")
            .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
            .collect();
        // cells (0,0), (0,1), (0,2) and the extra node; a straight step is 1000
        assert_eq!(
            rows,
            vec![
                vec![0, 9001, 10001, 0],
                vec![9001, 0, 1000, 0],
                vec![10001, 1000, 0, 0],
                vec![0, 0, 0, 0],
            ]
        );
        assert!(text.contains("DIMENSION : 4\n"));
    }

    /// A path through every cell passes at its length; at another length, or missing a
    /// cell, it fails.
    #[test]
    fn the_walk_is_checked_by_the_validator() {
        let grid = Grid::from_ascii("..#\n...").unwrap();
        let (cells, table) = geodesic(&grid, Cell::new(0, 0), Connectivity::Eight);
        let n = cells.len();
        let path: Vec<usize> = (0..n).collect();
        let length = path_length(&table, n, &path);
        check_walk(&grid, &cells, &path, length).unwrap();
        assert!(check_walk(&grid, &cells, &path, length + 1.0).is_err());
        let short = &path[..n - 1];
        let short_length = path_length(&table, n, short);
        assert!(check_walk(&grid, &cells, short, short_length).is_err());
    }
}
