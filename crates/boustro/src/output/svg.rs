//! SVG pictures of plans in the style of the paper's figures.

use crate::plan::Plan;
use boustro_grid::path::{LegKind, TransitionKind};
use boustro_grid::{Cell, Grid};
use std::fmt::Write as _;

/// Drawing options.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// Pixels per cell; `None` picks one that makes the picture about 800 pixels wide.
    pub cell_px: Option<f64>,
    /// A title drawn above the map.
    pub title: Option<String>,
    /// Label segments with their ids (when cells are at least 10 pixels).
    pub labels: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            cell_px: None,
            title: None,
            labels: true,
        }
    }
}

fn segment_fill(id: u32) -> String {
    let hue = (id as f64 * 137.507_764) % 360.0;
    format!("hsl({hue:.1},60%,82%)")
}

/// Draw a plan: obstacles grey, segments coloured and labelled with their ids, sweeps
/// dashed, A* transitions red, direct transitions orange, straight (colliding-capable)
/// transitions magenta, the start a green circle and the end a blue square.
///
/// ```
/// use boustro::{plan, output::{plan_svg, SvgOptions}, Cell, Grid, PlanOptions};
/// let g = Grid::from_ascii("...\n.#.").unwrap();
/// let p = plan(&g, Cell::new(1, 0), "paper", &PlanOptions::default()).unwrap();
/// let svg = plan_svg(&g, &p, &SvgOptions::default());
/// assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
/// ```
pub fn plan_svg(grid: &Grid, plan: &Plan, opts: &SvgOptions) -> String {
    let (rows, cols) = (grid.rows() as f64, grid.cols() as f64);
    let px = opts
        .cell_px
        .unwrap_or_else(|| (800.0 / rows.max(cols).max(1.0)).clamp(1.0, 48.0));
    let top = if opts.title.is_some() { 28.0 } else { 0.0 };
    let legend = 26.0;
    let (w, h) = (cols * px, rows * px + top + legend);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="{w:.1}" height="{h:.1}" fill="white"/>"#);
    if let Some(title) = &opts.title {
        let _ = writeln!(
            s,
            r#"<text x="4" y="19" font-size="16">{}</text>"#,
            escape(title)
        );
    }
    let _ = writeln!(s, r#"<g transform="translate(0,{top:.1})">"#);
    svg_cells(&mut s, grid, plan, px);
    if px >= 8.0 {
        svg_grid_lines(&mut s, grid, px, w);
    }
    svg_legs(&mut s, plan, px);
    if opts.labels && px >= 10.0 {
        svg_labels(&mut s, plan, px);
    }
    svg_ends(&mut s, plan, px);
    let _ = writeln!(s, "</g>");
    svg_legend(&mut s, plan, top + rows * px + 18.0);
    s.push_str("</svg>\n");
    s
}

/// The centre of a cell in pixels.
fn centre(c: Cell, px: f64) -> (f64, f64) {
    ((c.col as f64 + 0.5) * px, (c.row as f64 + 0.5) * px)
}

/// The map: segments as coloured bars (unreachable ones pale), obstacles grey, then the
/// zones' cells.
fn svg_cells(s: &mut String, grid: &Grid, plan: &Plan, px: f64) {
    // segments as coloured bars
    for seg in plan.segments.iter() {
        let unreachable = plan.unreachable_segments.binary_search(&seg.id).is_ok();
        let fill = if unreachable {
            "#f4f4f4".to_string()
        } else {
            segment_fill(seg.id)
        };
        let _ = writeln!(
            s,
            r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{fill}"/>"#,
            seg.start as f64 * px,
            seg.row as f64 * px,
            seg.len() as f64 * px,
            px
        );
    }
    // obstacles
    for r in 0..grid.rows() {
        let mut c = 0;
        while c < grid.cols() {
            if grid.is_free(Cell::new(r, c)) {
                c += 1;
                continue;
            }
            let c0 = c;
            while c < grid.cols() && !grid.is_free(Cell::new(r, c)) {
                c += 1;
            }
            let _ = writeln!(
                s,
                r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#8c8c8c"/>"##,
                c0 as f64 * px,
                r as f64 * px,
                (c - c0) as f64 * px,
                px
            );
        }
    }
    // zones: keep-out cells light red, free cells outside the region beige
    for (r, a, b, z) in crate::output::zone_runs(grid, plan) {
        let fill = match z {
            crate::output::ZoneShade::KeptOut => "#f4aaaa",
            crate::output::ZoneShade::OutsideRegion => "#eee8cd",
        };
        let _ = writeln!(
            s,
            r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{fill}"/>"#,
            a as f64 * px,
            r as f64 * px,
            (b - a) as f64 * px,
            px
        );
    }
}

/// White grid lines over the cells (for small maps).
fn svg_grid_lines(s: &mut String, grid: &Grid, px: f64, w: f64) {
    let rows = grid.rows() as f64;
    let _ = write!(s, r##"<g stroke="#ffffff" stroke-width="0.6">"##);
    for r in 0..=grid.rows() {
        let _ = write!(
            s,
            r#"<line x1="0" y1="{0:.2}" x2="{w:.2}" y2="{0:.2}"/>"#,
            r as f64 * px
        );
    }
    for c in 0..=grid.cols() {
        let _ = write!(
            s,
            r#"<line x1="{0:.2}" y1="0" x2="{0:.2}" y2="{1:.2}"/>"#,
            c as f64 * px,
            rows * px
        );
    }
    let _ = writeln!(s, "</g>");
}

/// The walk, leg by leg: sweeps dashed, transitions solid in the colour of their kind.
fn svg_legs(s: &mut String, plan: &Plan, px: f64) {
    let centre = |c: Cell| centre(c, px);
    let stroke = (px / 8.0).clamp(0.4, 3.0);
    for leg in &plan.path.legs {
        let cells = plan.path.leg_cells(leg);
        if cells.len() < 2 {
            continue;
        }
        let points: Vec<String> = cells
            .iter()
            .map(|&c| {
                let (x, y) = centre(c);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let style = match leg.kind {
            LegKind::Sweep { .. } => format!(
                r##"stroke="#008b8b" stroke-width="{stroke:.2}" stroke-dasharray="{:.2},{:.2}""##,
                stroke * 3.0,
                stroke * 2.0
            ),
            LegKind::Transition { kind } => {
                let colour = match kind {
                    TransitionKind::AStar => "#d62728",
                    TransitionKind::Direct => "#ff7f0e",
                    TransitionKind::Adjacent => "#444444",
                    TransitionKind::Straight => "#c000c0",
                    TransitionKind::Shortest => "#d62728",
                };
                format!(r#"stroke="{colour}" stroke-width="{:.2}""#, stroke * 1.3)
            }
        };
        let _ = writeln!(
            s,
            r#"<polyline fill="none" {style} stroke-linejoin="round" points="{}"/>"#,
            points.join(" ")
        );
    }
}

/// Each segment's id at its middle.
fn svg_labels(s: &mut String, plan: &Plan, px: f64) {
    let size = (px * 0.45).min(14.0);
    for seg in plan.segments.iter() {
        let x = (seg.start as f64 + seg.len() as f64 / 2.0) * px;
        let y = (seg.row as f64 + 0.5) * px + size * 0.35;
        let _ = writeln!(
            s,
            r##"<text x="{x:.2}" y="{y:.2}" font-size="{size:.1}" text-anchor="middle" fill="#222" stroke="white" stroke-width="{:.1}" paint-order="stroke">{}</text>"##,
            size * 0.25,
            seg.id
        );
    }
}

/// The start (a green circle) and the end (a blue square).
fn svg_ends(s: &mut String, plan: &Plan, px: f64) {
    let centre = |c: Cell| centre(c, px);
    let (sx, sy) = centre(plan.path.start);
    let _ = writeln!(
        s,
        r##"<circle cx="{sx:.2}" cy="{sy:.2}" r="{:.2}" fill="#2ca02c" stroke="black" stroke-width="0.5"/>"##,
        (px * 0.3).max(2.0)
    );
    let (ex, ey) = centre(plan.path.end());
    let half = (px * 0.25).max(2.0);
    let _ = writeln!(
        s,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#1f77b4" stroke="black" stroke-width="0.5"/>"##,
        ex - half,
        ey - half,
        2.0 * half,
        2.0 * half
    );
}

/// The legend below the map, at `ly`.
fn svg_legend(s: &mut String, plan: &Plan, ly: f64) {
    let _ = writeln!(
        s,
        r##"<text x="4" y="{ly:.1}" font-size="12"><tspan fill="#2ca02c">● start</tspan>  <tspan fill="#1f77b4">■ end</tspan>  <tspan fill="#008b8b">- - sweep</tspan>  <tspan fill="#d62728">— A*</tspan>  <tspan fill="#ff7f0e">— direct</tspan>  <tspan fill="#444444">— adjacent</tspan>  <tspan fill="#c000c0">— straight</tspan>  <tspan fill="#8c8c8c">■ obstacle</tspan>{}</text>"##,
        if plan.zones.is_empty() {
            ""
        } else {
            r##"  <tspan fill="#e07070">■ keep-out</tspan>  <tspan fill="#c8b878">■ not to cover (outside the region, or done)</tspan>"##
        }
    );
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
