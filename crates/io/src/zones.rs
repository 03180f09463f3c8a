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

use crate::load::{Format, LoadOptions, UnknownCells, load};
use crate::raster::read_raster;
use crate::reduce::Reduced;
use crate::ros::{Occupancy, RosMapInfo, RosMode};
use crate::{LoadError, MapMeta};
use boustro_grid::{Cell, Grid};
use serde_json::Value;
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
}

impl ZoneKind {
    fn name(self) -> &'static str {
        match self {
            ZoneKind::Region => "region",
            ZoneKind::Keepout => "keep-out",
        }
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
                let marked = match kind {
                    ZoneKind::Region => fine.all(|f| self.contains(f)),
                    ZoneKind::Keepout => fine.any(|f| self.contains(f)),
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

/// Rings with more edges than this are not checked for crossing themselves (the check
/// compares every pair of edges).
const MAX_CHECKED_EDGES: usize = 5_000;

/// Local coordinates (in cells) farther than this from the map origin are refused.
const MAX_CELL_COORD: f64 = 1e9;

fn zone_err(path: &Path, message: impl Into<String>) -> LoadError {
    LoadError::Zone {
        path: path.to_path_buf(),
        line: None,
        column: None,
        message: message.into(),
    }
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
            let text = geojson_text(&bytes, path)?;
            zone_from_geojson(text, path, kind, rows, cols, meta)
        }
        Some("yaml" | "yml") => {
            let meta = meta.ok_or_else(|| no_frame(path, "ROS YAML", rows, cols))?;
            zone_from_yaml(path, kind, rows, cols, meta)
        }
        Some("png" | "pgm" | "pnm") => zone_from_image(path, kind, rows, cols),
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
    let cannot = |e: &dyn std::fmt::Display| {
        zone_err(
            path,
            format!(
                "cannot read the {} file: {e} (expected a readable zone file)",
                kind.name()
            ),
        )
    };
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

fn geojson_text<'a>(bytes: &'a [u8], path: &Path) -> Result<&'a str, LoadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let before = bytes.get(..e.valid_up_to()).unwrap_or_default();
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        LoadError::Zone {
            path: path.to_path_buf(),
            line: Some(line as u64),
            column: Some(column as u64),
            message: "the file is not UTF-8 text (expected GeoJSON)".into(),
        }
    })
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
    let value: Value = serde_json::from_str(text).map_err(|e| json_err(path, &e))?;
    let mut polygons = Vec::new();
    collect(&value, path, Level::Top, None, &mut polygons)?;
    if polygons.is_empty() {
        return Err(zone_err(
            path,
            format!(
                "the GeoJSON has no polygon (expected at least one Polygon or MultiPolygon for the {})",
                kind.name()
            ),
        ));
    }
    for p in &polygons {
        for (r, ring) in p.rings.iter().enumerate() {
            check_simple(path, p, r, ring)?;
        }
    }
    let mut out = CellMask::new(rows, cols);
    for p in &polygons {
        let rings = p
            .rings
            .iter()
            .enumerate()
            .map(|(r, ring)| {
                ring.iter()
                    .enumerate()
                    .map(|(i, &(x, y))| to_cells(path, meta, p, r, i, x, y))
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        let touched = rasterise(&rings, kind, &mut out);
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

fn json_err(path: &Path, e: &serde_json::Error) -> LoadError {
    let mut message = e.to_string();
    if let Some(i) = message.find(" at line ") {
        message.truncate(i);
    }
    let message = if message.contains("number out of range") {
        "a number is out of range (expected finite coordinates in metres)".to_string()
    } else {
        format!(
            "invalid GeoJSON: {message} (expected a GeoJSON Polygon, MultiPolygon, Feature or FeatureCollection)"
        )
    };
    LoadError::Zone {
        path: path.to_path_buf(),
        line: Some(e.line() as u64).filter(|&l| l > 0),
        column: Some(e.column() as u64).filter(|&c| c > 0),
        message,
    }
}

/// A polygon as read: closed rings in map-frame metres (consecutive repeated positions
/// removed), the first ring the outer one.
#[derive(Debug)]
struct Polygon {
    /// "polygon 2" or "polygon 2 (feature 3)".
    label: String,
    rings: Vec<Vec<(f64, f64)>>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Level {
    Top,
    Feature,
    Geometry,
}

const TYPES: &str = "a Polygon or MultiPolygon, or a Feature or FeatureCollection of them";
const EXPECTED_TYPES: &str =
    "expected a Polygon or MultiPolygon, or a Feature or FeatureCollection of them";

fn json_kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn collect(
    v: &Value,
    path: &Path,
    level: Level,
    feature: Option<usize>,
    out: &mut Vec<Polygon>,
) -> Result<(), LoadError> {
    let at = match feature {
        Some(f) => format!("feature {f}: "),
        None => String::new(),
    };
    let Value::Object(obj) = v else {
        return Err(zone_err(
            path,
            format!(
                "{at}the GeoJSON value is {} (expected an object with a \"type\": {TYPES})",
                json_kind(v),
            ),
        ));
    };
    let ty = match obj.get("type") {
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(zone_err(
                path,
                format!(
                    "{at}\"type\" is {} (expected a string: Polygon, MultiPolygon, Feature or FeatureCollection)",
                    json_kind(other)
                ),
            ));
        }
        None => {
            return Err(zone_err(
                path,
                format!("{at}the GeoJSON object has no \"type\" ({EXPECTED_TYPES})"),
            ));
        }
    };
    let label = |n: usize| match feature {
        Some(f) => format!("polygon {n} (feature {f})"),
        None => format!("polygon {n}"),
    };
    match ty {
        "Polygon" => {
            let coords = coordinates(obj, path, &at, "Polygon")?;
            let rings = polygon(coords, path, &label(out.len() + 1))?;
            out.push(Polygon {
                label: label(out.len() + 1),
                rings,
            });
        }
        "MultiPolygon" => {
            let coords = coordinates(obj, path, &at, "MultiPolygon")?;
            let Value::Array(polys) = coords else {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the MultiPolygon's coordinates are {} (expected an array of polygons, each an array of rings)",
                        json_kind(coords)
                    ),
                ));
            };
            for p in polys {
                let rings = polygon(p, path, &label(out.len() + 1))?;
                out.push(Polygon {
                    label: label(out.len() + 1),
                    rings,
                });
            }
        }
        "Feature" if level != Level::Geometry => match obj.get("geometry") {
            Some(g @ Value::Object(_)) => {
                collect(g, path, Level::Geometry, feature, out)?;
            }
            Some(Value::Null) | None => {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the Feature has no geometry (expected a Polygon or MultiPolygon geometry)"
                    ),
                ));
            }
            Some(other) => {
                return Err(zone_err(
                    path,
                    format!(
                        "{at}the Feature's geometry is {} (expected a Polygon or MultiPolygon object)",
                        json_kind(other)
                    ),
                ));
            }
        },
        "FeatureCollection" if level == Level::Top => match obj.get("features") {
            Some(Value::Array(features)) => {
                for (i, f) in features.iter().enumerate() {
                    let is_feature =
                        matches!(f.get("type"), Some(Value::String(s)) if s == "Feature");
                    if !is_feature {
                        return Err(zone_err(
                            path,
                            format!(
                                "feature {}: not a GeoJSON Feature (expected {{\"type\": \"Feature\", \"geometry\": ...}} in \"features\")",
                                i + 1
                            ),
                        ));
                    }
                    collect(f, path, Level::Feature, Some(i + 1), out)?;
                }
            }
            _ => {
                return Err(zone_err(
                    path,
                    "the FeatureCollection has no \"features\" array (expected \"features\": [ ... ])",
                ));
            }
        },
        other => {
            let inside = match level {
                Level::Top => "",
                Level::Feature => " here",
                Level::Geometry => " as a geometry",
            };
            return Err(zone_err(
                path,
                format!("{at}GeoJSON type `{other}`{inside} cannot be a zone ({EXPECTED_TYPES})"),
            ));
        }
    }
    Ok(())
}

fn coordinates<'a>(
    obj: &'a serde_json::Map<String, Value>,
    path: &Path,
    at: &str,
    ty: &str,
) -> Result<&'a Value, LoadError> {
    obj.get("coordinates").ok_or_else(|| {
        zone_err(
            path,
            format!("{at}the {ty} has no \"coordinates\" (expected \"coordinates\": [ ... ])"),
        )
    })
}

fn ring_name(label: &str, r: usize) -> String {
    if r == 0 {
        format!("the outer ring of {label}")
    } else {
        format!("hole {r} of {label}")
    }
}

