//! PNG pictures of plans, drawn pixel by pixel with the `image` crate (no fonts).

use crate::output::{ZoneShade, zone_runs};
use crate::plan::Plan;
use boustro_grid::path::{LegKind, TransitionKind};
use boustro_grid::{Cell, Grid};
use image::{ImageFormat, Rgb, RgbImage};
use std::io::Cursor;

/// Drawing options for [`plan_png`].
#[derive(Clone, Debug, PartialEq)]
pub struct PngOptions {
    /// Pixels per cell; `None` picks one that makes the longer side about
    /// [`PngOptions::target_px`] pixels (at least 1, at most 32 per cell).
    pub cell_px: Option<u32>,
    /// The size aimed at when `cell_px` is `None`.
    pub target_px: u32,
    /// Draw only the bounding box of the free cells plus one cell around it (SLAM maps
    /// are mostly unknown space around a small scanned area).
    pub crop: bool,
}

impl Default for PngOptions {
    fn default() -> Self {
        PngOptions {
            cell_px: None,
            target_px: 800,
            crop: true,
        }
    }
}

const FREE: Rgb<u8> = Rgb([255, 255, 255]);
const UNREACHABLE: Rgb<u8> = Rgb([214, 214, 214]);
const OBSTACLE: Rgb<u8> = Rgb([64, 64, 64]);
const GRID_LINE: Rgb<u8> = Rgb([232, 232, 232]);
const KEPT_OUT: Rgb<u8> = Rgb([244, 170, 170]);
const OUTSIDE_REGION: Rgb<u8> = Rgb([238, 232, 205]);
const SWEEP: Rgb<u8> = Rgb([0, 139, 139]);
const START: Rgb<u8> = Rgb([44, 160, 44]);
const END: Rgb<u8> = Rgb([31, 119, 180]);

fn transition_colour(kind: TransitionKind) -> Rgb<u8> {
    match kind {
        TransitionKind::AStar | TransitionKind::Shortest => Rgb([214, 39, 40]),
        TransitionKind::Direct => Rgb([255, 127, 14]),
        TransitionKind::Adjacent => Rgb([90, 90, 90]),
        TransitionKind::Straight => Rgb([192, 0, 192]),
    }
}

/// Draw a plan as PNG bytes: free cells white, obstacles dark grey, free cells the start
/// cannot reach light grey, keep-out cells light red, free cells not to cover (outside
/// the region, or covered before a resume) beige, sweeps teal lines, transitions red (A*), orange (direct),
/// grey (adjacent) or magenta (straight), the start a green square and the end a blue one.
/// Small maps (or small free areas, with [`PngOptions::crop`]) are scaled up, with faint
/// cell borders from 6 pixels per cell; on large maps one cell is one pixel and the path
/// is drawn one pixel wide over it.
///
/// ```
/// use boustro::{plan, output::{plan_png, PngOptions}, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("....\n.##.\n....").unwrap();
/// let p = plan(&g, Cell::new(2, 0), "paper", &PlanOptions::default()).unwrap();
/// let png = plan_png(&g, &p, &PngOptions { cell_px: Some(10), crop: false, ..Default::default() }).unwrap();
/// assert_eq!(&png[..4], b"\x89PNG");
/// let img = image::load_from_memory(&png).unwrap();
/// assert_eq!((img.width(), img.height()), (40, 30));
/// ```
pub fn plan_png(grid: &Grid, plan: &Plan, opts: &PngOptions) -> image::ImageResult<Vec<u8>> {
    let img = render(grid, plan, opts);
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, ImageFormat::Png)?;
    Ok(out.into_inner())
}

