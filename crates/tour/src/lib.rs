//! Coverage tours on occupancy grids: the engine of Boustro's `best` planner, usable on
//! its own.
//!
//! A cover walk is fixed by the order in which it first enters the cells (between two
//! first entries it walks a shortest path), so planning is an open travelling-salesman
//! problem over cells under the geodesic metric (closed, with the return home). The
//! engine builds several walks and improves their first-visit orders:
//! - on maps whose legal-step graph is a tree (1-wide corridors), the exact depth-first
//!   walk that enters the deepest branch last (`tree`), which is optimal;
//! - otherwise greedy cover walks (`greedy`, one of them room by room where one-wide
//!   doors split the map into rooms) and whole-segment row and column sweeps with
//!   geodesic transitions (`sweep`);
//! - improved by 2-opt and Or-opt with neighbour lists and exact distances, then by
//!   iterated local search from a fixed seed (`tsp`), under `length + c * turns` for
//!   several turn costs, giving walks from the shortest to the fewest turns.
//!
//! [`choose`] then picks one with the user's turn weight. The budget is an [`Effort`]
//! and the size of the map, never the clock, so the same input gives the same walk on
//! any machine. Measurements: `docs/planners.md` and `docs/performance.md`.
//!
//! ```
//! use boustro_grid::{Cell, Connectivity, Grid};
//! use boustro_tour::{TourOptions, cover_walk};
//! let grid = Grid::from_ascii("....\n.##.\n....").unwrap();
//! let walk = cover_walk(&grid, Cell::new(0, 0), &TourOptions::default()).unwrap();
//! assert_eq!(walk[0], Cell::new(0, 0));
//! // every free cell is entered, by legal steps only
//! assert!(grid.free_cells().all(|c| walk.contains(&c)));
//! assert!(walk.windows(2).all(|w| grid.can_step(w[0], w[1], Connectivity::Eight)));
//! ```
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod board;
mod greedy;
mod sweep;
mod tree;
mod tsp;

use board::{Board, Search};
use boustro_grid::components::reachable;
use boustro_grid::{Cell, Connectivity, Grid};

/// How much work the engine spends improving its walks: a budget by kind of work and
/// the size of the map, never by the clock, so the same input always gives the same
/// walk.
///
/// ```
/// use boustro_tour::Effort;
/// assert_eq!(Effort::default(), Effort::Normal);
/// assert_eq!("fast".parse::<Effort>(), Ok(Effort::Fast));
/// ```
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Effort {
    /// Greedy cover walks only, no local search: time about linear in the cells.
    Fast,
    /// The default: the shortest greedy walk improved for length by 2-opt and Or-opt
    /// with kicks (fewer a cell on larger maps) and, up to 20 000 reachable cells, a
    /// low-turn variant;
    /// above 8 000 000 reachable cells the same as [`Effort::Fast`]. Time about linear.
    #[default]
    Normal,
    /// The full search (every construction, row and column sweeps, three turn costs and
    /// continuations between them, many kicks) whatever the size of the map: the
    /// shortest walks on small maps, slow on large ones.
    Thorough,
}

impl Effort {
    /// Every effort level, fastest first.
    pub const ALL: [Effort; 3] = [Effort::Fast, Effort::Normal, Effort::Thorough];

    /// The level's name on the command line and in JSON.
    ///
    /// ```
    /// assert_eq!(boustro_tour::Effort::Thorough.name(), "thorough");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Effort::Fast => "fast",
            Effort::Normal => "normal",
            Effort::Thorough => "thorough",
        }
    }
}

impl std::fmt::Display for Effort {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Effort {
    type Err = String;

    fn from_str(s: &str) -> Result<Effort, String> {
        Effort::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| format!("unknown effort {s:?} (expected fast, normal or thorough)"))
    }
}

/// What the engine is asked to do.
///
/// ```
/// let o = boustro_tour::TourOptions::default();
/// assert_eq!((o.return_home, o.effort), (false, boustro_tour::Effort::Normal));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TourOptions {
    /// Legal steps: four- or eight-connected (no corner cutting).
    pub connectivity: Connectivity,
    /// Walk back to the start at the end (the tour search then optimises closed tours).
    pub return_home: bool,
    /// How much work to spend.
    pub effort: Effort,
    /// Cost of one turn in cell lengths for [`choose`]; 0 keeps the shortest walk.
    pub turn_weight: f64,
    /// A cell the walk must end in (a dock): the tour search keeps it last, as it keeps
    /// the start last with [`TourOptions::return_home`], so the way there is optimised
    /// with the rest. Ignored with `return_home`.
    pub end: Option<Cell>,
}

impl Default for TourOptions {
    fn default() -> Self {
        TourOptions {
            connectivity: Connectivity::Eight,
            return_home: false,
            effort: Effort::Normal,
            turn_weight: 0.0,
            end: None,
        }
    }
}