fn polygon(v: &Value, path: &Path, label: &str) -> Result<Vec<Vec<(f64, f64)>>, LoadError> {
    let Value::Array(rings) = v else {
        return Err(zone_err(
            path,
            format!(
                "{label}: the coordinates are {} (expected an array of rings, each an array of [x, y] positions)",
                json_kind(v)
            ),
        ));
    };
    if rings.is_empty() {
        return Err(zone_err(
            path,
            format!("{label} has no ring (expected an outer ring of at least 4 positions)"),
        ));
    }
    rings
        .iter()
        .enumerate()
        .map(|(r, ring)| {
            let name = ring_name(label, r);
            let Value::Array(positions) = ring else {
                return Err(zone_err(
                    path,
                    format!(
                        "{name} is {} (expected an array of [x, y] positions)",
                        json_kind(ring)
                    ),
                ));
            };
            let pts = positions
                .iter()
                .enumerate()
                .map(|(i, p)| position(p, path, &name, i))
                .collect::<Result<Vec<_>, _>>()?;
            check_ring(path, &name, pts)
        })
        .collect()
}

fn position(v: &Value, path: &Path, name: &str, i: usize) -> Result<(f64, f64), LoadError> {
    let bad = |what: String| {
        zone_err(
            path,
            format!(
                "{name}: position {} {what} (expected [x, y], two finite numbers in metres)",
                i + 1
            ),
        )
    };
    let Value::Array(xs) = v else {
        return Err(bad(format!("is {}", json_kind(v))));
    };
    match xs.as_slice() {
        [x, y, ..] => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => Err(bad("is not a pair of numbers".into())),
        },
        _ => Err(bad(format!("has {} value(s)", xs.len()))),
    }
}

/// Check a ring's length, closure and coordinates; drop consecutive repeated positions.
fn check_ring(path: &Path, name: &str, pts: Vec<(f64, f64)>) -> Result<Vec<(f64, f64)>, LoadError> {
    if let Some((i, &(x, y))) = pts
        .iter()
        .enumerate()
        .find(|(_, (x, y))| !(x.is_finite() && y.is_finite()))
    {
        return Err(zone_err(
            path,
            format!(
                "{name}: position {} is ({x}, {y}) (expected finite coordinates in metres)",
                i + 1
            ),
        ));
    }
    if pts.len() < 4 {
        return Err(zone_err(
            path,
            format!(
                "{name} has {} position(s) (expected at least 4, the first repeated as the last: a closed ring, as GeoJSON requires)",
                pts.len()
            ),
        ));
    }
    let (first, last) = match (pts.first(), pts.last()) {
        (Some(&f), Some(&l)) => (f, l),
        _ => return Err(zone_err(path, format!("{name} is empty"))),
    };
    if first != last {
        return Err(zone_err(
            path,
            format!(
                "{name} is not closed: it starts at ({}, {}) and ends at ({}, {}) (expected the last position to repeat the first, as GeoJSON requires)",
                first.0, first.1, last.0, last.1
            ),
        ));
    }
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
    for p in pts {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    // out is closed (first == last) and has no repeated neighbours
    if out.len() < 4 {
        return Err(zone_err(
            path,
            format!(
                "{name} has only {} distinct corner(s) (expected at least 3 distinct corners)",
                out.len().saturating_sub(1)
            ),
        ));
    }
    Ok(out)
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

fn on_segment(a: (f64, f64), b: (f64, f64), p: (f64, f64)) -> bool {
    p.0 >= a.0.min(b.0) && p.0 <= a.0.max(b.0) && p.1 >= a.1.min(b.1) && p.1 <= a.1.max(b.1)
}

/// Where closed segments `ab` and `cd` meet, if they do (one point of it).
fn segments_meet(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> Option<(f64, f64)> {
    let (d1, d2) = (orient(a, b, c), orient(a, b, d));
    let (d3, d4) = (orient(c, d, a), orient(c, d, b));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        let t = d3 / (d3 - d4);
        return Some((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
    }
    if d1 == 0.0 && on_segment(a, b, c) {
        return Some(c);
    }
    if d2 == 0.0 && on_segment(a, b, d) {
        return Some(d);
    }
    if d3 == 0.0 && on_segment(c, d, a) {
        return Some(a);
    }
    if d4 == 0.0 && on_segment(c, d, b) {
        return Some(b);
    }
    None
}

/// A ring must not cross or touch itself: no two non-adjacent edges meet, and no two
/// adjacent edges fold back over each other. Skipped above [`MAX_CHECKED_EDGES`] edges.
fn check_simple(path: &Path, p: &Polygon, r: usize, ring: &[(f64, f64)]) -> Result<(), LoadError> {
    let n = ring.len().saturating_sub(1); // edges; ring is closed
    if n > MAX_CHECKED_EDGES {
        return Ok(());
    }
    // relative to the first corner, for precision with large map coordinates
    let (x0, y0) = ring.first().copied().unwrap_or((0.0, 0.0));
    let pts: Vec<(f64, f64)> = ring.iter().map(|&(x, y)| (x - x0, y - y0)).collect();
    let edge = |i: usize| -> ((f64, f64), (f64, f64)) {
        match (pts.get(i), pts.get(i + 1)) {
            (Some(&a), Some(&b)) => (a, b),
            _ => ((0.0, 0.0), (0.0, 0.0)),
        }
    };
    let fail = |i: usize, j: usize, at: (f64, f64), how: &str| {
        zone_err(
            path,
            format!(
                "{} crosses itself near ({:.3}, {:.3}) m: edges {} and {} {how} (expected a simple ring that does not cross or touch itself; split it into separate polygons)",
                ring_name(&p.label, r),
                at.0 + x0,
                at.1 + y0,
                i + 1,
                j + 1
            ),
        )
    };
    // adjacent edges (including the last and the first) folding back
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = edge(i);
        let (_, c) = edge(j);
        let back = (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) < 0.0;
        if orient(a, b, c) == 0.0 && back {
            return Err(fail(
                i.min(j),
                i.max(j),
                b,
                "overlap (the ring folds back on itself)",
            ));
        }
    }
    let bbox: Vec<(f64, f64, f64, f64)> = (0..n)
        .map(|i| {
            let (a, b) = edge(i);
            (a.0.min(b.0), a.0.max(b.0), a.1.min(b.1), a.1.max(b.1))
        })
        .collect();
    for i in 0..n {
        let (a, b) = edge(i);
        let bi = bbox.get(i).copied().unwrap_or_default();
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing corner
            }
            let bj = bbox.get(j).copied().unwrap_or_default();
            if bi.1 < bj.0 || bj.1 < bi.0 || bi.3 < bj.2 || bj.3 < bi.2 {
                continue;
            }
            let (c, d) = edge(j);
            if let Some(at) = segments_meet(a, b, c, d) {
                return Err(fail(i, j, at, "intersect"));
            }
        }
    }
    Ok(())
}

/// A point in the map's local axes, in cells: `u` along the columns from the map's left
/// edge, `w` up from its bottom edge.
#[derive(Clone, Copy, Debug)]
struct Pt {
    u: f64,
    w: f64,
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

/// Map-frame metres to the map's local axes in cells.
fn local_cells(meta: &MapMeta, x: f64, y: f64) -> (f64, f64) {
    let (lx, ly) = local_m(meta, x, y);
    (lx / meta.resolution_m, ly / meta.resolution_m)
}

fn to_cells(
    path: &Path,
    meta: &MapMeta,
    p: &Polygon,
    r: usize,
    i: usize,
    x: f64,
    y: f64,
) -> Result<Pt, LoadError> {
    let (u, w) = local_cells(meta, x, y);
    if !(u.abs() <= MAX_CELL_COORD && w.abs() <= MAX_CELL_COORD) {
        return Err(zone_err(
            path,
            format!(
                "{}: corner {} ({x}, {y}) is more than {MAX_CELL_COORD:e} map cells from the map's origin (expected coordinates in the map frame's metres, near the map)",
                ring_name(&p.label, r),
                i + 1
            ),
        ));
    }
    Ok(Pt {
        u: snap(u),
        w: snap(w),
    })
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

/// The first column `c` in `0..=cols` whose centre `c + 0.5` is at or right of `x`
/// (`cols` if none is).
fn first_centre_at_or_after(x: f64, cols: u32) -> u32 {
    let n = cols as i64;
    let mut c = ((x - 0.5).ceil().clamp(-1.0, n as f64 + 1.0) as i64).clamp(0, n);
    while c > 0 && (c - 1) as f64 + 0.5 >= x {
        c -= 1;
    }
    while c < n && (c as f64 + 0.5) < x {
        c += 1;
    }
    c as u32
}

/// Integer cells `floor(lo)..=ceil(hi) - 1` (those whose open unit interval meets
/// `[lo, hi]`, or holds the point `lo` if `lo == hi`), clipped to `0..n`.
fn open_cells(lo: f64, hi: f64, n: u32) -> Range<u32> {
    let top = n as f64;
    let a = lo.floor().clamp(0.0, top) as u32;
    let b = hi.ceil().clamp(0.0, top) as u32;
    a..b.max(a)
}

/// Fill the polygon of `rings` (cells, local axes) into `out`: the cells whose centres
/// are inside (even-odd), and for keep-out also the cells whose open squares an edge
/// passes through. Returns how many map cells the polygon touches (centre inside or an
/// edge through the open square, counted with repeats): 0 means it misses the map.
fn rasterise(rings: &[Vec<Pt>], kind: ZoneKind, out: &mut CellMask) -> u64 {
    let (rows, cols) = (out.rows, out.cols);
    if rows == 0 || cols == 0 {
        return 0;
    }
    let mut touched = 0u64;
    let (wlo, whi) = rings
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.w), hi.max(p.w))
        });
    // centres: row with up-index k has its centre line at w = k + 0.5
    let last = rows as i64 - 1;
    let k0 = ((wlo - 0.5).floor().clamp(-1.0, rows as f64) as i64).clamp(0, last);
    let k1 = ((whi - 0.5).ceil().clamp(-1.0, rows as f64) as i64).clamp(0, last);
    if k0 <= k1 {
        let mut crossings: Vec<Vec<f64>> = vec![Vec::new(); (k1 - k0 + 1) as usize];
        for ring in rings {
            for e in ring.windows(2) {
                let [a, b] = [e[0], e[1]];
                if a.w == b.w {
                    continue;
                }
                let (lo, hi) = (a.w.min(b.w), a.w.max(b.w));
                let ka = ((lo - 0.5).floor().clamp(-1.0, rows as f64) as i64).max(k0);
                let kb = ((hi - 0.5).ceil().clamp(-1.0, rows as f64) as i64).min(k1);
                for k in ka..=kb {
                    let v = k as f64 + 0.5;
                    if (a.w > v) != (b.w > v) {
                        let x = a.u + (v - a.w) * (b.u - a.u) / (b.w - a.w);
                        if let Some(list) = crossings.get_mut((k - k0) as usize) {
                            list.push(x);
                        }
                    }
                }
            }
        }
        for (i, xs) in crossings.iter_mut().enumerate() {
            xs.sort_by(f64::total_cmp);
            let row = (last - (k0 + i as i64)) as u32;
            for pair in xs.chunks_exact(2) {
                let c0 = first_centre_at_or_after(pair[0], cols);
                let c1 = first_centre_at_or_after(pair[1], cols);
                for c in c0..c1 {
                    out.set(Cell::new(row, c), true);
                }
                touched += (c1.max(c0) - c0) as u64;
            }
        }
    }
    // edges: the cells whose open squares (c, c+1) x (k, k+1) an edge passes through
    for ring in rings {
        for e in ring.windows(2) {
            let [a, b] = [e[0], e[1]];
            let (lo, hi) = (a.w.min(b.w), a.w.max(b.w));
            let strips = open_cells(lo, hi, rows);
            for k in strips {
                let (ua, ub) = if a.w == b.w {
                    (a.u, b.u)
                } else {
                    // the part of the edge with w in [k, k+1]
                    let at = |w: f64| {
                        if w == a.w {
                            a.u
                        } else if w == b.w {
                            b.u
                        } else {
                            a.u + (w - a.w) * (b.u - a.u) / (b.w - a.w)
                        }
                    };
                    (at((k as f64).max(lo)), at((k as f64 + 1.0).min(hi)))
                };
                let cs = open_cells(ua.min(ub), ua.max(ub), cols);
                touched += cs.len() as u64;
                if kind == ZoneKind::Keepout {
                    let row = rows - 1 - k;
                    for c in cs {
                        out.set(Cell::new(row, c), true);
                    }
                }
            }
        }
    }
    touched
}