fn render(grid: &Grid, plan: &Plan, opts: &PngOptions) -> RgbImage {
    // the drawn window of cells: [r0, r1) x [c0, c1)
    let (mut r0, mut c0, mut r1, mut c1) = (0, 0, grid.rows().max(1), grid.cols().max(1));
    if opts.crop && grid.free_count() > 0 {
        let (mut lo_r, mut lo_c, mut hi_r, mut hi_c) = (u32::MAX, u32::MAX, 0, 0);
        for c in grid.free_cells() {
            lo_r = lo_r.min(c.row);
            lo_c = lo_c.min(c.col);
            hi_r = hi_r.max(c.row);
            hi_c = hi_c.max(c.col);
        }
        r0 = lo_r.saturating_sub(1);
        c0 = lo_c.saturating_sub(1);
        r1 = (hi_r + 2).min(grid.rows());
        c1 = (hi_c + 2).min(grid.cols());
    }
    let (rows, cols) = (r1 - r0, c1 - c0);
    let px = opts
        .cell_px
        .unwrap_or_else(|| opts.target_px / rows.max(cols))
        .clamp(1, 32);
    let (w, h) = (cols * px, rows * px);
    let inside = |c: Cell| c.row >= r0 && c.row < r1 && c.col >= c0 && c.col < c1;
    let mut img = RgbImage::from_pixel(w, h, OBSTACLE);
    let mut reachable = vec![true; grid.len()];
    for c in &plan.unreachable {
        if grid.contains(*c)
            && let Some(r) = reachable.get_mut(grid.index(*c))
        {
            *r = false;
        }
    }
    let mut shade: Vec<Option<ZoneShade>> = Vec::new();
    for (r, a, b, z) in zone_runs(grid, plan) {
        if shade.is_empty() {
            shade = vec![None; grid.len()];
        }
        for c in a..b {
            shade[grid.index(Cell::new(r, c))] = Some(z);
        }
    }
    for c in grid.free_cells() {
        // free cells are inside the window by construction; guard anyway
        if !inside(c) {
            continue;
        }
        let (x, y) = ((c.col - c0) * px, (c.row - r0) * px);
        let colour = if reachable.get(grid.index(c)).copied().unwrap_or(true) {
            FREE
        } else {
            UNREACHABLE
        };
        let colour = match shade.get(grid.index(c)) {
            Some(Some(ZoneShade::KeptOut)) => KEPT_OUT,
            Some(Some(ZoneShade::OutsideRegion)) => OUTSIDE_REGION,
            _ => colour,
        };
        fill_rect(&mut img, x, y, px, px, colour);
        if px >= 6 {
            // faint borders on the right and bottom edges of free cells
            fill_rect(&mut img, x + px - 1, y, 1, px, GRID_LINE);
            fill_rect(&mut img, x, y + px - 1, px, 1, GRID_LINE);
        }
    }
    let centre = |c: Cell| -> (f64, f64) {
        (
            (c.col as f64 - c0 as f64 + 0.5) * px as f64,
            (c.row as f64 - r0 as f64 + 0.5) * px as f64,
        )
    };
    let width = (px / 4).max(1);
    // sweeps first, transitions over them
    for pass in 0..2 {
        for leg in &plan.path.legs {
            let colour = match (leg.kind, pass) {
                (LegKind::Sweep { .. }, 0) => SWEEP,
                (LegKind::Transition { kind }, 1) => transition_colour(kind),
                _ => continue,
            };
            let cells = plan.path.leg_cells(leg);
            for pair in cells.windows(2) {
                let (a, b) = (centre(pair[0]), centre(pair[1]));
                draw_line(&mut img, a, b, width, colour);
            }
        }
    }
    let marker = (px / 2).max(3);
    let mut square = |c: Cell, colour: Rgb<u8>| {
        let (x, y) = centre(c);
        let half = marker as f64 / 2.0;
        fill_rect_f(&mut img, x - half, y - half, marker, colour);
    };
    square(plan.path.start, START);
    square(plan.path.end(), END);
    img
}

pub(super) fn fill_rect(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32, colour: Rgb<u8>) {
    let (iw, ih) = img.dimensions();
    for yy in y..(y.saturating_add(h)).min(ih) {
        for xx in x..(x.saturating_add(w)).min(iw) {
            img.put_pixel(xx, yy, colour);
        }
    }
}

pub(super) fn fill_rect_f(img: &mut RgbImage, x: f64, y: f64, size: u32, colour: Rgb<u8>) {
    // negative corners clip at the image edge
    let (x, y) = (x.round(), y.round());
    let (x0, y0) = (x.max(0.0) as u32, y.max(0.0) as u32);
    let w = (size as f64 + x.min(0.0)).max(0.0) as u32;
    let h = (size as f64 + y.min(0.0)).max(0.0) as u32;
    fill_rect(img, x0, y0, w, h, colour);
}

/// A line of `width` pixels from `a` to `b` (pixel coordinates), by stamping squares
/// at every half pixel along it.
pub(super) fn draw_line(
    img: &mut RgbImage,
    a: (f64, f64),
    b: (f64, f64),
    width: u32,
    colour: Rgb<u8>,
) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let steps = (dx.abs().max(dy.abs()) * 2.0).ceil().max(1.0) as u32;
    let half = width as f64 / 2.0;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let (x, y) = (a.0 + dx * t - half, a.1 + dy * t - half);
        fill_rect_f(img, x, y, width, colour);
    }
}
