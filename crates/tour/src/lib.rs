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
//! - improved by 2-opt, Or-opt and (for length) Or-3opt with neighbour lists and exact
//!   distances, then by
//!   iterated local search from a fixed seed (`tsp`), under `length + c * turns` for
//!   several turn costs, giving walks from the shortest to the fewest turns.
//!
//! [`choose`] then picks one with the user's turn weight. The budget is an [`Effort`]
//! and the size of the map, never the clock, so the same input gives the same walk on
//! any machine (unless a [`TourOptions::deadline`] is asked for and reached). Measurements: `docs/planners.md` and `docs/performance.md`.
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
mod budget;
mod greedy;
mod sweep;
mod tree;
mod tsp;
mod walks;

use board::{Board, Search};
use boustro_grid::components::reachable;
use boustro_grid::{Cell, Connectivity, Grid};
use budget::Tier;
use std::cell::Cell as Flag;
use std::time::Instant;
use walks::{finish, hint_walk};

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
    /// The default: the shortest greedy walk improved for length by 2-opt, Or-opt and
    /// Or-3opt with kicks (fewer a cell on larger maps, more where the descent left more
    /// waste) and, up to 20 000 reachable cells, a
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
    /// Stop improving at this instant and return the walks found by then (opt-in; the
    /// greedy walks are always made, and no search begins after it). This gives up
    /// determinism: where the search is cut short, the walk depends on the machine's
    /// speed and load. `None` (the default) keeps the budget by work alone.
    pub deadline: Option<Instant>,
}

impl Default for TourOptions {
    fn default() -> Self {
        TourOptions {
            connectivity: Connectivity::Eight,
            return_home: false,
            effort: Effort::Normal,
            turn_weight: 0.0,
            end: None,
            deadline: None,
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
pub struct Reference<'a> {
    /// Its length in cell lengths.
    pub length: f64,
    /// Its turns, as [`score`] counts them.
    pub turns: usize,
    /// The walk itself (may be empty): the engine also improves it for length while
    /// keeping its turns few, for a walk with fewer turns where its own have too many.
    pub walk: &'a [Cell],
}

thread_local! {
    /// Whether a look at [`TourOptions::deadline`] found it passed during this thread's
    /// current [`candidates_within`] (which runs on one thread, and resets it).
    static CUT_SHORT: Flag<bool> = const { Flag::new(false) };
}

/// Whether `deadline` has passed; if so, the current search counts as cut short.
pub(crate) fn past(deadline: Option<Instant>) -> bool {
    let passed = deadline.is_some_and(|d| Instant::now() >= d);
    if passed {
        CUT_SHORT.with(|c| c.set(true));
    }
    passed
}

/// With `turn_weight` 0, how much longer than the shortest candidate (relatively) a
/// walk with fewer turns than the paper's may be and still be preferred.
pub(crate) const TURN_SLACK: f64 = 0.05;

/// Every candidate walk (as cells, with the return home if asked), by the budget of
/// `opts.effort` ([`Effort`]); [`choose`] decides between them with the user's
/// `turn_weight`.
///
/// - `thorough`: constructions (greedy cover walks, row sweeps, and column sweeps on
///   the transposed map) are improved by a local descent on their first-visit order;
///   the best of them under `length + turn * turns` then gets iterated local search,
///   once per turn cost (about 0, 0.5 and 2 length units per turn), and continuations
///   fill in between (bisecting the turn cost where one crosses the reference's turns).
/// - `normal` (the default): the greedy constructions, the shortest improved for length
///   by 2-opt, Or-opt, Or-3opt and kicks, then on maps up to 20 000 cells low-turn descents;
///   with a `reference`, these stop at the first walk with fewer turns than the
///   reference's, and where none has, the reference's own walk and a row sweep's are
///   descended keeping their turns few (the shorter polished when the 5 % rule can
///   return it); with a `turn_weight` (or no reference) also the shortest order
///   descended at a turn cost in full, so that every weight above 0 chooses among the
///   same walks and a larger one never picks more turns.
/// - `fast`: the greedy walks alone.
///
/// `cover` says which cells the walk may enter and which it covers (the others are
/// crossed in transit only), and may give a first-visit order to improve on;
/// `opts.end`, if given, must be one of `cover.reach`. `reference`: a walk to find
/// fewer turns than (Boustro's facade passes the paper's).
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
    reference: Option<Reference<'_>>,
) -> Vec<Vec<Cell>> {
    candidates_within(grid, cover, start, opts, reference).0
}

/// [`candidates`], and whether [`TourOptions::deadline`] cut any of the work short
/// (`false`: the same walks as without a deadline).
///
/// ```
/// use boustro_grid::{Cell, Grid, components::reachable};
/// use boustro_tour::{Coverage, TourOptions, candidates_within};
/// let grid = Grid::from_ascii("......\n.#..#.\n......").unwrap();
/// let start = Cell::new(0, 0);
/// let reach = reachable(&grid, start);
/// let cover = Coverage::all(&reach);
/// let now = std::time::Instant::now();
/// let late = TourOptions { deadline: Some(now), ..TourOptions::default() };
/// let (walks, cut) = candidates_within(&grid, &cover, start, &late, None);
/// assert!(cut && !walks.is_empty());
/// let (_, cut) = candidates_within(&grid, &cover, start, &TourOptions::default(), None);
/// assert!(!cut);
/// ```
pub fn candidates_within(
    grid: &Grid,
    cover: &Coverage<'_>,
    start: Cell,
    opts: &TourOptions,
    reference: Option<Reference<'_>>,
) -> (Vec<Vec<Cell>>, bool) {
    CUT_SHORT.with(|c| c.set(false));
    let walks = search_candidates(grid, cover, start, opts, reference);
    (walks, CUT_SHORT.with(|c| c.replace(false)))
}

/// The work of [`candidates_within`].
fn search_candidates(
    grid: &Grid,
    cover: &Coverage<'_>,
    start: Cell,
    opts: &TourOptions,
    reference: Option<Reference<'_>>,
) -> Vec<Vec<Cell>> {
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
    let hint = cover.hint.map(|h| hint_walk(board, h, s));
    match tier {
        Tier::Fast => budget::fast(board, s, opts, hint, &mut search, &mut walks),
        Tier::Quick => budget::quick(board, s, opts, hint, reference, &mut search, &mut walks),
        Tier::Full => budget::thorough(
            grid,
            cover,
            start,
            opts,
            board,
            hint,
            reference,
            &mut search,
            &mut walks,
        ),
    }
    walks
}

/// Pick the walk to return. With a reference, only walks no longer than it are eligible
/// (the caller adds the reference walk itself to the candidates). With `turn_weight` 0,
/// the shortest walk with fewer turns than the reference's if it is at most 5 % longer
/// than the shortest, else the shortest; otherwise the least
/// `length + turn_weight * turns`. Ties go to fewer turns, then to the earlier candidate; no candidate gives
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
    reference: Option<Reference<'_>>,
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
    let key = |&(len, turns, _): &(f64, usize, Vec<Cell>)| -> (bool, f64, usize) {
        if turn_weight == 0.0 {
            // fewer turns than the paper's, for at most TURN_SLACK more length
            let trade = turns < paper_turns && len <= shortest * (1.0 + TURN_SLACK) + 1e-9;
            (!trade, len, turns)
        } else {
            (false, len + turn_weight * turns as f64, turns)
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
mod tests;