fn zone_from_yaml(
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
    meta: &MapMeta,
) -> Result<CellMask, LoadError> {
    check_meta(path, meta)?;
    let opts = LoadOptions {
        format: Some(Format::Ros),
        // marked = occupied: unknown pixels are not marked
        unknown: UnknownCells::Free,
        ..LoadOptions::default()
    };
    let mask_map = load(path, &opts).map_err(|e| match e {
        LoadError::Io { path, source } => zone_err(
            &path,
            format!(
                "cannot read the {} file: {source} (expected a readable ROS YAML mask)",
                kind.name()
            ),
        ),
        other => other,
    })?;
    let mmeta = mask_map.meta.unwrap_or(*meta);
    let turn = angle_between(mmeta.origin[2], meta.origin[2]);
    if turn.abs() > 1e-9 {
        return Err(zone_err(
            path,
            format!(
                "the mask's frame is rotated by {:.3} degrees from the map's (origin yaw {} rad, the map's {} rad), so it cannot be resampled onto the map grid (expected a mask with the same origin yaw as the map)",
                turn.to_degrees(),
                mmeta.origin[2],
                meta.origin[2]
            ),
        ));
    }
    let grid = &mask_map.grid;
    let marked = grid.rows() as u64 * grid.cols() as u64 - grid.free_count() as u64;
    let out = resample(grid, &mmeta, meta, rows, cols, kind);
    let extents = || {
        format!(
            "the mask {} and the map {}",
            map_extent(&mmeta, grid.rows(), grid.cols()),
            map_extent(meta, rows, cols)
        )
    };
    check_marked(path, kind, marked, &out, extents)?;
    Ok(out)
}

fn check_marked(
    path: &Path,
    kind: ZoneKind,
    marked: u64,
    out: &CellMask,
    extents: impl Fn() -> String,
) -> Result<(), LoadError> {
    if out.count() > 0 {
        return Ok(());
    }
    match (kind, marked) {
        (ZoneKind::Region, 0) => Err(zone_err(
            path,
            "empty region: the mask marks no pixel (expected occupied pixels, black with `negate: 0`, where the robot should cover)",
        )),
        (ZoneKind::Region, n) => Err(zone_err(
            path,
            format!(
                "empty region: none of the mask's {n} marked pixels holds a map cell centre; {} (expected a mask over the map)",
                extents()
            ),
        )),
        (ZoneKind::Keepout, 0) => Ok(()),
        (ZoneKind::Keepout, n) => Err(zone_err(
            path,
            format!(
                "all {n} marked pixels of the keep-out mask lie outside the map; {} (expected a mask over the map)",
                extents()
            ),
        )),
    }
}

/// `a - b` in `(-pi, pi]`.
fn angle_between(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (a - b).rem_euclid(tau);
    if d > std::f64::consts::PI { d - tau } else { d }
}

/// Resample the blocked (= marked) cells of `mask` in frame `mmeta` onto the map grid of
/// `rows x cols` in frame `meta` (same yaw). Region: a map cell is marked when its centre
/// lies in a marked mask cell (half-open cells); keep-out: when its square overlaps one
/// with positive area.
fn resample(
    mask: &Grid,
    mmeta: &MapMeta,
    meta: &MapMeta,
    rows: u32,
    cols: u32,
    kind: ZoneKind,
) -> CellMask {
    let mut out = CellMask::new(rows, cols);
    let (mrows, mcols) = (mask.rows(), mask.cols());
    // the mask's origin in the map's local axes, metres
    let (dx, dy) = local_m(meta, mmeta.origin[0], mmeta.origin[1]);
    let (res, mres) = (meta.resolution_m, mmeta.resolution_m);
    match kind {
        ZoneKind::Region => {
            // mask column of each map column's centre, mask row of each map row's centre
            let lookup = |centre_m: f64, offset: f64, n: u32| -> Option<u32> {
                let i = ((centre_m - offset) / mres).floor();
                (i >= 0.0 && i < n as f64).then_some(i as u32)
            };
            let mcol: Vec<Option<u32>> = (0..cols)
                .map(|c| lookup((c as f64 + 0.5) * res, dx, mcols))
                .collect();
            for r in 0..rows {
                let up = (rows - 1 - r) as f64;
                let Some(mup) = lookup((up + 0.5) * res, dy, mrows) else {
                    continue;
                };
                let mr = mrows - 1 - mup;
                for (c, mc) in mcol.iter().enumerate() {
                    let marked = mc.is_some_and(|mc| !mask.is_free(Cell::new(mr, mc)));
                    if marked {
                        out.set(Cell::new(r, c as u32), true);
                    }
                }
            }
        }
        ZoneKind::Keepout => {
            // the map cells (open squares) each mask column and row overlaps
            let span = |i: u32, offset: f64, n: u32| -> Range<u32> {
                let lo = snap((offset + i as f64 * mres) / res);
                let hi = snap((offset + (i as f64 + 1.0) * mres) / res);
                if hi > lo { open_cells(lo, hi, n) } else { 0..0 }
            };
            let col_span: Vec<Range<u32>> = (0..mcols).map(|c| span(c, dx, cols)).collect();
            for mr in 0..mrows {
                let ups = span(mrows - 1 - mr, dy, rows);
                if ups.is_empty() {
                    continue;
                }
                for (mc, cs) in col_span.iter().enumerate() {
                    if cs.is_empty() || mask.is_free(Cell::new(mr, mc as u32)) {
                        continue;
                    }
                    for up in ups.clone() {
                        for c in cs.clone() {
                            out.set(Cell::new(rows - 1 - up, c), true);
                        }
                    }
                }
            }
        }
    }
    out
}

