//! Zone files: a region to cover, or keep-out areas, as cell masks on the map grid and on
//! the planned (reduced) grid.
//!
//! A zone file is read onto the *fine* map grid ([`load_zone`]) and then moved to the
//! planned grid of tool-size blocks ([`CellMask::on_planned`]). What a cell's membership
//! means depends on the [`ZoneKind`]:
//!
//! | | fine map cell | planned (coarse) cell |
//! |---|---|---|
//! | [`ZoneKind::Region`] (area to cover) | GeoJSON: its centre is inside a polygon (even-odd, so holes are out); raster: its centre lies in a marked mask cell | **all** its fine cells are in the region |
//! | [`ZoneKind::Keepout`] (forbidden) | GeoJSON: its square overlaps a polygon's interior with positive area; raster: its square overlaps a marked mask cell with positive area | **any** of its fine cells is forbidden |
//! | [`ZoneKind::Covered`] (done, for resuming) | as for a region; the mask may mark nothing | **all** its fine cells are covered |
//!
//! The formats, chosen by the file's extension:
//! - **GeoJSON** (`.geojson`, `.json`): a `Polygon` or `MultiPolygon`, or a `Feature` or
//!   `FeatureCollection` of them, in map-frame metres (not longitude and latitude), holes
//!   allowed. Rings must be closed (the first position repeated as the last), have at
//!   least 4 positions, finite coordinates, and not cross themselves (two non-adjacent
//!   edges meeting, or two adjacent edges folding back over each other). The crossing
//!   check compares every pair of edges (with a bounding-box test first), so it is done
//!   for rings of up to 5 000 edges and skipped above that. Several polygons are united;
//!   the rings of one polygon combine by the even-odd rule. A polygon that touches no map
//!   cell is an error (usually metres in the wrong frame, or longitude and latitude).
//! - **ROS YAML mask** (`.yaml`, `.yml`): an OccupancyGrid YAML and image, read by the
//!   same parser and classifier as a map ([`crate::ros`]), so the thresholds, `negate`
//!   and `mode` behave as in map_server; its own `resolution` and `origin` place it.
//!   It is resampled onto the map grid by geometry (any resolution and origin; the
//!   origin yaw must equal the map's, since a rotated mask cannot be resampled cell for
//!   cell).
//! - **Plain image** (`.png`, `.pgm`, `.pnm`) of exactly the map's size, one pixel per
//!   map cell; map_server's default arithmetic applies: occupancy
//!   `p = (255 - mean) / 255` of the channel mean (alpha averaged in, as map_server does
//!   in trinary mode), marked if `p > 0.65` (so grey 89 is marked, 90 is not).
//!
//! In every raster mask the **marked** cells are those a map would call occupied (black
//! with `negate: 0`), as in Nav2's keep-out filter masks; free and unknown pixels are not
//! marked. A region that marks no map cell is an error; a keep-out mask may be empty,
//! but not one whose marked cells all miss the map.
//!
//! Rasterising is per row: the centres inside a polygon come from the crossings of each
//! edge with the rows' centre lines (so the cost is the number of crossings plus the
//! cells filled), and for keep-out each edge is walked over the cells whose open squares
//! it passes through. Together these give "square overlaps the interior": a square meets
//! the interior with positive area exactly when its centre is inside or the boundary
//! passes through its open square. An edge lying exactly on a cell boundary line marks
//! neither neighbour by itself (only the cells on the inside, through their centres);
//! vertices within 1e-9 cell of a cell boundary line are snapped onto it first, so that
//! a polygon drawn on the cell boundaries in metres (0.3 m on a 0.1 m grid, which is
//! 2.9999999999999996 cells in floating point) encloses exactly its cells. Otherwise the
//! tests are exact up to the floating-point rounding of an edge's crossings with the
//! cell lines, which can only matter for an edge passing within about 1e-15 cell of a
//! cell corner (a keep-out overlap of that order of area, marked or not).
//!
//! ```
//! use boustro_io::zones::{zone_from_geojson, ZoneKind};
//! use boustro_io::MapMeta;
//! use std::path::Path;
//! // a 4 x 4 map of 1 m cells; a triangle over its lower-left part
//! let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
//! let text = r#"{"type": "Polygon", "coordinates": [[[0, 0], [3, 0], [0, 3], [0, 0]]]}"#;
//! let region = zone_from_geojson(text, Path::new("t.geojson"), ZoneKind::Region, 4, 4, &meta).unwrap();
//! let keepout = zone_from_geojson(text, Path::new("t.geojson"), ZoneKind::Keepout, 4, 4, &meta).unwrap();
//! // centres strictly below the diagonal x + y = 3: 2 + 1 cells (the centres on it, such
//! // as (2.5, 0.5), fall on the outside by the half-open rule of the even-odd test)
//! assert_eq!(region.count(), 3);
//! // squares overlapping the interior: 3 + 2 + 1 cells; the diagonal also touches the
//! // corners of the cells beyond it, which have no area inside
//! assert_eq!(keepout.count(), 6);
//! let rows = |m: &boustro_io::zones::CellMask| -> Vec<String> {
//!     m.as_slice().chunks(4).map(|r| r.iter().map(|&b| if b { '#' } else { '.' }).collect()).collect()
//! };
//! assert_eq!(rows(&region), ["....", "....", "#...", "##.."]);
//! assert_eq!(rows(&keepout), ["....", "#...", "##..", "###."]);
//! // the slanted edge of a bigger triangle passes through the open squares of the
//! // cells it crosses, so they are forbidden too
//! let bigger = r#"{"type": "Polygon", "coordinates": [[[0, 0], [3.5, 0], [0, 3.5], [0, 0]]]}"#;
//! let keepout = zone_from_geojson(bigger, Path::new("t.geojson"), ZoneKind::Keepout, 4, 4, &meta).unwrap();
//! assert_eq!(rows(&keepout), ["#...", "##..", "###.", "####"]);
//! ```