/// Why no walk could be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TourError {
    /// The start is outside the map or not a free cell.
    #[error("start {start} is not a free cell of the map (expected a free cell)")]
    BadStart {
        /// The start asked for.
        start: Cell,
    },
    /// The end is not a free cell reachable from the start.
    #[error("end {end} is not a free cell reachable from the start (expected one)")]
    BadEnd {
        /// The end asked for.
        end: Cell,
    },
}

/// A walk of legal steps from `start` that enters every free cell reachable from it
/// (and returns to `start` with [`TourOptions::return_home`]): the candidates of
/// [`candidates`] chosen by [`choose`] with no reference walk.
///
/// ```
/// use boustro_grid::{Cell, Grid};
/// let grid = Grid::from_ascii("...\n...").unwrap();
/// let walk = boustro_tour::cover_walk(&grid, Cell::new(1, 0), &Default::default()).unwrap();
/// assert_eq!(walk.len(), 6); // six cells, none twice
/// assert!(boustro_tour::cover_walk(&grid, Cell::new(5, 5), &Default::default()).is_err());
/// ```
pub fn cover_walk(grid: &Grid, start: Cell, opts: &TourOptions) -> Result<Vec<Cell>, TourError> {
    if start.row >= grid.rows() || start.col >= grid.cols() || !grid.is_free(start) {
        return Err(TourError::BadStart { start });
    }
    let reach = reachable(grid, start);
    if let Some(end) = opts.end
        && !(grid.contains(end) && reach[grid.index(end)])
    {
        return Err(TourError::BadEnd { end });
    }
    let walks = candidates(grid, &Coverage::all(&reach), start, opts, None);
    Ok(choose(walks, None, opts.turn_weight))
}

/// What a walk is to cover, and where it may go: the cells it may enter (`reach`, those
/// reachable from the start), those of them it must cover (`targets`; all of `reach`
/// with `None`) and, optionally, an order to start the search from (`hint`: cells, in
/// the order a walk should first enter them, such as the rest of an interrupted plan;
/// cells not to cover are skipped, cells it misses are added). Masks are row-major over
/// the grid.
///
/// ```
/// use boustro_grid::{Cell, Grid, components::reachable};
/// use boustro_tour::Coverage;
/// let grid = Grid::from_ascii("...").unwrap();
/// let reach = reachable(&grid, Cell::new(0, 0));
/// let all = Coverage::all(&reach);
/// assert!(all.targets.is_none() && all.hint.is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coverage<'a> {
    /// The cells the walk may enter.
    pub reach: &'a [bool],
    /// The cells to cover, if not all of `reach`.
    pub targets: Option<&'a [bool]>,
    /// A first-visit order to improve on, besides the engine's own constructions.
    pub hint: Option<&'a [Cell]>,
}

impl<'a> Coverage<'a> {
    /// Cover every cell of `reach`, with no hint.
    pub fn all(reach: &'a [bool]) -> Self {
        Coverage {
            reach,
            targets: None,
            hint: None,
        }
    }
}

/// A walk to compare with: candidates longer than it are not chosen, and the engine
/// looks for walks with fewer turns than it (Boustro's facade passes the paper's plan).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Its length in cell lengths.
    pub length: f64,
    /// Its turns, as [`score`] counts them.
    pub turns: usize,
}