fn zone_from_image(
    path: &Path,
    kind: ZoneKind,
    rows: u32,
    cols: u32,
) -> Result<CellMask, LoadError> {
    let raster = read_raster(path, Grid::DEFAULT_CELL_LIMIT).map_err(|e| match e {
        LoadError::Io { path, source } => zone_err(
            &path,
            format!(
                "cannot read the {} file: {source} (expected a readable PNG or PGM mask)",
                kind.name()
            ),
        ),
        other => other,
    })?;
    if raster.width != cols || raster.height != rows {
        return Err(zone_err(
            path,
            format!(
                "the {} mask is {} x {} pixels (width x height) but the map is {cols} x {rows} cells (expected a plain image of exactly the map's size, or a ROS YAML mask with its own resolution and origin)",
                kind.name(),
                raster.width,
                raster.height
            ),
        ));
    }
    // map_server's defaults for an image without a YAML
    let info = RosMapInfo {
        image: path.to_path_buf(),
        resolution: 1.0,
        origin: [0.0; 3],
        negate: false,
        occupied_thresh: 0.65,
        free_thresh: 0.25,
        mode: RosMode::Trinary,
    };
    let cells: Vec<bool> = raster
        .pixels()
        .map(|(colour, alpha)| {
            info.classify(info.pixel_mean(colour, alpha), alpha) == Occupancy::Occupied
        })
        .collect();
    let out = CellMask::from_cells(rows, cols, cells).ok_or_else(|| {
        zone_err(
            path,
            "the decoded pixels do not match the image size (expected a complete image)",
        )
    })?;
    let marked = out.count() as u64;
    check_marked(path, kind, marked, &out, String::new)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reduce::{ReduceOptions, reduce};
    use proptest::prelude::*;
    use std::path::PathBuf;

    type Ring = Vec<(f64, f64)>;

    /// A unique folder per test, removed when dropped.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(test: &str) -> Self {
            let d = std::env::temp_dir()
                .join(format!("boustro-io-zones-{}-{test}", std::process::id()));
            let _ = std::fs::remove_dir_all(&d);
            std::fs::create_dir_all(&d).unwrap();
            TempDir(d)
        }
        fn file(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
            let p = self.0.join(name);
            std::fs::write(&p, bytes).unwrap();
            p
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn ring_json(ring: &[(f64, f64)]) -> String {
        let pts: Vec<String> = ring
            .iter()
            .map(|(x, y)| format!("[{x:?}, {y:?}]"))
            .collect();
        format!("[{}]", pts.join(", "))
    }

    fn polygon_json(rings: &[Ring]) -> String {
        let rs: Vec<String> = rings.iter().map(|r| ring_json(r)).collect();
        format!(
            r#"{{"type": "Polygon", "coordinates": [{}]}}"#,
            rs.join(", ")
        )
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Ring {
        vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
    }

    fn geo(text: &str, kind: ZoneKind, rows: u32, cols: u32, meta: &MapMeta) -> CellMask {
        zone_from_geojson(text, Path::new("z.geojson"), kind, rows, cols, meta)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    fn geo_err(text: &str, kind: ZoneKind, rows: u32, cols: u32, meta: &MapMeta) -> String {
        let e = zone_from_geojson(text, Path::new("z.geojson"), kind, rows, cols, meta)
            .expect_err("an error")
            .to_string();
        assert!(!e.contains('\n'), "one line: {e}");
        assert!(e.contains("expected"), "says what was expected: {e}");
        e
    }

    fn ascii(m: &CellMask) -> String {
        m.as_slice()
            .chunks(m.cols().max(1) as usize)
            .map(|r| {
                let mut s: String = r.iter().map(|&b| if b { '#' } else { '.' }).collect();
                s.push('\n');
                s
            })
            .collect()
    }

    /// Even-odd point in polygon (PNPOLY) over all rings.
    fn inside(rings: &[Ring], x: f64, y: f64) -> bool {
        let mut inn = false;
        for ring in rings {
            for e in ring.windows(2) {
                let ((xi, yi), (xj, yj)) = (e[0], e[1]);
                if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
                    inn = !inn;
                }
            }
        }
        inn
    }

    /// Whether the closed segment `ab` meets the open box `(x0, x1) x (y0, y1)`
    /// (Liang-Barsky with strict bounds).
    fn segment_meets_open_box(
        a: (f64, f64),
        b: (f64, f64),
        (x0, x1, y0, y1): (f64, f64, f64, f64),
    ) -> bool {
        let (mut t_in, mut t_out) = (f64::NEG_INFINITY, f64::INFINITY);
        for (p, d, lo, hi) in [(a.0, b.0 - a.0, x0, x1), (a.1, b.1 - a.1, y0, y1)] {
            if d == 0.0 {
                if !(p > lo && p < hi) {
                    return false;
                }
            } else {
                let (ta, tb) = ((lo - p) / d, (hi - p) / d);
                t_in = t_in.max(ta.min(tb));
                t_out = t_out.min(ta.max(tb));
            }
        }
        t_in < t_out && t_in < 1.0 && t_out > 0.0
    }

    /// A star-shaped (so simple) polygon around `(cx, cy)`: corners at increasing angles.
    fn star(cx: f64, cy: f64, radii: &[f64], phase: f64, jitter: &[f64]) -> Ring {
        let n = radii.len();
        let step = std::f64::consts::TAU / n as f64;
        let mut ring: Ring = radii
            .iter()
            .zip(jitter)
            .enumerate()
            .map(|(i, (&r, &j))| {
                let a = phase + (i as f64 + 0.4 * j) * step;
                (cx + r * a.cos(), cy + r * a.sin())
            })
            .collect();
        ring.push(ring[0]);
        ring
    }

    fn star_strategy(
        n: std::ops::Range<usize>,
        radius: std::ops::Range<f64>,
    ) -> impl Strategy<Value = (Vec<f64>, f64, Vec<f64>)> {
        n.prop_flat_map(move |n| {
            (
                proptest::collection::vec(radius.clone(), n),
                0.0..std::f64::consts::TAU,
                proptest::collection::vec(-1.0..1.0f64, n),
            )
        })
    }

    #[test]
    fn a_square_marks_the_cells_whose_centres_are_inside() {
        // 5 rows x 6 columns of 0.5 m from (1, 2): the square spans 1.2..3.8 columns and
        // 0.6..2.8 rows up, so the centres of columns 1-3 and rows up 1-2 (rows 3 and 2)
        let meta = MapMeta::new(0.5, [1.0, 2.0, 0.0]);
        let text = polygon_json(&[rect(1.6, 2.3, 2.9, 3.4)]);
        let region = geo(&text, ZoneKind::Region, 5, 6, &meta);
        assert_eq!(ascii(&region), "......\n......\n.###..\n.###..\n......\n");
        // keep-out: every square the square overlaps, rows up 0-2
        let keepout = geo(&text, ZoneKind::Keepout, 5, 6, &meta);
        assert_eq!(ascii(&keepout), "......\n......\n.###..\n.###..\n.###..\n");
        // a square on the cell boundaries marks exactly its cells, both ways (0.3 m on a
        // 0.1 m grid is not 3 cells in floating point, and must not spill over)
        let meta = MapMeta::new(0.1, [0.0, 0.0, 0.0]);
        let text = polygon_json(&[rect(0.1, 0.1, 0.3, 0.4)]);
        for kind in [ZoneKind::Region, ZoneKind::Keepout] {
            assert_eq!(
                ascii(&geo(&text, kind, 5, 4, &meta)),
                "....\n.##.\n.##.\n.##.\n....\n",
                "{kind:?}"
            );
        }
    }

    #[test]
    fn a_rotated_map_frame_is_undone_before_rasterising() {
        // a quarter turn: the map's columns run along +y, its rows up along -x
        let meta = MapMeta::new(1.0, [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        // local u in 0..2 (y 0..2), local w in 0..1 (x -1..0): the bottom row's first two
        let text = polygon_json(&[rect(-1.0, 0.0, 0.0, 2.0)]);
        let m = geo(&text, ZoneKind::Region, 3, 3, &meta);
        assert_eq!(ascii(&m), "...\n...\n##.\n");
        assert_eq!(geo(&text, ZoneKind::Keepout, 3, 3, &meta), m);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        /// The scanline region equals a brute-force even-odd test of every cell centre,
        /// in any map frame, with and without a hole.
        #[test]
        fn region_is_the_brute_force_centre_test(
            rows in 1u32..30, cols in 1u32..30,
            res in prop_oneof![Just(0.05), Just(0.1), Just(0.3), Just(1.0)],
            ox in -5.0..5.0f64, oy in -5.0..5.0f64,
            yaw in prop_oneof![Just(0.0), -3.2..3.2f64],
            at in (0.0..1.0f64, 0.0..1.0f64),
            outer in star_strategy(3..14, 0.5..12.0),
            hole in proptest::option::of(star_strategy(3..8, 0.05..0.3)),
        ) {
            let meta = MapMeta::new(res, [ox, oy, yaw]);
            let (cx, cy) = meta.local_to_map(at.0 * cols as f64 * res, at.1 * rows as f64 * res);
            let mut rings = vec![star(cx, cy, &outer.0.iter().map(|r| r * res).collect::<Vec<_>>(), outer.1, &outer.2)];
            if let Some((hr, hp, hj)) = hole {
                let rmin = outer.0.iter().cloned().fold(f64::INFINITY, f64::min);
                let hr: Vec<f64> = hr.iter().map(|r| r * rmin * res).collect();
                rings.push(star(cx, cy, &hr, hp, &hj));
            }
            let brute: Vec<bool> = (0..rows)
                .flat_map(|r| (0..cols).map(move |c| Cell::new(r, c)))
                .map(|c| {
                    let (x, y) = meta.cell_centre(rows, c);
                    inside(&rings, x, y)
                })
                .collect();
            match zone_from_geojson(&polygon_json(&rings), Path::new("p.geojson"), ZoneKind::Region, rows, cols, &meta) {
                Ok(m) => prop_assert_eq!(m.as_slice(), brute.as_slice()),
                Err(e) => {
                    // no centre inside; the polygon may even miss the map
                    let e = e.to_string();
                    prop_assert!(e.contains("empty region") || e.contains("wholly outside"), "{}", e);
                    prop_assert!(brute.iter().all(|&b| !b));
                }
            }
        }

        /// Keep-out marks exactly the cells whose squares overlap the polygon's interior:
        /// a superset of the region, equal to "centre inside or the boundary passes through
        /// the open square" (exact), and every square with a sampled point inside is marked.
        #[test]
        fn keepout_is_the_squares_that_overlap(
            rows in 1u32..24, cols in 1u32..24,
            res in prop_oneof![Just(0.05), Just(0.25), Just(1.0)],
            ox in -5.0..5.0f64, oy in -5.0..5.0f64,
            yaw in prop_oneof![Just(0.0), -3.2..3.2f64],
            at in (0.0..1.0f64, 0.0..1.0f64),
            outer in star_strategy(3..10, 0.3..8.0),
            hole in proptest::option::of(star_strategy(3..7, 0.1..0.4)),
        ) {
            let meta = MapMeta::new(res, [ox, oy, yaw]);
            let (cx, cy) = meta.local_to_map(at.0 * cols as f64 * res, at.1 * rows as f64 * res);
            let mut rings = vec![star(cx, cy, &outer.0.iter().map(|r| r * res).collect::<Vec<_>>(), outer.1, &outer.2)];
            if let Some((hr, hp, hj)) = hole {
                let rmin = outer.0.iter().cloned().fold(f64::INFINITY, f64::min);
                let hr: Vec<f64> = hr.iter().map(|r| r * rmin * res).collect();
                rings.push(star(cx, cy, &hr, hp, &hj));
            }
            let text = polygon_json(&rings);
            // a polygon that misses the map is an error; then nothing may overlap it
            let keepout = zone_from_geojson(&text, Path::new("p.geojson"), ZoneKind::Keepout, rows, cols, &meta)
                .map_err(|e| e.to_string());
            if let Err(e) = &keepout {
                prop_assert!(e.contains("wholly outside"), "{}", e);
            }
            let outside = keepout.is_err();
            let keepout = keepout.unwrap_or_else(|_| CellMask::new(rows, cols));
            let region = zone_from_geojson(&text, Path::new("p.geojson"), ZoneKind::Region, rows, cols, &meta)
                .unwrap_or_else(|_| CellMask::new(rows, cols));
            // the same polygon in the map's local axes, in cells, computed here
            let (s, c) = yaw.sin_cos();
            let local: Vec<Ring> = rings.iter().map(|r| r.iter().map(|&(x, y)| {
                let (dx, dy) = (x - ox, y - oy);
                ((c * dx + s * dy) / res, (-s * dx + c * dy) / res)
            }).collect()).collect();
            for r in 0..rows {
                for col in 0..cols {
                    let cell = Cell::new(r, col);
                    let k = (rows - 1 - r) as f64;
                    let u = col as f64;
                    let marked = keepout.contains(cell);
                    prop_assert!(!region.contains(cell) || marked, "region cell {} not forbidden", cell);
                    let boxed = (u, u + 1.0, k, k + 1.0);
                    let exact = inside(&local, u + 0.5, k + 0.5)
                        || local.iter().any(|ring| ring.windows(2).any(|e| segment_meets_open_box(e[0], e[1], boxed)));
                    prop_assert_eq!(marked, exact, "cell {} (polygon outside: {})", cell, outside);
                    let sampled = (0..8).any(|i| (0..8).any(|j| {
                        inside(&local, u + (i as f64 + 0.5) / 8.0, k + (j as f64 + 0.5) / 8.0)
                    }));
                    prop_assert!(!sampled || marked, "cell {} overlaps but is not marked", cell);
                }
            }
        }
    }

    /// A star polygon with its corners moved to the nearest multiple of half a cell, in a
    /// frame where every coordinate is a dyadic number: every test is then exact, and
    /// centres on edges, edges on cell boundaries and edges through cell corners happen
    /// all the time.
    fn lattice_polygon(
        rows: u32,
        cols: u32,
        meta: &MapMeta,
        at: (f64, f64),
        outer: &(Vec<f64>, f64, Vec<f64>),
    ) -> Ring {
        let (cu, cw) = (at.0 * cols as f64, at.1 * rows as f64);
        let res = meta.resolution_m;
        star(cu, cw, &outer.0, outer.1, &outer.2)
            .into_iter()
            .map(|(u, w)| {
                let (u, w) = ((u * 2.0).round() / 2.0, (w * 2.0).round() / 2.0);
                (meta.origin[0] + u * res, meta.origin[1] + w * res)
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// On the half-cell lattice the region is still exactly the even-odd centre test
        /// (a centre on a left edge is in, on a right edge out, as PNPOLY decides).
        #[test]
        fn lattice_region_is_the_brute_force_centre_test(
            rows in 1u32..16, cols in 1u32..16,
            res in prop_oneof![Just(0.25), Just(0.5), Just(1.0), Just(2.0)],
            ox in (-8i32..8).prop_map(|v| v as f64 * 0.25),
            oy in (-8i32..8).prop_map(|v| v as f64 * 0.25),
            at in (0.0..1.0f64, 0.0..1.0f64),
            outer in star_strategy(3..9, 1.0..7.0),
        ) {
            let meta = MapMeta::new(res, [ox, oy, 0.0]);
            let rings = vec![lattice_polygon(rows, cols, &meta, at, &outer)];
            let got = zone_from_geojson(&polygon_json(&rings), Path::new("l.geojson"), ZoneKind::Region, rows, cols, &meta);
            let got = match got {
                Ok(m) => m,
                Err(e) => {
                    let e = e.to_string();
                    // rounding the corners may make a ring invalid or leave no centre
                    prop_assume!(!(e.contains("crosses itself") || e.contains("distinct corner")));
                    prop_assert!(e.contains("empty region") || e.contains("wholly outside"), "{}", e);
                    CellMask::new(rows, cols)
                }
            };
            for r in 0..rows {
                for c in 0..cols {
                    let (x, y) = meta.cell_centre(rows, Cell::new(r, c));
                    prop_assert_eq!(got.contains(Cell::new(r, c)), inside(&rings, x, y), "cell {},{}", r, c);
                }
            }
        }

        /// On the half-cell lattice keep-out is exactly "centre inside or the boundary
        /// through the open square": an edge along a cell boundary or through a corner
        /// does not mark the cell beside it.
        #[test]
        fn lattice_keepout_is_the_squares_that_overlap(
            rows in 1u32..16, cols in 1u32..16,
            res in prop_oneof![Just(0.25), Just(0.5), Just(1.0)],
            ox in (-8i32..8).prop_map(|v| v as f64 * 0.25),
            oy in (-8i32..8).prop_map(|v| v as f64 * 0.25),
            at in (0.0..1.0f64, 0.0..1.0f64),
            outer in star_strategy(3..9, 1.0..7.0),
        ) {
            let meta = MapMeta::new(res, [ox, oy, 0.0]);
            let rings = vec![lattice_polygon(rows, cols, &meta, at, &outer)];
            let got = zone_from_geojson(&polygon_json(&rings), Path::new("l.geojson"), ZoneKind::Keepout, rows, cols, &meta);
            let got = match got {
                Ok(m) => m,
                Err(e) => {
                    let e = e.to_string();
                    prop_assume!(!(e.contains("crosses itself") || e.contains("distinct corner")));
                    // then no cell may overlap it (checked below)
                    prop_assert!(e.contains("wholly outside"), "{}", e);
                    CellMask::new(rows, cols)
                }
            };
            let local: Vec<Ring> = rings.iter().map(|r| r.iter().map(|&(x, y)| ((x - ox) / res, (y - oy) / res)).collect()).collect();
            for r in 0..rows {
                for c in 0..cols {
                    let (u, k) = (c as f64, (rows - 1 - r) as f64);
                    let exact = inside(&local, u + 0.5, k + 0.5)
                        || local.iter().any(|ring| ring.windows(2).any(|e| segment_meets_open_box(e[0], e[1], (u, u + 1.0, k, k + 1.0))));
                    prop_assert_eq!(got.contains(Cell::new(r, c)), exact, "cell {},{}", r, c);
                    let sampled = (0..8).any(|i| (0..8).any(|j| {
                        inside(&local, u + (i as f64 + 0.5) / 8.0, k + (j as f64 + 0.5) / 8.0)
                    }));
                    prop_assert!(!sampled || exact, "cell {},{} overlaps", r, c);
                }
            }
        }
    }

    #[test]
    fn holes_are_not_in_the_region() {
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        // a hole on the cell boundaries: out of both the region and the keep-out
        let text = polygon_json(&[rect(0.0, 0.0, 6.0, 6.0), rect(2.0, 2.0, 4.0, 4.0)]);
        let want = "######\n######\n##..##\n##..##\n######\n######\n";
        assert_eq!(ascii(&geo(&text, ZoneKind::Region, 6, 6, &meta)), want);
        assert_eq!(ascii(&geo(&text, ZoneKind::Keepout, 6, 6, &meta)), want);
        // a hole from 1.2 to 4.8: its centres 1.5..4.5 are out of the region, but only
        // the squares wholly inside it are out of the keep-out
        let text = polygon_json(&[rect(0.0, 0.0, 6.0, 6.0), rect(1.2, 1.2, 4.8, 4.8)]);
        assert_eq!(
            ascii(&geo(&text, ZoneKind::Region, 6, 6, &meta)),
            "######\n#....#\n#....#\n#....#\n#....#\n######\n"
        );
        assert_eq!(ascii(&geo(&text, ZoneKind::Keepout, 6, 6, &meta)), want);
    }

    #[test]
    fn multipolygons_features_and_collections_are_accepted() {
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        let (a, b) = (rect(0.0, 0.0, 2.0, 2.0), rect(1.0, 1.0, 4.0, 3.0));
        let (pa, pb) = (
            polygon_json(std::slice::from_ref(&a)),
            polygon_json(std::slice::from_ref(&b)),
        );
        let multi = format!(
            r#"{{"type": "MultiPolygon", "coordinates": [[{}], [{}]]}}"#,
            ring_json(&a),
            ring_json(&b)
        );
        let feature = |g: &str| {
            format!(r#"{{"type": "Feature", "properties": {{"name": "x"}}, "geometry": {g}}}"#)
        };
        let collection = format!(
            r#"{{"type": "FeatureCollection", "features": [{}, {}]}}"#,
            feature(&pa),
            feature(&pb)
        );
        // overlapping polygons are united (the overlap is not cancelled by even-odd)
        let want = "....\n.###\n####\n##..\n";
        for text in [&multi, &collection, &feature(&multi)] {
            assert_eq!(
                ascii(&geo(text, ZoneKind::Region, 4, 4, &meta)),
                want,
                "{text}"
            );
        }
        assert_eq!(
            ascii(&geo(&feature(&pa), ZoneKind::Region, 4, 4, &meta)),
            "....\n....\n##..\n##..\n"
        );
        // a collection with one feature to keep out, a third coordinate (altitude) ignored
        let with_z = r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry":
            {"type": "Polygon", "coordinates": [[[3, 3, 9], [4, 3, 9], [4, 4, 9], [3, 4, 9], [3, 3, 9]]]}}]}"#;
        assert_eq!(
            ascii(&geo(with_z, ZoneKind::Keepout, 4, 4, &meta)),
            "...#\n....\n....\n....\n"
        );
    }

    fn pgm(rows: u32, cols: u32, pixel: impl Fn(usize) -> u8) -> Vec<u8> {
        let mut bytes = format!("P5\n# zone\n{cols} {rows}\n255\n").into_bytes();
        bytes.extend((0..rows as usize * cols as usize).map(pixel));
        bytes
    }

    fn yaml(image: &str, res: f64, origin: [f64; 3], negate: u8) -> String {
        format!(
            "image: {image}\nresolution: {res}\norigin: [{}, {}, {}]\nnegate: {negate}\noccupied_thresh: 0.65\nfree_thresh: 0.25\n",
            origin[0], origin[1], origin[2]
        )
    }

    #[test]
    fn a_mask_drawn_from_a_polygon_by_centres_gives_the_same_region() {
        let d = TempDir::new("drawn");
        for yaw in [0.0, 0.4] {
            let meta = MapMeta::new(0.1, [-1.3, 0.7, yaw]);
            let (rows, cols) = (20, 30);
            let (cx, cy) = meta.local_to_map(1.4, 1.1);
            let radii = [0.9, 0.4, 1.2, 0.7, 1.0, 0.3, 0.8, 1.3, 0.6];
            let ring = star(
                cx,
                cy,
                &radii,
                0.3,
                &[0.1, -0.3, 0.5, 0.0, 0.2, -0.6, 0.4, 0.9, -0.2],
            );
            let text = polygon_json(&[ring]);
            let want = geo(&text, ZoneKind::Region, rows, cols, &meta);
            assert!(want.count() > 100 && want.count() < 600, "{}", want.count());
            let cells = want.as_slice().to_vec();
            let black = |i: usize| if cells[i] { 0 } else { 254 };
            d.file("region.pgm", pgm(rows, cols, black));
            let y = d.file("region.yaml", yaml("region.pgm", 0.1, meta.origin, 0));
            assert_eq!(
                load_zone(&y, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
                want
            );
            // the same geometry resampled for keep-out changes nothing either
            assert_eq!(
                load_zone(&y, ZoneKind::Keepout, rows, cols, Some(&meta)).unwrap(),
                want
            );
            // negate: 1 marks the white pixels, as map_server would call them occupied
            d.file("white.pgm", pgm(rows, cols, |i| 255 - black(i)));
            let y = d.file("white.yaml", yaml("white.pgm", 0.1, meta.origin, 1));
            assert_eq!(
                load_zone(&y, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
                want
            );
            // a plain image of the map's size, PGM or PNG, with or without a frame
            let p = d.file("plain.pgm", pgm(rows, cols, black));
            assert_eq!(
                load_zone(&p, ZoneKind::Region, rows, cols, None).unwrap(),
                want
            );
            assert_eq!(
                load_zone(&p, ZoneKind::Region, rows, cols, Some(&meta)).unwrap(),
                want
            );
            let img = image::GrayImage::from_fn(cols, rows, |c, r| {
                image::Luma([black((r * cols + c) as usize)])
            });
            let png = d.0.join("plain.png");
            img.save(&png).unwrap();
            assert_eq!(
                load_zone(&png, ZoneKind::Region, rows, cols, None).unwrap(),
                want
            );
        }
    }

    #[test]
    fn plain_images_use_map_servers_default_threshold() {
        let d = TempDir::new("threshold");
        // p = (255 - v) / 255 > 0.65 means v < 89.25: 89 is marked, 90 is not; 205 (unknown
        // in a map) is not marked
        let p = d.file("t.pgm", b"P2\n4 1\n255\n89 90 205 0\n");
        let m = load_zone(&p, ZoneKind::Keepout, 1, 4, None).unwrap();
        assert_eq!(m.as_slice(), &[true, false, false, true]);
    }

    #[test]
    fn a_coarser_shifted_keepout_mask_is_resampled_conservatively() {
        let d = TempDir::new("coarse");
        // the map: 4 x 4 cells of 1 m from (0, 0). The mask: 2 x 2 cells of 2 m from
        // (0.5, 1), marked bottom-left (x 0.5..2.5, y 1..3) and top-right (x 2.5..4.5,
        // y 3..5).
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        d.file("k.pgm", b"P2\n2 2\n255\n254 0\n0 254\n");
        let y = d.file("k.yaml", yaml("k.pgm", 2.0, [0.5, 1.0, 0.0], 0));
        let keepout = load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta)).unwrap();
        // bottom-left overlaps columns 0-2 (0.5..2.5) and rows up 1-2 (1..3, not row up 0
        // or 3, which only touch it); top-right columns 2-3 and row up 3
        assert_eq!(ascii(&keepout), "..##\n###.\n###.\n....\n");
        // as a region, by centres: bottom-left holds the centres 0.5, 1.5 (columns) and
        // 1.5, 2.5 (up); top-right 2.5, 3.5 and 3.5
        let region = load_zone(&y, ZoneKind::Region, 4, 4, Some(&meta)).unwrap();
        assert_eq!(ascii(&region), "..##\n##..\n##..\n....\n");
        // a mask 0.25 m finer than the map, one marked pixel at x 1.75..2, y 0.5..0.75:
        // forbids the one map cell it lies in, and no region cell has its centre there
        let mut px = vec![254u8; 16 * 16];
        px[(15 - 2) * 16 + 7] = 0;
        let mut bytes = b"P5\n16 16\n255\n".to_vec();
        bytes.extend(px);
        d.file("f.pgm", bytes);
        let y = d.file("f.yaml", yaml("f.pgm", 0.25, [0.0, 0.0, 0.0], 0));
        assert_eq!(
            ascii(&load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta)).unwrap()),
            "....\n....\n....\n.#..\n"
        );
        let e = load_zone(&y, ZoneKind::Region, 4, 4, Some(&meta))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("empty region") && e.contains("1 marked pixels"),
            "{e}"
        );
        // an equal non-zero yaw is fine: the same mask in a map turned by 0.5 rad
        let turned = MapMeta::new(1.0, [0.0, 0.0, 0.5]);
        let (ox, oy) = turned.local_to_map(0.5, 1.0);
        let y = d.file("t.yaml", yaml("k.pgm", 2.0, [ox, oy, 0.5], 0));
        assert_eq!(
            load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&turned)).unwrap(),
            keepout
        );
    }

    #[test]
    fn planned_cells_need_all_fine_cells_for_the_region_and_any_for_keepout() {
        let grid = Grid::from_ascii("....\n....\n....\n....").unwrap();
        let r = reduce(
            &grid,
            None,
            &ReduceOptions {
                tool_cells: 2,
                ..Default::default()
            },
        )
        .unwrap();
        // blocks: top-left all 4 marked, top-right 1, bottom-left none, bottom-right 3
        let fine = CellMask::from_cells(
            4,
            4,
            "##.#|##..|..##|...#"
                .chars()
                .filter(|&c| c != '|')
                .map(|c| c == '#')
                .collect(),
        )
        .unwrap();
        assert_eq!(ascii(&fine.on_planned(ZoneKind::Region, &r)), "#.\n..\n");
        assert_eq!(ascii(&fine.on_planned(ZoneKind::Keepout, &r)), "##\n.#\n");
        // 3 x 3 fine with k = 2: the top planned row holds fine row 0 only (aligned to the
        // bottom edge), so two marked fine cells fill the top-left planned cell
        let grid = Grid::from_ascii("...\n...\n...").unwrap();
        let r = reduce(
            &grid,
            None,
            &ReduceOptions {
                tool_cells: 2,
                ..Default::default()
            },
        )
        .unwrap();
        let fine = CellMask::from_cells(
            3,
            3,
            vec![true, true, false, true, false, false, false, false, false],
        )
        .unwrap();
        assert_eq!(ascii(&fine.on_planned(ZoneKind::Region, &r)), "#.\n..\n");
        assert_eq!(ascii(&fine.on_planned(ZoneKind::Keepout, &r)), "#.\n#.\n");
        // k = 1 is the identity for both
        let r = reduce(&grid, None, &ReduceOptions::default()).unwrap();
        assert_eq!(fine.on_planned(ZoneKind::Region, &r), fine);
        assert_eq!(fine.on_planned(ZoneKind::Keepout, &r), fine);
    }

    #[test]
    fn every_bad_geojson_is_a_one_line_error() {
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        let g = |t: &str| geo_err(t, ZoneKind::Region, 4, 4, &meta);
        let poly = |coords: &str| format!(r#"{{"type": "Polygon", "coordinates": [{coords}]}}"#);
        // syntax, with line and column
        let e = g("{\n  \"type\": \"Polygon\",\n  \"coordinates\": [[[0, 0],, [1, 1]]]\n}");
        assert!(
            e.starts_with("z.geojson:3:") && e.contains("invalid GeoJSON"),
            "{e}"
        );
        let e = g("");
        assert!(e.contains("invalid GeoJSON"), "{e}");
        // the wrong type
        for (t, word) in [
            (r#"{"type": "Point", "coordinates": [1, 2]}"#, "`Point`"),
            (
                r#"{"type": "LineString", "coordinates": [[1, 2], [3, 4]]}"#,
                "`LineString`",
            ),
            (
                r#"{"type": "GeometryCollection", "geometries": []}"#,
                "`GeometryCollection`",
            ),
            (
                r#"{"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}"#,
                "`Point`",
            ),
            (r#"{"type": "Feature", "geometry": null}"#, "no geometry"),
            (
                r#"{"type": "FeatureCollection", "features": [{"type": "Polygon", "coordinates": []}]}"#,
                "feature 1: not a GeoJSON Feature",
            ),
            (r#"{"type": "FeatureCollection"}"#, "no \"features\""),
            (
                r#"{"type": "FeatureCollection", "features": []}"#,
                "no polygon",
            ),
            (r#"{"coordinates": []}"#, "no \"type\""),
            (r#"[1, 2]"#, "is an array"),
            (r#"{"type": 3}"#, "\"type\" is a number"),
            (r#"{"type": "Polygon"}"#, "no \"coordinates\""),
            (r#"{"type": "Polygon", "coordinates": []}"#, "has no ring"),
            (
                r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [1, 1], [0, 0]]]}"#,
                "position 2 is not a pair of numbers",
            ),
            (
                r#"{"type": "Polygon", "coordinates": [[[0, 0], [1], [1, 1], [0, 0]]]}"#,
                "position 2 has 1 value",
            ),
        ] {
            let e = g(t);
            assert!(e.contains(word), "{t}: {e}");
        }
        // rings: too short, not closed, degenerate
        let e = g(&poly("[[0, 0], [1, 0], [0, 0]]"));
        assert!(
            e.contains("the outer ring of polygon 1 has 3 position(s)") && e.contains("at least 4"),
            "{e}"
        );
        let e = g(&poly("[[0, 0], [3, 0], [3, 3], [0, 3]]"));
        assert!(
            e.contains("is not closed") && e.contains("ends at (0, 3)"),
            "{e}"
        );
        let e = g(&poly("[[0, 0], [3, 0], [3, 0], [0, 0]]"));
        assert!(e.contains("distinct corner"), "{e}");
        // non-finite: JSON cannot write them, an overflowing number is out of range
        let e = g(&poly("[[0, 0], [1e999, 0], [3, 3], [0, 0]]"));
        assert!(e.contains("finite") && e.starts_with("z.geojson:1:"), "{e}");
        let e = check_ring(
            Path::new("z.geojson"),
            "hole 1 of polygon 1",
            vec![(0.0, 0.0), (f64::NAN, 1.0), (1.0, 1.0), (0.0, 0.0)],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("position 2 is (NaN, 1)") && e.contains("finite"),
            "{e}"
        );
        // far too far away
        let e = g(&poly("[[0, 0], [1e300, 0], [3, 3], [0, 0]]"));
        assert!(e.contains("map cells from the map's origin"), "{e}");
        // self-intersection: a bow tie, a ring touching itself, a ring folding back
        let e = g(&poly("[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]"));
        assert!(
            e.contains("the outer ring of polygon 1 crosses itself near (2.000, 2.000) m")
                && e.contains("edges 1 and 3 intersect"),
            "{e}"
        );
        let ok_outer = "[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]";
        let e = g(&poly(&format!(
            "{ok_outer}, [[1, 1], [3, 1], [2, 2], [3, 3], [1, 3], [2, 2], [1, 1]]"
        )));
        assert!(
            e.contains("hole 1 of polygon 1 crosses itself near (2.000, 2.000) m"),
            "{e}"
        );
        let e = g(&poly("[[0, 0], [4, 0], [2, 0], [2, 3], [0, 0]]"));
        assert!(
            e.contains("crosses itself near (4.000, 0.000) m") && e.contains("overlap"),
            "{e}"
        );
        // the second polygon of a multipolygon in a feature is named
        let e = g(&format!(
            r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "geometry": {{"type": "Polygon", "coordinates": [{ok_outer}]}}}},
            {{"type": "Feature", "geometry": {{"type": "MultiPolygon", "coordinates": [[{ok_outer}], [[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]]]}}}}]}}"#
        ));
        assert!(
            e.contains("the outer ring of polygon 3 (feature 2) crosses itself"),
            "{e}"
        );
        // wholly outside the map, for both kinds
        let far = poly("[[10, 10], [12, 10], [12, 12], [10, 10]]");
        for kind in [ZoneKind::Region, ZoneKind::Keepout] {
            let e = geo_err(&far, kind, 4, 4, &meta);
            assert!(
                e.contains("polygon 1 lies wholly outside the map")
                    && e.contains("x 10.000..12.000 m")
                    && e.contains("the map spans x 0.000..4.000 m, y 0.000..4.000 m")
                    && e.contains("not longitude and latitude"),
                "{e}"
            );
        }
        // touching the map only along its edge is outside too
        let e = g(&poly("[[4, 0], [5, 0], [5, 4], [4, 4], [4, 0]]"));
        assert!(e.contains("wholly outside"), "{e}");
        // inside a cell but around no centre: an empty region, a one-cell keep-out
        let tiny = poly("[[1.1, 1.1], [1.3, 1.1], [1.3, 1.3], [1.1, 1.1]]");
        let e = g(&tiny);
        assert!(
            e.contains("empty region") && e.contains("no map cell centre"),
            "{e}"
        );
        assert_eq!(geo(&tiny, ZoneKind::Keepout, 4, 4, &meta).count(), 1);
        // a map frame that cannot work
        let bad = MapMeta::new(0.0, [0.0; 3]);
        let e = geo_err(&poly(ok_outer), ZoneKind::Region, 4, 4, &bad);
        assert!(e.contains("resolution 0"), "{e}");
    }

    #[test]
    fn self_crossing_is_checked_up_to_5000_edges() {
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        // a bow tie with many corners along its first edge
        let bow_tie = |n: usize| {
            let mut ring: Ring = (0..n)
                .map(|i| (4.0 * i as f64 / n as f64, 4.0 * i as f64 / n as f64))
                .collect();
            ring.extend([(4.0, 4.0), (4.0, 0.0), (0.0, 4.0), (0.0, 0.0)]);
            polygon_json(&[ring])
        };
        let small = bow_tie(4_997); // 5 000 edges
        assert!(geo_err(&small, ZoneKind::Keepout, 4, 4, &meta).contains("crosses itself"));
        let big = bow_tie(4_998); // 5 001 edges: not checked
        assert!(geo(&big, ZoneKind::Keepout, 4, 4, &meta).count() > 0);
    }

    #[test]
    fn every_bad_zone_file_is_a_one_line_error() {
        let d = TempDir::new("files");
        let meta = MapMeta::new(1.0, [0.0, 0.0, 0.0]);
        let err = |p: &Path, kind: ZoneKind, meta: Option<&MapMeta>| {
            let e = load_zone(p, kind, 4, 4, meta).unwrap_err().to_string();
            assert!(!e.contains('\n') && e.contains("expected"), "{e}");
            assert!(
                e.starts_with(&p.display().to_string()),
                "names the file: {e}"
            );
            e
        };
        // unreadable, each format
        for name in ["missing.geojson", "missing.yaml", "missing.pgm"] {
            let e = err(&d.0.join(name), ZoneKind::Keepout, Some(&meta));
            assert!(e.contains("cannot read the keep-out file"), "{e}");
        }
        let e = err(&d.file("zone.txt", "x"), ZoneKind::Region, Some(&meta));
        assert!(e.contains("unknown region file format"), "{e}");
        // GeoJSON (and a YAML mask) on a map without a frame
        let g = d.file("r.geojson", polygon_json(&[rect(0.0, 0.0, 1.0, 1.0)]));
        let e = err(&g, ZoneKind::Region, None);
        assert!(
            e.contains("a GeoJSON zone needs a map with a frame")
                && e.contains("mask of the map's size, 4 x 4 pixels"),
            "{e}"
        );
        let e = err(
            &d.file("m.yaml", yaml("m.pgm", 1.0, [0.0; 3], 0)),
            ZoneKind::Keepout,
            None,
        );
        assert!(
            e.contains("a ROS YAML zone needs a map with a frame"),
            "{e}"
        );
        // not UTF-8, with position
        let e = err(
            &d.file("bin.geojson", b"{\"type\": \"\xff\"}"),
            ZoneKind::Region,
            Some(&meta),
        );
        assert!(e.contains(":1:") && e.contains("not UTF-8"), "{e}");
        // a plain image of the wrong size, and an undecodable one
        let p = d.file("small.pgm", pgm(2, 3, |_| 0));
        let e = err(&p, ZoneKind::Keepout, Some(&meta));
        assert!(
            e.contains("is 3 x 2 pixels (width x height) but the map is 4 x 4 cells"),
            "{e}"
        );
        let e = err(
            &d.file("junk.png", b"not an image"),
            ZoneKind::Keepout,
            None,
        );
        assert!(e.contains("PNG"), "{e}");
        // an empty region: no marked pixel (plain and YAML); an empty keep-out is fine
        let white = d.file("white.pgm", pgm(4, 4, |_| 254));
        let e = err(&white, ZoneKind::Region, None);
        assert!(e.contains("empty region: the mask marks no pixel"), "{e}");
        assert_eq!(
            load_zone(&white, ZoneKind::Keepout, 4, 4, None)
                .unwrap()
                .count(),
            0
        );
        let y = d.file("white.yaml", yaml("white.pgm", 1.0, [0.0; 3], 0));
        let e = err(&y, ZoneKind::Region, Some(&meta));
        assert!(e.contains("empty region"), "{e}");
        // a YAML mask wholly beside the map
        d.file("black.pgm", pgm(4, 4, |_| 0));
        let y = d.file("beside.yaml", yaml("black.pgm", 1.0, [4.0, 0.0, 0.0], 0));
        let e = err(&y, ZoneKind::Keepout, Some(&meta));
        assert!(
            e.contains("all 16 marked pixels of the keep-out mask lie outside the map")
                && e.contains("the mask spans x 4.000..8.000 m"),
            "{e}"
        );
        let e = err(&y, ZoneKind::Region, Some(&meta));
        assert!(
            e.contains("empty region: none of the mask's 16 marked pixels"),
            "{e}"
        );
        // a rotated mask
        let y = d.file("rot.yaml", yaml("black.pgm", 1.0, [0.0, 0.0, 0.1], 0));
        let e = err(&y, ZoneKind::Keepout, Some(&meta));
        assert!(
            e.contains("rotated by 5.730 degrees") && e.contains("cannot be resampled"),
            "{e}"
        );
        // a full turn is no rotation
        let y = d.file(
            "turn.yaml",
            yaml("black.pgm", 1.0, [0.0, 0.0, std::f64::consts::TAU], 0),
        );
        assert_eq!(
            load_zone(&y, ZoneKind::Keepout, 4, 4, Some(&meta))
                .unwrap()
                .count(),
            16
        );
        // a bad YAML mask is reported by the map reader (same messages as for maps)
        let y = d.file("bad.yaml", "image: black.pgm\nresolution: -1\n");
        let e = err(&y, ZoneKind::Keepout, Some(&meta));
        assert!(e.contains("`resolution` is -1"), "{e}");
        let y = d.file("noimg.yaml", yaml("none.pgm", 1.0, [0.0; 3], 0));
        let e = err(&y, ZoneKind::Keepout, Some(&meta));
        assert!(e.contains("named by `image:`"), "{e}");
        // GeoJSON errors through the file reader name the file
        let e = err(
            &d.file("bad.json", "{\"type\": \"Point\"}"),
            ZoneKind::Keepout,
            Some(&meta),
        );
        assert!(e.contains("`Point`"), "{e}");
    }

    #[test]
    fn a_large_map_is_rasterised_quickly() {
        // 2000 x 2000 cells of 0.05 m, a 100-corner star polygon over most of it
        let meta = MapMeta::new(0.05, [-50.0, -50.0, 0.0]);
        let radii: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 48.0 } else { 30.0 })
            .collect();
        let text = polygon_json(&[star(0.0, 0.0, &radii, 0.0, &[0.0; 100])]);
        let t = std::time::Instant::now();
        let region = geo(&text, ZoneKind::Region, 2000, 2000, &meta);
        let keepout = geo(&text, ZoneKind::Keepout, 2000, 2000, &meta);
        let took = t.elapsed();
        // the star's area (50 triangles of two sides 48 and 30 m) in cells
        let area = 100.0 * 0.5 * 48.0 * 30.0 * (std::f64::consts::TAU / 100.0).sin() / 0.0025;
        let n = region.count() as f64;
        assert!((n - area).abs() < 0.001 * area, "{n} vs {area}");
        assert!(keepout.count() > region.count());
        assert!(took.as_secs_f64() < 1.0, "took {took:?}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Arbitrary text is an error or a mask, never a panic.
        #[test]
        fn arbitrary_text_never_panics(text in ".{0,200}", bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
            let meta = MapMeta::new(0.5, [0.0, 0.0, 0.0]);
            for t in [text.as_str(), &String::from_utf8_lossy(&bytes)] {
                for kind in [ZoneKind::Region, ZoneKind::Keepout] {
                    let _ = zone_from_geojson(t, Path::new("f.geojson"), kind, 5, 7, &meta);
                }
            }
        }

        /// GeoJSON-shaped input with wild numbers and shapes is an error or a mask.
        #[test]
        fn wild_polygons_never_panic(
            rings in proptest::collection::vec(
                proptest::collection::vec(
                    (prop_oneof![-1e12..1e12f64, -5.0..5.0f64, Just(0.0), Just(1e300), Just(-1e300), Just(2.5)],
                     prop_oneof![-1e12..1e12f64, -5.0..5.0f64, Just(0.0), Just(-1e300), Just(2.5)]),
                    0..9),
                0..4),
            close in any::<bool>(),
            wrap in 0u8..4,
            rows in 0u32..6, cols in 0u32..6,
            yaw in -7.0..7.0f64,
        ) {
            let rings: Vec<Ring> = rings.into_iter().map(|mut r| {
                if close && !r.is_empty() { r.push(r[0]); }
                r
            }).collect();
            let p = polygon_json(&rings);
            let text = match wrap {
                0 => p,
                1 => format!(r#"{{"type": "Feature", "geometry": {p}}}"#),
                2 => format!(r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "geometry": {p}}}]}}"#),
                _ => format!(r#"{{"type": "MultiPolygon", "coordinates": [{}]}}"#, &p[33..p.len() - 1]),
            };
            let meta = MapMeta::new(0.5, [1.0, -1.0, yaw]);
            for kind in [ZoneKind::Region, ZoneKind::Keepout] {
                if let Ok(m) = zone_from_geojson(&text, Path::new("w.geojson"), kind, rows, cols, &meta) {
                    prop_assert_eq!(m.as_slice().len(), (rows * cols) as usize);
                }
            }
        }
    }
}