// One file a stage: `geojson.rs` reads GeoJSON into checked polygons, `rasterise.rs`
// puts them onto the map grid, `raster.rs` reads and resamples ROS YAML and image masks;
// this file holds the mask type, the entry points and the helpers the stages share.
mod geojson;
mod raster;
mod rasterise;

use crate::reduce::Reduced;
use crate::{LoadError, MapMeta};
use boustro_grid::Cell;
use std::ops::Range;
use std::path::Path;

/// What a zone file marks.
///
/// ```
/// use boustro_io::zones::ZoneKind;
/// assert_ne!(ZoneKind::Region, ZoneKind::Keepout);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoneKind {
    /// The area to cover: a planned cell belongs to it when all its fine cells do.
    Region,
    /// Forbidden areas: a planned cell is forbidden when any of its fine cells is.
    Keepout,
    /// Cells already covered (`boustro resume --covered`): a planned cell counts as
    /// covered when all its fine cells are, as for a region, but the mask may mark
    /// nothing (nothing covered yet).
    Covered,
}

impl ZoneKind {
    fn name(self) -> &'static str {
        match self {
            ZoneKind::Region => "region",
            ZoneKind::Keepout => "keep-out",
            ZoneKind::Covered => "covered",
        }
    }

    /// Whether a planned cell is marked only when all its fine cells are (else: when
    /// any is).
    fn whole(self) -> bool {
        self != ZoneKind::Keepout
    }
}

/// A set of cells of a `rows x cols` grid, row-major (row 0 at the top, as in
/// [`boustro_grid::Grid`]).
///
/// ```
/// use boustro_io::zones::CellMask;
/// use boustro_grid::Cell;
/// let mut m = CellMask::new(2, 3);
/// m.set(Cell::new(1, 2), true);
/// assert_eq!(m.as_slice(), &[false, false, false, false, false, true]);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CellMask {
    rows: u32,
    cols: u32,
    cells: Vec<bool>,
}

impl CellMask {
    /// A mask of `rows x cols` cells with nothing marked.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// let m = CellMask::new(3, 4);
    /// assert_eq!((m.rows(), m.cols(), m.count()), (3, 4, 0));
    /// ```
    pub fn new(rows: u32, cols: u32) -> Self {
        CellMask {
            rows,
            cols,
            cells: vec![false; rows as usize * cols as usize],
        }
    }