/// Every candidate walk (as cells, with the return home if asked).
///
/// Constructions (greedy cover walks, row sweeps, and column sweeps on the transposed
/// map) are improved by a local descent on their first-visit order (all of them for the
/// length variant on the full budget); the best of them under `length + turn * turns`
/// then gets iterated local search. This runs once per turn cost (about 0, 0.5 and 2
/// length units per turn), then the continuations fill in between; [`choose`] decides
/// between the results with the user's `turn_weight`.
///
/// `cover` says which cells the walk may enter and which it covers (the others are
/// crossed in transit only), and may give a first-visit order to improve on;
/// `opts.end`, if given, must be one of `cover.reach`. `reference`, a walk
/// to find fewer turns than (the engine bisects its turn cost where a continuation
/// crosses the reference's turn count).
///
/// ```
/// use boustro_grid::{Cell, Grid, components::reachable};
/// let grid = Grid::from_ascii("....\n.#..\n....").unwrap();
/// let start = Cell::new(0, 0);
/// let reach = reachable(&grid, start);
/// let cover = boustro_tour::Coverage::all(&reach);
/// let walks = boustro_tour::candidates(&grid, &cover, start, &Default::default(), None);
/// assert!(!walks.is_empty());
/// assert!(walks.iter().all(|w| w[0] == start && grid.free_cells().all(|c| w.contains(&c))));
/// ```
pub fn candidates(
    grid: &Grid,
    cover: &Coverage<'_>,
    start: Cell,
    opts: &TourOptions,
    reference: Option<Reference>,
) -> Vec<Vec<Cell>> {
    let paper_turns = reference.map_or(usize::MAX, |r| r.turns);
    let opts = &normalised(opts, start);
    let targets = cover.targets;
    let board = &Board::with_targets(grid, cover.reach, targets, opts.connectivity);
    let s = board.pos(start);
    let mut search = Search::new(board.free.len());
    let mut walks: Vec<Vec<Cell>> = Vec::new();
    // (optimal for an open walk that may end anywhere)
    if opts.end.is_none()
        && let Some(w) = tree::walk(board, s)
    {
        walks.push(finish(board, w, s, opts, &mut search, false));
        return walks;
    }
    let tier = Tier::of(opts.effort, board.targets);
    let knobs = [
        greedy::Knobs {
            avoid_split: true,
            straight_first: false,
            rooms: false,
        },
        greedy::Knobs {
            avoid_split: false,
            straight_first: false,
            rooms: false,
        },
        greedy::Knobs {
            avoid_split: true,
            straight_first: true,
            rooms: false,
        },
        greedy::Knobs {
            avoid_split: true,
            straight_first: false,
            rooms: true,
        },
        greedy::Knobs {
            avoid_split: false,
            straight_first: false,
            rooms: true,
        },
    ];
    if tier == Tier::Fast {
        // the greedy walks as they come, no local search; above LARGE cells only the
        // one without the cut test (faster, and shorter on open and random maps)
        let ks = if board.targets > LARGE {
            &knobs[1..2]
        } else {
            &knobs[..2]
        };
        for &k in ks {
            if let Some(w) = greedy::walk(board, s, k, None, &mut search) {
                walks.push(finish(board, w, s, opts, &mut search, false));
            }
        }
        if let Some(h) = cover.hint {
            let mut seq = first_visits(board, &hint_walk(board, h, s));
            if let Some(e) = opts.end.filter(|_| !opts.return_home) {
                let e = board.pos(e);
                seq.retain(|&p| p != e);
                seq.push(e);
            }
            let w = expand(board, &seq, &mut search);
            walks.push(finish(board, w, s, opts, &mut search, false));
        }
        return walks;
    }
    let hint = cover.hint.map(|h| hint_walk(board, h, s));
    if tier == Tier::Quick {
        quick(board, s, opts, &knobs, hint, &mut search, &mut walks);
        return walks;
    }
    let rooms = greedy::Rooms::new(board, s);
    let mut rows: Vec<Vec<usize>> = knobs
        .iter()
        .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), &mut search))
        .collect();
    // (not last: the last row walk is also a low-turn fallback as it is)
    rows.extend(hint);
    rows.push(sweep::walk(board, s, &mut search));
    let t_grid = grid.transposed();
    let t_start = Cell::new(start.col, start.row);
    let t_reach = transposed(cover.reach, grid.rows() as usize, grid.cols() as usize);
    let t_targets = targets.map(|t| transposed(t, grid.rows() as usize, grid.cols() as usize));
    let t_board = Board::with_targets(&t_grid, &t_reach, t_targets.as_deref(), opts.connectivity);
    let mut t_search = Search::new(t_board.free.len());
    let t_s = t_board.pos(t_start);
    let cols: Vec<Vec<usize>> = vec![sweep::walk(&t_board, t_s, &mut t_search)];

    // (turn cost, start moves at turns too, kicks per cell, descend every construction)
    // The same candidates whatever `turn_weight` is, so that a larger weight can only
    // pick a walk with as few turns or fewer: length first (a turn is a tie-break worth
    // 1/29 of a step), a low-turn variant, and a very low-turn one.
    let variants: [(u32, bool, f64, bool); 3] = [
        (1, false, 5.0, true),
        (DEFAULT_TURN, true, 0.25, false),
        (4 * DEFAULT_TURN, true, 0.1, false),
    ];
    let base = tsp::Params::default();
    // with the return home the orders are closed tours (the start first and last), so
    // the local search sees the way back
    let closed = opts.return_home || opts.end.is_some();
    let mut m_rows = tsp::Metric::new(board, &base);
    let mut m_cols = tsp::Metric::new(&t_board, &base);
    // the length variant's order, for the continuation below
    let mut finals: Vec<(bool, Vec<u32>)> = Vec::new();
    for &(turn, turn_links, per_cell, descend_all) in &variants {
        let params = tsp::Params {
            turn,
            turn_links,
            ..base
        };
        // (objective, transposed, order)
        let mut pool: Vec<(i64, bool, Vec<u32>)> = Vec::new();

        for (flip, walks_of) in [(false, &rows), (true, &cols)] {
            let m = if flip { &mut m_cols } else { &mut m_rows };
            let b = if flip { &t_board } else { board };
            for w in walks_of.iter() {
                let mut ids = order_of(b, m, w, opts, flip);
                if descend_all {
                    tsp::improve(m, &mut ids, closed, &params, 0);
                }
                pool.push((tsp::objective(m, &ids, turn), flip, ids));
            }
        }
        // the best by objective (ties to the earlier construction)
        let Some(k) = (0..pool.len()).min_by_key(|&k| (pool[k].0, k)) else {
            continue;
        };
        let (_, flip, mut ids) = pool.swap_remove(k);
        let (b, m, search) = if flip {
            (&t_board, &mut m_cols, &mut t_search)
        } else {
            (board, &mut m_rows, &mut search)
        };
        let kicks = kicks_for(b.targets, per_cell);
        tsp::improve(m, &mut ids, closed, &params, kicks);
        let home = b.pos(if flip { t_start } else { start });
        walks.push(walk_of(b, m, &ids, home, opts, search, flip));
        finals.push((flip, ids));
    }
    // continuations: from the shortest order up to fewer turns and from the low-turn
    // order down to shorter walks, a little at a time, each step from the last, to fill
    // in walks between the variants
    for &(from, steps) in CONTINUATION {
        let Some((flip, ids)) = finals.get(from) else {
            continue;
        };
        let (flip, mut ids) = (*flip, ids.clone());
        let (b, m, search) = if flip {
            (&t_board, &mut m_cols, &mut t_search)
        } else {
            (board, &mut m_rows, &mut search)
        };
        let home = b.pos(if flip { t_start } else { start });
        // the last step's (turn cost, order, fewer turns than the paper's)
        let from_turn = variants.get(from).map_or(DEFAULT_TURN, |v| v.0);
        let first = walks.get(from).map(|w| score(w).1 < paper_turns);
        let mut last: Option<(u32, Vec<u32>, bool)> = first.map(|f| (from_turn, ids.clone(), f));
        for &(turn, per_cell) in steps {
            let params = tsp::Params {
                turn,
                turn_links: true,
                ..base
            };
            let kicks = kicks_for(b.targets, per_cell);
            tsp::improve(m, &mut ids, closed, &params, kicks);
            let w = walk_of(b, m, &ids, home, opts, search, flip);
            let fewer = score(&w).1 < paper_turns;
            walks.push(w);
            // the step crossed the paper's turn count: bisect the turn cost between the
            // two, from the order with fewer turns, for the shortest walk that keeps them
            if let Some((t0, ids0, f0)) = last.take()
                && f0 != fewer
            {
                let (mut c_few, mut order, mut c_more) = if f0 {
                    (t0, ids0, turn)
                } else {
                    (turn, ids.clone(), t0)
                };
                for _ in 0..BISECTIONS {
                    let c = c_few.midpoint(c_more);
                    if c == c_few || c == c_more {
                        break;
                    }
                    let mut probe = order.clone();
                    let params = tsp::Params {
                        turn: c,
                        turn_links: true,
                        ..base
                    };
                    tsp::improve(m, &mut probe, closed, &params, kicks);
                    let w = walk_of(b, m, &probe, home, opts, search, flip);
                    if score(&w).1 < paper_turns {
                        (c_few, order) = (c, probe);
                    } else {
                        c_more = c;
                    }
                    walks.push(w);
                }
            }
            last = Some((turn, ids.clone(), fewer));
        }
    }
    // the constructions themselves, unimproved, as low-turn fallbacks
    for w in rows.iter().skip(rows.len() - 1) {
        walks.push(finish(board, w.clone(), s, opts, &mut search, false));
    }
    for w in &cols {
        walks.push(finish(
            &t_board,
            w.clone(),
            t_board.pos(t_start),
            opts,
            &mut t_search,
            true,
        ));
    }
    walks
}

