//! `boustro view PLAN.json [--map MAP] -o OUT.html` and the `--html` output of `plan` and
//! `resume`: one self-contained interactive page of a plan ([`boustro::output::document_html`]).

use crate::files;
use anyhow::{Result, bail};
use boustro::Grid;
use boustro::output::{HtmlError, HtmlOptions, PlanDocument, document_html, map_hash};
use std::path::{Path, PathBuf};

pub const EXAMPLES: &str = "Examples:
  boustro plan maps/h3.map --json h3.json
  boustro view h3.json -o h3.html
  boustro view plan.json --map map-now.yaml -o plan.html
  boustro plan maps/h3.map --html h3.html   (the same page, straight from plan)";

/// Arguments of `boustro view`.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A plan: the --json file of `boustro plan` or `boustro resume`.
    pub plan: PathBuf,
    /// Draw the plan over this map (same size as the planned grid) instead of the grid
    /// rebuilt from the plan's own segments.
    #[arg(long, value_name = "MAP")]
    pub map: Option<PathBuf>,
    /// The HTML page to write.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: PathBuf,
    /// Largest map accepted, in cells.
    #[arg(long, default_value_t = Grid::DEFAULT_CELL_LIMIT)]
    pub max_cells: u64,
}

/// Run `boustro view`.
pub fn cmd_view(args: ViewArgs) -> Result<()> {
    files::check_writable(&args.out)?;
    let mut inputs: Vec<(String, PathBuf)> = vec![(
        format!("the plan {}", args.plan.display()),
        args.plan.clone(),
    )];
    if let Some(m) = &args.map {
        inputs.push((format!("the map {}", m.display()), m.clone()));
        // a ROS map's image is an input too
        if matches!(m.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"))
            && let Ok(text) = std::fs::read_to_string(m)
            && let Ok(info) = boustro::robot::ros::parse_ros_yaml(&text, m)
        {
            let what = format!(
                "the image {} of the map {}",
                info.image.display(),
                m.display()
            );
            inputs.push((what, info.image));
        }
    }
    let inputs: Vec<files::Role<'_>> = inputs
        .iter()
        .map(|(r, p)| (r.clone(), p.as_path()))
        .collect();
    files::check_distinct(&inputs, &[("-o".to_string(), args.out.as_path())])?;

    let doc = crate::resume::read_plan(&args.plan)?;
    let plan = args.plan.display();
    let grid = match &args.map {
        None => None,
        Some(m) => {
            let g = crate::robot::load_grid(m, args.max_cells)?;
            if (g.rows(), g.cols()) != (doc.rows, doc.cols) {
                bail!(
                    "{}: the plan {plan} is for a {} x {} grid, the map is {} x {} (expected the map it was planned on; for a plan on a reduced grid leave out --map: the plan's segments give its grid)",
                    m.display(),
                    doc.rows,
                    doc.cols,
                    g.rows(),
                    g.cols()
                );
            }
            if !doc.map_hash.is_empty() && map_hash(&g) != doc.map_hash {
                eprintln!(
                    "boustro: warning: {} is not the map the plan {plan} was made on (map hash {}, the plan's {}); drawing the plan over it",
                    m.display(),
                    map_hash(&g),
                    doc.map_hash
                );
            }
            Some(g)
        }
    };
    let name = match (&args.map, &doc.map_file) {
        (Some(m), _) => m.display().to_string(),
        (None, Some(f)) => Path::new(f)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| f.clone()),
        (None, None) => plan.to_string(),
    };
    let page = page(&doc, grid.as_ref(), &name, args.max_cells).map_err(|e| match e {
        HtmlError::Grid(_) => anyhow::anyhow!(
            "{plan}: {e} (expected a plan of at most {} cells; raise --max-cells if this plan is intended)",
            args.max_cells
        ),
        e => anyhow::anyhow!("{plan}: {e}"),
    })?;
    files::write_atomic(&args.out, page.as_bytes())?;
    out!(
        "wrote {} ({} bytes): the plan's {} steps on its {} x {} grid",
        args.out.display(),
        page.len(),
        doc.path.len().saturating_sub(1),
        doc.rows,
        doc.cols
    );
    Ok(())
}

/// The page of `doc` on `grid` (or the grid of its segments), titled after the map
/// `name`.
pub fn page(
    doc: &PlanDocument,
    grid: Option<&Grid>,
    name: &str,
    max_cells: u64,
) -> Result<String, HtmlError> {
    let opts = HtmlOptions {
        title: Some(format!("{name} — {} planner", doc.planner)),
        frame: None,
        max_cells,
    };
    document_html(doc, grid, &opts)
}