    /// A mask from its cells, row-major; `None` unless there are `rows * cols` of them.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// use boustro_grid::Cell;
    /// let m = CellMask::from_cells(1, 2, vec![false, true]).unwrap();
    /// assert!(m.contains(Cell::new(0, 1)));
    /// assert!(CellMask::from_cells(2, 2, vec![true]).is_none());
    /// ```
    pub fn from_cells(rows: u32, cols: u32, cells: Vec<bool>) -> Option<Self> {
        let n = (rows as u64).checked_mul(cols as u64)?;
        (cells.len() as u64 == n).then_some(CellMask { rows, cols, cells })
    }

    /// Rows of the grid.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// assert_eq!(CellMask::new(5, 2).rows(), 5);
    /// ```
    pub fn rows(&self) -> u32 {
        self.rows
    }

    /// Columns of the grid.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// assert_eq!(CellMask::new(5, 2).cols(), 2);
    /// ```
    pub fn cols(&self) -> u32 {
        self.cols
    }

    fn index(&self, c: Cell) -> Option<usize> {
        (c.row < self.rows && c.col < self.cols)
            .then(|| c.row as usize * self.cols as usize + c.col as usize)
    }

    /// Whether `c` is marked; `false` for a cell outside the grid.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// use boustro_grid::Cell;
    /// let m = CellMask::from_cells(1, 1, vec![true]).unwrap();
    /// assert!(m.contains(Cell::new(0, 0)));
    /// assert!(!m.contains(Cell::new(0, 1)));
    /// ```
    pub fn contains(&self, c: Cell) -> bool {
        self.index(c)
            .and_then(|i| self.cells.get(i))
            .copied()
            .unwrap_or(false)
    }

    /// Mark (`true`) or unmark `c`; a cell outside the grid is ignored.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// use boustro_grid::Cell;
    /// let mut m = CellMask::new(2, 2);
    /// m.set(Cell::new(0, 1), true);
    /// m.set(Cell::new(7, 7), true); // outside: nothing happens
    /// assert_eq!(m.count(), 1);
    /// m.set(Cell::new(0, 1), false);
    /// assert_eq!(m.count(), 0);
    /// ```
    pub fn set(&mut self, c: Cell, v: bool) {
        if let Some(x) = self.index(c).and_then(|i| self.cells.get_mut(i)) {
            *x = v;
        }
    }

    /// The number of marked cells.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// assert_eq!(CellMask::from_cells(1, 3, vec![true, false, true]).unwrap().count(), 2);
    /// ```
    pub fn count(&self) -> usize {
        self.cells.iter().filter(|&&b| b).count()
    }

    /// The cells, row-major.
    ///
    /// ```
    /// use boustro_io::zones::CellMask;
    /// assert_eq!(CellMask::new(1, 2).as_slice(), &[false, false]);
    /// ```
    pub fn as_slice(&self) -> &[bool] {
        &self.cells
    }

    /// The mask on the planned grid of `reduced`: for [`ZoneKind::Region`] a planned cell
    /// is marked when all the fine cells of its block ([`Reduced::fine_block`], clipped
    /// to the map) are marked; for [`ZoneKind::Keepout`] when any is. `self` is a mask
    /// of the fine map (`reduced.fine_rows x reduced.fine_cols`); fine cells outside it
    /// count as unmarked.
    ///
    /// ```
    /// use boustro_io::zones::{CellMask, ZoneKind};
    /// use boustro_io::reduce::{reduce, ReduceOptions};
    /// use boustro_grid::{Cell, Grid};
    /// let grid = Grid::from_ascii("....\n....").unwrap();
    /// let r = reduce(&grid, None, &ReduceOptions { tool_cells: 2, ..Default::default() }).unwrap();
    /// // the left block fully marked, the right one in one fine cell
    /// let fine = CellMask::from_cells(2, 4, vec![true, true, false, true,
    ///                                            true, true, false, false]).unwrap();
    /// assert_eq!(fine.on_planned(ZoneKind::Region, &r).as_slice(), &[true, false]);
    /// assert_eq!(fine.on_planned(ZoneKind::Keepout, &r).as_slice(), &[true, true]);
    /// ```
    pub fn on_planned(&self, kind: ZoneKind, reduced: &Reduced) -> CellMask {
        self.on_blocks(kind, reduced.grid.rows(), reduced.grid.cols(), |c| {
            reduced.fine_block(c)
        })
    }