/// The default budget ([`Effort::Normal`]), by the number of reachable cells `n`: the
/// greedy constructions (each with a descent first up to [`QUICK_KICKS_UPTO`] cells),
/// the shortest of them improved for length alone (2-opt and
/// Or-opt descent; up to [`QUICK_KICKS_UPTO`] cells also [`QUICK_KICKS`] kicks a cell,
/// counting small maps as [`SMALL`] cells, up to [`QUICK_FEW_KICKS_UPTO`]
/// [`QUICK_FEW_KICKS`] a cell, and above it a descent with short moves first and
/// [`QUICK_LARGE_KICKS`] a cell), then, up to [`QUICK_KICKS_UPTO`] cells, a
/// low-turn descent from that order (turn cost [`DEFAULT_TURN`]) that gives [`choose`]
/// a walk with fewer turns to prefer when it is nearly as short. One neighbour table
/// serves both.
fn quick(
    board: &Board,
    s: usize,
    opts: &TourOptions,
    knobs: &[greedy::Knobs],
    hint: Option<Vec<usize>>,
    search: &mut Search,
    walks: &mut Vec<Vec<Cell>>,
) {
    let n = board.targets;
    let rooms = (n <= QUICK_KICKS_UPTO)
        .then(|| greedy::Rooms::new(board, s))
        .flatten();
    let mut built: Vec<Vec<usize>> = knobs[..2]
        .iter()
        .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), search))
        .collect();
    if rooms.is_some() {
        built.extend(
            knobs[3..]
                .iter()
                .filter_map(|&k| greedy::walk(board, s, k, rooms.as_ref(), search)),
        );
    }
    let closed = opts.return_home || opts.end.is_some();
    let base = tsp::Params {
        // long moves pay where the kicks follow them; a descent alone does better with
        // short ones
        window: QUICK_WINDOW,
        ..tsp::Params::default()
    };
    let mut m = tsp::Metric::new(board, &base);
    // on small maps every construction gets a descent first, and the shortest after it
    // goes on (which construction descends best is not the shortest one before)
    let descend_all = n <= QUICK_KICKS_UPTO;
    let mut pool: Vec<(i64, Vec<u32>)> = built
        .iter()
        .map(|w| {
            let mut ids = order_of(board, &m, w, opts, false);
            if descend_all {
                tsp::improve(&mut m, &mut ids, closed, &base, 0);
            }
            (tsp::objective(&mut m, &ids, 0), ids)
        })
        .collect();
    for w in built {
        walks.push(finish(board, w, s, opts, search, false));
    }
    // the hint's order, improved like the constructions (it is no walk: it jumps)
    if let Some(h) = hint {
        let mut ids = order_of(board, &m, &h, opts, false);
        if descend_all {
            tsp::improve(&mut m, &mut ids, closed, &base, 0);
        }
        walks.push(walk_of(board, &m, &ids, s, opts, search, false));
        pool.push((tsp::objective(&mut m, &ids, 0), ids));
    }
    // the shortest construction (ties to the earlier)
    let Some(k) = (0..pool.len()).min_by_key(|&k| (pool[k].0, k)) else {
        return;
    };
    let (_, mut ids) = pool.swap_remove(k);
    let small = n <= QUICK_KICKS_UPTO;
    let kicks = if small {
        kicks_for(n, QUICK_KICKS)
    } else if n <= QUICK_FEW_KICKS_UPTO {
        (n as f64 * QUICK_FEW_KICKS) as usize
    } else {
        // large maps: a descent with short moves first (cheap, and it ends shorter than
        // one with long moves), then the long moves and a few kicks
        let short = tsp::Params {
            window: QUICK_WINDOW_LARGE,
            ..base
        };
        tsp::improve(&mut m, &mut ids, closed, &short, 0);
        (n as f64 * QUICK_LARGE_KICKS) as usize
    };
    tsp::improve(&mut m, &mut ids, closed, &base, kicks);
    walks.push(walk_of(board, &m, &ids, s, opts, search, false));
    if small {
        let low = tsp::Params {
            turn: DEFAULT_TURN,
            turn_links: true,
            ..base
        };
        tsp::improve(&mut m, &mut ids, closed, &low, 0);
        walks.push(walk_of(board, &m, &ids, s, opts, search, false));
    }
}

/// Reachable cells up to which [`quick`] kicks and adds the low-turn descent.
const QUICK_KICKS_UPTO: usize = 20_000;

/// Kicks a cell in [`quick`].
const QUICK_KICKS: f64 = 0.5;

/// Reachable cells up to which [`quick`] still kicks, [`QUICK_FEW_KICKS`] a cell.
const QUICK_FEW_KICKS_UPTO: usize = 200_000;

/// Kicks a cell in [`quick`] above [`QUICK_KICKS_UPTO`] cells.
const QUICK_FEW_KICKS: f64 = 0.1;

/// Kicks a cell in [`quick`] above [`QUICK_FEW_KICKS_UPTO`] cells.
const QUICK_LARGE_KICKS: f64 = 0.02;

/// Longest stretch of the order a move of [`quick`] reverses or shifts: long moves
/// close the long transitions of a greedy walk.
const QUICK_WINDOW: usize = 50_000;

/// The same in the first descent above [`QUICK_FEW_KICKS_UPTO`] cells, before the
/// long moves (a descent with short moves ends shorter there, and costs less).
const QUICK_WINDOW_LARGE: usize = 1000;

/// Reachable cells above which [`Effort::Normal`] keeps the greedy walks only (the
/// neighbour table takes about 100 bytes a cell: 300 MB at 3 million cells).
const QUICK_UPTO: usize = 8_000_000;

/// Continuations: from the result of variant `from`, steps of (turn cost, kicks per
/// cell), each from the last. The lowest-turn order's steps below 20 find walks with
/// fewer turns than the paper's close to the shortest where the other steps have none
/// (on 10 %-random maps; measured in the commit that added them).
const CONTINUATION: &[(usize, &[(u32, f64)])] = &[
    (0, &[(30, 0.1), (60, 0.1)]),
    (1, &[(12, 0.1), (9, 0.1), (6, 0.1)]),
    (2, &[(30, 0.1), (20, 0.1), (15, 0.1), (12, 0.1), (9, 0.1)]),
];

/// Bisection steps on the turn cost where a continuation step crosses the paper's turn
/// count.
const BISECTIONS: usize = 2;

/// Turn cost (in step-cost units, 29 per straight step) of the low-turn variant.
const DEFAULT_TURN: u32 = 15;

/// Rounds of iterated local search for a map of `count` reachable cells: `per_cell`
/// for each cell, counting small maps as [`SMALL`] cells (a kick on a small map is
/// cheap, and its few candidates decide more there) but at most 10 a cell, and at most
/// 50 000 in all.
fn kicks_for(count: usize, per_cell: f64) -> usize {
    ((count.max(SMALL) as f64 * per_cell) as usize)
        .min(10 * count)
        .min(50_000)
}