    /// The mask on a grid of `rows x cols` blocks, block `c` being the fine cells
    /// `block(c) = (row range, column range)` of `self`, by the same rule as
    /// [`CellMask::on_planned`] (for callers without a [`Reduced`]). A block without
    /// fine cells is never marked.
    ///
    /// ```
    /// use boustro_io::zones::{CellMask, ZoneKind};
    /// let fine = CellMask::from_cells(2, 2, vec![true, false, false, true]).unwrap();
    /// // one block per cell (k = 1) is the identity
    /// let same = fine.on_blocks(ZoneKind::Region, 2, 2, |c| (c.row..c.row + 1, c.col..c.col + 1));
    /// assert_eq!(same, fine);
    /// // one block of everything
    /// let all = |_| (0..2, 0..2);
    /// assert_eq!(fine.on_blocks(ZoneKind::Region, 1, 1, all).count(), 0);
    /// assert_eq!(fine.on_blocks(ZoneKind::Keepout, 1, 1, all).count(), 1);
    /// ```
    pub fn on_blocks(
        &self,
        kind: ZoneKind,
        rows: u32,
        cols: u32,
        block: impl Fn(Cell) -> (Range<u32>, Range<u32>),
    ) -> CellMask {
        let mut out = CellMask::new(rows, cols);
        for r in 0..rows {
            for c in 0..cols {
                let cell = Cell::new(r, c);
                let (rr, cc) = block(cell);
                if rr.is_empty() || cc.is_empty() {
                    continue;
                }
                let mut fine = rr.flat_map(|fr| cc.clone().map(move |fc| Cell::new(fr, fc)));
                let marked = if kind.whole() {
                    fine.all(|f| self.contains(f))
                } else {
                    fine.any(|f| self.contains(f))
                };
                if marked {
                    out.set(cell, true);
                }
            }
        }
        out
    }
}

/// The largest zone file read (a GeoJSON zone is usually a few kilobytes).
const MAX_ZONE_BYTES: u64 = 64 << 20;

fn zone_err(path: &Path, message: impl Into<String>) -> LoadError {
    LoadError::Zone {
        path: path.to_path_buf(),
        line: None,
        column: None,
        message: message.into(),
    }
}

/// "cannot read the region file: {e} (expected a readable {what})", naming `path`.
fn cannot_read(path: &Path, kind: ZoneKind, e: &dyn std::fmt::Display, what: &str) -> LoadError {
    zone_err(
        path,
        format!(
            "cannot read the {} file: {e} (expected a readable {what})",
            kind.name()
        ),
    )
}

const EXPECTED_FORMATS: &str = "a GeoJSON file (.geojson, .json), a ROS YAML mask (.yaml, .yml) or a PNG/PGM mask of the map's size (.png, .pgm)";

/// Read a zone file onto the fine map grid of `rows x cols` cells with frame `meta`
/// (`None` for a map without one, such as a plain image). The format is chosen by
/// extension: `.geojson`/`.json` GeoJSON (needs `meta`), `.yaml`/`.yml` a ROS mask (needs
/// `meta`), `.png`/`.pgm`/`.pnm` an image of exactly `cols x rows` pixels. See the
/// [module docs](self) for what is marked.
///
/// ```
/// use boustro_io::zones::{load_zone, ZoneKind};
/// use boustro_io::MapMeta;
/// use boustro_grid::Cell;
/// let dir = std::env::temp_dir().join(format!("boustro-io-zone-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// // a plain 3 x 2 mask: black (0) is marked, white (255) is not
/// std::fs::write(dir.join("keepout.pgm"), b"P2\n3 2\n255\n0 255 255\n255 255 0\n").unwrap();
/// let m = load_zone(&dir.join("keepout.pgm"), ZoneKind::Keepout, 2, 3, None).unwrap();
/// assert!(m.contains(Cell::new(0, 0)) && m.contains(Cell::new(1, 2)) && m.count() == 2);
/// // an image of another size is an error naming both sizes
/// let e = load_zone(&dir.join("keepout.pgm"), ZoneKind::Keepout, 4, 4, None).unwrap_err();
/// assert!(e.to_string().contains("3 x 2") && e.to_string().contains("4 x 4"));
/// // GeoJSON needs a map frame
/// std::fs::write(dir.join("r.geojson"), r#"{"type": "Polygon", "coordinates": []}"#).unwrap();
/// let e = load_zone(&dir.join("r.geojson"), ZoneKind::Region, 2, 3, None).unwrap_err();
/// assert!(e.to_string().contains("needs a map with a frame"));
/// let meta = MapMeta::new(0.5, [0.0, 0.0, 0.0]);
/// std::fs::write(dir.join("r.geojson"),
///     r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 0.5], [0, 0.5], [0, 0]]]}"#).unwrap();
/// let m = load_zone(&dir.join("r.geojson"), ZoneKind::Region, 2, 3, Some(&meta)).unwrap();
/// assert_eq!(m.as_slice(), &[false, false, false, true, true, false]);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn load_zone(
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
    meta: Option<&MapMeta>,
) -> Result<CellMask, LoadError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("geojson" | "json") => {
            let meta = meta.ok_or_else(|| no_frame(path, "GeoJSON", rows, cols))?;
            let bytes = read_zone_bytes(path, kind)?;
            let text = geojson::geojson_text(&bytes, path)?;
            zone_from_geojson(text, path, kind, rows, cols, meta)
        }
        Some("yaml" | "yml") => {
            let meta = meta.ok_or_else(|| no_frame(path, "ROS YAML", rows, cols))?;
            raster::zone_from_yaml(path, kind, rows, cols, meta)
        }
        Some("png" | "pgm" | "pnm") => raster::zone_from_image(path, kind, rows, cols),
        _ => Err(zone_err(
            path,
            format!(
                "unknown {} file format (expected {EXPECTED_FORMATS}, chosen by extension)",
                kind.name()
            ),
        )),
    }
}

fn no_frame(path: &Path, what: &str, rows: u32, cols: u32) -> LoadError {
    zone_err(
        path,
        format!(
            "a {what} zone needs a map with a frame (a ROS YAML map with resolution and origin), and this map has none (expected a PNG/PGM mask of the map's size, {cols} x {rows} pixels, instead)"
        ),
    )
}

fn read_zone_bytes(path: &Path, kind: ZoneKind) -> Result<Vec<u8>, LoadError> {
    let cannot = |e: &dyn std::fmt::Display| cannot_read(path, kind, e, "zone file");
    let len = std::fs::metadata(path).map_err(|e| cannot(&e))?.len();
    if len > MAX_ZONE_BYTES {
        return Err(zone_err(
            path,
            format!(
                "{len} bytes is too large for a zone file (expected at most {MAX_ZONE_BYTES} bytes)"
            ),
        ));
    }
    std::fs::read(path).map_err(|e| cannot(&e))
}