/// Maps of fewer reachable cells get the kicks of a map of this many (see [`kicks_for`]).
const SMALL: usize = 2000;

/// The walk through an order of cell ids, as [`finish`] gives it.
fn walk_of(
    b: &Board,
    m: &tsp::Metric<'_>,
    ids: &[u32],
    home: usize,
    opts: &TourOptions,
    search: &mut Search,
    flip: bool,
) -> Vec<Cell> {
    let seq: Vec<usize> = ids.iter().map(|&i| m.pos_of(i)).collect();
    let w = expand(b, &seq, search);
    finish(b, w, home, opts, search, flip)
}

/// A walk as cells (transposed back if `flip`), with the return home if asked.
fn finish(
    b: &Board,
    mut w: Vec<usize>,
    home: usize,
    opts: &TourOptions,
    search: &mut Search,
    flip: bool,
) -> Vec<Cell> {
    let goal = if opts.return_home {
        Some(home)
    } else {
        opts.end
            .map(|e| b.pos(if flip { Cell::new(e.col, e.row) } else { e }))
    };
    if let Some(goal) = goal {
        let last = *w.last().unwrap_or(&home);
        if last != goal
            && let Some(back) = search.route(b, last, goal)
        {
            w.extend_from_slice(&back[1..]);
        }
    }
    w.iter()
        .map(|&p| {
            let c = b.cell(p);
            if flip { Cell::new(c.col, c.row) } else { c }
        })
        .collect()
}

/// Reachable cells above which [`Effort::Fast`] keeps one greedy walk (the one without
/// the cut test: faster, and shorter on open and random maps).
const LARGE: usize = 200_000;

/// The budget of a run, from the user's effort and the size of the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tier {
    /// Greedy walks only.
    Fast,
    /// The default budget ([`quick`]).
    Quick,
    /// Everything.
    Full,
}

impl Tier {
    fn of(effort: Effort, count: usize) -> Tier {
        match effort {
            Effort::Fast => Tier::Fast,
            Effort::Normal if count > QUICK_UPTO => Tier::Fast,
            Effort::Normal => Tier::Quick,
            Effort::Thorough => Tier::Full,
        }
    }
}

/// With `turn_weight` 0, how much longer than the shortest candidate (relatively) a
/// walk with fewer turns than the paper's may be and still be preferred.
const TURN_SLACK: f64 = 0.05;

/// Pick the walk to return. With a reference, only walks no longer than it are eligible
/// (the caller adds the reference walk itself to the candidates). With `turn_weight` 0,
/// the shortest walk with fewer turns than the reference's if it is at most 5 % longer
/// than the shortest, else the shortest; otherwise the least
/// `length + turn_weight * turns`. Ties go to the earlier candidate; no candidate gives
/// an empty walk.
///
/// ```
/// use boustro_grid::Cell;
/// let c = |v: &[(u32, u32)]| v.iter().map(|&(r, k)| Cell::new(r, k)).collect::<Vec<_>>();
/// let straight = c(&[(0, 0), (0, 1), (0, 2), (1, 2)]); // length 3, one turn
/// let zigzag = c(&[(0, 0), (1, 1), (0, 2)]); // length 2.83, one turn
/// assert_eq!(boustro_tour::choose(vec![straight, zigzag.clone()], None, 0.0), zigzag);
/// ```
pub fn choose(
    candidates: Vec<Vec<Cell>>,
    reference: Option<Reference>,
    turn_weight: f64,
) -> Vec<Cell> {
    let (paper_len, paper_turns) = reference.map_or((f64::INFINITY, 0), |r| (r.length, r.turns));
    let mut scored: Vec<(f64, usize, Vec<Cell>)> = candidates
        .into_iter()
        .map(|c| {
            let (len, turns) = score(&c);
            (len, turns, c)
        })
        .filter(|(len, _, _)| *len <= paper_len + 1e-9)
        .collect();
    let shortest = scored.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    let key = |&(len, turns, _): &(f64, usize, Vec<Cell>)| -> (bool, f64) {
        if turn_weight == 0.0 {
            // fewer turns than the paper's, for at most TURN_SLACK more length
            let trade = turns < paper_turns && len <= shortest * (1.0 + TURN_SLACK) + 1e-9;
            (!trade, len)
        } else {
            (false, len + turn_weight * turns as f64)
        }
    };
    let mut best = 0;
    for k in 1..scored.len() {
        if key(&scored[k]).partial_cmp(&key(&scored[best])) == Some(std::cmp::Ordering::Less) {
            best = k;
        }
    }
    if scored.is_empty() {
        return Vec::new();
    }
    scored.swap_remove(best).2
}