/// A zone from GeoJSON text, as [`load_zone`] reads a `.geojson` file; `path` names it in
/// errors. `rows x cols` and `meta` are the fine map's.
///
/// ```
/// use boustro_io::zones::{zone_from_geojson, ZoneKind};
/// use boustro_io::MapMeta;
/// use std::path::Path;
/// let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
/// // a 3 x 3 square with a 1 x 1 hole in the middle, on a 3 x 3 map
/// let text = r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
///   "coordinates": [[[0,0],[3,0],[3,3],[0,3],[0,0]], [[1,1],[2,1],[2,2],[1,2],[1,1]]]}}"#;
/// let m = zone_from_geojson(text, Path::new("z.geojson"), ZoneKind::Region, 3, 3, &meta).unwrap();
/// assert_eq!(m.count(), 8);
/// let e = zone_from_geojson(r#"{"type": "Point", "coordinates": [1, 2]}"#,
///     Path::new("z.geojson"), ZoneKind::Region, 3, 3, &meta).unwrap_err();
/// assert!(e.to_string().starts_with("z.geojson: GeoJSON type `Point`"));
/// let e = zone_from_geojson("{\"type\": \n", Path::new("z.geojson"), ZoneKind::Region, 3, 3, &meta)
///     .unwrap_err();
/// assert!(e.to_string().starts_with("z.geojson:2:"), "{e}");
/// ```
pub fn zone_from_geojson(
    text: &str,
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
    meta: &MapMeta,
) -> Result<CellMask, LoadError> {
    check_meta(path, meta)?;
    let polygons = geojson::read_polygons(text, path, kind)?;
    let mut out = CellMask::new(rows, cols);
    for p in &polygons {
        let rings = rasterise::polygon_cells(path, meta, p)?;
        let touched = rasterise::rasterise(&rings, kind, &mut out);
        if touched == 0 {
            let (x0, x1, y0, y1) = bounds(p.rings.iter().flatten().copied());
            return Err(zone_err(
                path,
                format!(
                    "{} lies wholly outside the map: it spans x {x0:.3}..{x1:.3} m, y {y0:.3}..{y1:.3} m, and the map {} (expected coordinates in the map frame's metres, not longitude and latitude)",
                    p.label,
                    map_extent(meta, rows, cols)
                ),
            ));
        }
    }
    if kind == ZoneKind::Region && out.count() == 0 {
        return Err(zone_err(
            path,
            "empty region: the polygons contain no map cell centre (expected a region that encloses the centre of at least one map cell)",
        ));
    }
    Ok(out)
}

fn check_meta(path: &Path, meta: &MapMeta) -> Result<(), LoadError> {
    let res = meta.resolution_m;
    if !(res.is_finite() && res > 0.0 && meta.origin.iter().all(|v| v.is_finite())) {
        return Err(zone_err(
            path,
            format!(
                "the map's frame has resolution {res} and origin {:?} (expected a resolution greater than 0 and a finite origin)",
                meta.origin
            ),
        ));
    }
    Ok(())
}

/// Snap a coordinate within 1e-9 cell (relative, for large values) of an integer to it.
fn snap(v: f64) -> f64 {
    let r = v.round();
    if (v - r).abs() <= 1e-9 * r.abs().max(1.0) {
        r
    } else {
        v
    }
}

/// Map-frame metres to the map's local axes (from the origin along the grid), metres.
fn local_m(meta: &MapMeta, x: f64, y: f64) -> (f64, f64) {
    let [ox, oy, yaw] = meta.origin;
    let (dx, dy) = (x - ox, y - oy);
    if yaw == 0.0 {
        (dx, dy)
    } else {
        let (s, c) = yaw.sin_cos();
        (c * dx + s * dy, -s * dx + c * dy)
    }
}

fn bounds(pts: impl Iterator<Item = (f64, f64)>) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in pts {
        b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
    }
    b
}

/// "spans x a..b m, y c..d m" of a `rows x cols` grid in the frame `meta`.
fn map_extent(meta: &MapMeta, rows: u32, cols: u32) -> String {
    let (w, h) = (
        cols as f64 * meta.resolution_m,
        rows as f64 * meta.resolution_m,
    );
    let corners = [(0.0, 0.0), (w, 0.0), (0.0, h), (w, h)].map(|(x, y)| meta.local_to_map(x, y));
    let (x0, x1, y0, y1) = bounds(corners.into_iter());
    format!("spans x {x0:.3}..{x1:.3} m, y {y0:.3}..{y1:.3} m")
}

/// Integer cells `floor(lo)..=ceil(hi) - 1` (those whose open unit interval meets
/// `[lo, hi]`, or holds the point `lo` if `lo == hi`), clipped to `0..n`.
fn open_cells(lo: f64, hi: f64, n: u32) -> Range<u32> {
    let top = n as f64;
    let a = lo.floor().clamp(0.0, top) as u32;
    let b = hi.ceil().clamp(0.0, top) as u32;
    a..b.max(a)
}

#[cfg(test)]
mod tests;