/// The first-visit order of a walk's cells to cover (its start first) as cell ids of
/// `m`; with the return home a closed tour (the start again at the end), so that the
/// local search sees the way back, and with an end that end last (and nowhere else),
/// where the local search keeps it.
fn order_of(
    board: &Board,
    m: &tsp::Metric<'_>,
    walk: &[usize],
    opts: &TourOptions,
    flip: bool,
) -> Vec<u32> {
    let mut ids: Vec<u32> = first_visits(board, walk)
        .iter()
        .map(|&p| m.id_of(p))
        .collect();
    if opts.return_home {
        if let Some(&home) = ids.first() {
            ids.push(home);
        }
    } else if let Some(e) = opts.end {
        let e = m.id_of(board.pos(if flip { Cell::new(e.col, e.row) } else { e }));
        if let Some(k) = ids.iter().skip(1).position(|&i| i == e) {
            ids.remove(k + 1);
        }
        ids.push(e);
    }
    ids
}

/// The start, the hint's cells to cover, then every cell to cover (the first visits of
/// this sequence are the hint's order with the cells it misses at the end).
fn hint_walk(board: &Board, hint: &[Cell], s: usize) -> Vec<usize> {
    let rows = board.free.len() / board.w;
    let mut w = vec![s];
    w.extend(
        hint.iter()
            .filter(|c| (c.row as usize) + 2 < rows && (c.col as usize) + 2 < board.w)
            .map(|&c| board.pos(c))
            .filter(|&p| board.target[p]),
    );
    w.extend(board.cells().filter(|&p| board.target[p]));
    w
}

/// The start of a walk, then the cells to cover in the order it first enters them.
fn first_visits(board: &Board, walk: &[usize]) -> Vec<usize> {
    let mut seen = vec![false; board.free.len()];
    walk.iter()
        .enumerate()
        .filter(|&(k, &p)| (k == 0 || board.target[p]) && !std::mem::replace(&mut seen[p], true))
        .map(|(_, &p)| p)
        .collect()
}

/// The options as the search reads them: an end at the start is the return home, and
/// the return home makes any end moot.
fn normalised(opts: &TourOptions, start: Cell) -> TourOptions {
    let mut o = *opts;
    if o.end == Some(start) {
        o.return_home = true;
    }
    if o.return_home {
        o.end = None;
    }
    o
}

/// A row-major `rows x cols` mask, transposed (row-major `cols x rows`).
fn transposed(mask: &[bool], rows: usize, cols: usize) -> Vec<bool> {
    let mut t = vec![false; mask.len()];
    for r in 0..rows {
        for c in 0..cols {
            t[c * rows + r] = mask[r * cols + c];
        }
    }
    t
}

/// The walk through a visiting order: consecutive cells joined by shortest walks.
fn expand(board: &Board, seq: &[usize], search: &mut Search) -> Vec<usize> {
    let mut walk = Vec::with_capacity(seq.len() * 5 / 4 + 8);
    if let Some(&f) = seq.first() {
        walk.push(f);
    }
    for w in seq.windows(2) {
        let (a, b) = (w[0], w[1]);
        if board
            .dir_between(a, b)
            .is_some_and(|d| d < board.ndirs && board.can(a, d))
        {
            walk.push(b);
        } else if let Some((_, r)) = search.astar(board, a, b, usize::MAX, true) {
            walk.extend_from_slice(&r[1..]);
        }
    }
    walk
}

/// The length and the turns (changes of heading between consecutive steps; a pause is
/// no step) of a walk, in one pass without trigonometry, as `boustro_metrics` counts
/// them.
///
/// ```
/// use boustro_grid::Cell;
/// let walk = [Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 2)];
/// let (len, turns) = boustro_tour::score(&walk);
/// assert!((len - (1.0 + 2f64.sqrt())).abs() < 1e-12);
/// assert_eq!(turns, 1);
/// ```
pub fn score(cells: &[Cell]) -> (f64, usize) {
    let (mut straight, mut diagonal, mut other) = (0u64, 0u64, 0.0f64);
    let mut turns = 0;
    let mut last: Option<(i64, i64)> = None;
    for w in cells.windows(2) {
        let dr = w[1].row as i64 - w[0].row as i64;
        let dc = w[1].col as i64 - w[0].col as i64;
        let heading = match (dr.abs(), dc.abs()) {
            (0, 0) => continue,
            (1, 0) | (0, 1) => {
                straight += 1;
                (dr, dc)
            }
            (1, 1) => {
                diagonal += 1;
                (dr, dc)
            }
            (a, b) => {
                other += ((a * a + b * b) as f64).sqrt();
                let g = gcd(a, b);
                (dr / g, dc / g)
            }
        };
        if last.is_some_and(|h| h != heading) {
            turns += 1;
        }
        last = Some(heading);
    }
    (
        straight as f64 + diagonal as f64 * std::f64::consts::SQRT_2 + other,
        turns,
    )
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn score_counts_length_and_turns_as_the_metrics_do() {
        // unit steps, diagonals, a pause, a long jump and a jump along a diagonal line
        let walk: Vec<Cell> = [
            (0, 0),
            (0, 1),
            (0, 2),
            (1, 3),
            (2, 4),
            (2, 4),
            (2, 3),
            (5, 7),
            (7, 9),
            (8, 10),
            (8, 11),
            (7, 11),
        ]
        .iter()
        .map(|&(r, c)| Cell::new(r, c))
        .collect();
        let (len, turns) = score(&walk);
        let want: f64 = walk.windows(2).map(|w| w[0].euclidean(w[1])).sum();
        assert!((len - want).abs() < 1e-9, "{len} {want}");
        assert_eq!(turns, boustro_metrics::turns(&walk).0);
        assert_eq!(score(&walk[..1]), (0.0, 0));
    }

    fn legal(grid: &Grid, w: &[Cell], conn: Connectivity) -> bool {
        w.windows(2).all(|p| grid.can_step(p[0], p[1], conn))
    }

    /// A map with pillars, rooms and a one-wide door, so that every construction runs.
    fn map() -> Grid {
        Grid::from_ascii(
            "..........#.......\n\
             .##..##...#..##...\n\
             .##..##...........\n\
             ..........#..##...\n\
             ######.####.......\n\
             ..........#..#....\n\
             ..##..##..#..#....\n\
             ..................",
        )
        .unwrap()
    }

    #[test]
    fn only_the_targets_are_covered_and_transit_crosses_the_rest() {
        let grid = map();
        let start = Cell::new(7, 0);
        let reach = reachable(&grid, start);
        // cover the right part only (columns 11 and up): the start is outside it
        let targets: Vec<bool> = (0..grid.len()).map(|i| grid.cell(i).col >= 11).collect();
        for effort in Effort::ALL {
            for conn in [Connectivity::Four, Connectivity::Eight] {
                let opts = TourOptions {
                    effort,
                    connectivity: conn,
                    ..Default::default()
                };
                let walks = candidates(
                    &grid,
                    &Coverage {
                        targets: Some(&targets),
                        ..Coverage::all(&reach)
                    },
                    start,
                    &opts,
                    None,
                );
                assert!(!walks.is_empty());
                let full = choose(
                    candidates(&grid, &Coverage::all(&reach), start, &opts, None),
                    None,
                    0.0,
                );
                for w in &walks {
                    assert_eq!(w[0], start);
                    assert!(legal(&grid, w, conn), "{effort} {conn:?}");
                    for i in 0..grid.len() {
                        if targets[i] && reach[i] {
                            assert!(
                                w.contains(&grid.cell(i)),
                                "{effort}: {} missed",
                                grid.cell(i)
                            );
                        }
                    }
                }
                // covering part of the map is shorter than covering all of it
                let part = choose(walks, None, 0.0);
                assert!(score(&part).0 < score(&full).0, "{effort} {conn:?}");
            }
        }
    }

    #[test]
    fn a_fixed_end_is_where_every_walk_ends() {
        let grid = map();
        let start = Cell::new(7, 0);
        let reach = reachable(&grid, start);
        let targets: Vec<bool> = (0..grid.len()).map(|i| grid.cell(i).row >= 5).collect();
        // an end inside the cells to cover and one outside them
        for end in [Cell::new(5, 17), Cell::new(0, 0)] {
            for effort in Effort::ALL {
                for t in [None, Some(&targets[..])] {
                    let opts = TourOptions {
                        effort,
                        end: Some(end),
                        ..Default::default()
                    };
                    let walks = candidates(
                        &grid,
                        &Coverage {
                            targets: t,
                            ..Coverage::all(&reach)
                        },
                        start,
                        &opts,
                        None,
                    );
                    for w in &walks {
                        assert_eq!((w[0], *w.last().unwrap()), (start, end), "{effort}");
                        assert!(legal(&grid, w, Connectivity::Eight));
                        let want = |i: usize| reach[i] && t.is_none_or(|t| t[i]);
                        assert!(
                            (0..grid.len())
                                .filter(|&i| want(i))
                                .all(|i| w.contains(&grid.cell(i)))
                        );
                    }
                    // the way to the end is planned with the rest: no longer than the
                    // open walk and the shortest way from its end appended
                    let open = TourOptions { end: None, ..opts };
                    let o = choose(
                        candidates(
                            &grid,
                            &Coverage {
                                targets: t,
                                ..Coverage::all(&reach)
                            },
                            start,
                            &open,
                            None,
                        ),
                        None,
                        0.0,
                    );
                    let mut tail =
                        Search::new(Board::new(&grid, &reach, Connectivity::Eight).free.len());
                    let b = Board::new(&grid, &reach, Connectivity::Eight);
                    let back = tail
                        .route(&b, b.pos(*o.last().unwrap()), b.pos(end))
                        .unwrap();
                    let appended =
                        score(&o).0 + score(&back.iter().map(|&p| b.cell(p)).collect::<Vec<_>>()).0;
                    let fixed = score(&choose(walks, None, 0.0)).0;
                    assert!(
                        fixed <= appended + 1e-9,
                        "{effort} {end}: {fixed} > {appended}"
                    );
                }
            }
        }
        let bad = TourOptions {
            end: Some(Cell::new(4, 0)),
            ..Default::default()
        };
        assert_eq!(
            cover_walk(&grid, Cell::new(7, 0), &bad),
            Err(TourError::BadEnd {
                end: Cell::new(4, 0)
            })
        );
    }
}
