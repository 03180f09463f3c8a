//! `boustro view PLAN.json [--map MAP] -o OUT.html` and the `--html` output of `plan` and
//! `resume`: one self-contained interactive page of a plan ([`boustro::output::document_html`])
//! or of a team plan (`plan --robots K`: [`boustro::output::team_document_html`]).

use crate::files;
use anyhow::{Result, bail};
use boustro::Grid;
use boustro::output::{
    HtmlError, HtmlOptions, PlanDocument, TeamDocument, document_html, map_hash, team_document_html,
};
use std::path::{Path, PathBuf};

pub const EXAMPLES: &str = "Examples:
  boustro plan maps/h3.map --json h3.json
  boustro view h3.json -o h3.html
  boustro view plan.json --map map-now.yaml -o plan.html
  boustro plan maps/h3.map --robots 3 --json team.json
  boustro view team.json -o team.html   (every robot in its colour)
  boustro plan maps/h3.map --html h3.html   (the same page, straight from plan)";

/// Arguments of `boustro view`.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A plan: the --json file of `boustro plan` (also with --robots K) or `boustro resume`.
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

    let doc = read_any_plan(&args.plan)?;
    let (rows, cols, hash, map_file) = match &doc {
        AnyPlan::One(d) => (d.rows, d.cols, &d.map_hash, &d.map_file),
        AnyPlan::Team(d) => (d.rows, d.cols, &d.map_hash, &d.map_file),
    };
    let plan = args.plan.display();
    let grid = match &args.map {
        None => None,
        Some(m) => {
            let g = crate::robot::load_grid(m, args.max_cells)?;
            if (g.rows(), g.cols()) != (rows, cols) {
                bail!(
                    "{}: the plan {plan} is for a {rows} x {cols} grid, the map is {} x {} (expected the map it was planned on; for a plan on a reduced grid leave out --map: the plan's segments give its grid)",
                    m.display(),
                    g.rows(),
                    g.cols()
                );
            }
            if !hash.is_empty() && map_hash(&g) != *hash {
                eprintln!(
                    "boustro: warning: {} is not the map the plan {plan} was made on (map hash {}, the plan's {hash}); drawing the plan over it",
                    m.display(),
                    map_hash(&g),
                );
            }
            Some(g)
        }
    };
    let name = match (&args.map, map_file) {
        (Some(m), _) => m.display().to_string(),
        (None, Some(f)) => Path::new(f)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| f.clone()),
        (None, None) => plan.to_string(),
    };
    let page = match &doc {
        AnyPlan::One(d) => page(d, grid.as_ref(), &name, args.max_cells),
        AnyPlan::Team(d) => team_page(d, grid.as_ref(), &name, args.max_cells),
    };
    let page = page.map_err(|e| match e {
        HtmlError::Grid(_) => anyhow::anyhow!(
            "{plan}: {e} (expected a plan of at most {} cells; raise --max-cells if this plan is intended)",
            args.max_cells
        ),
        e => anyhow::anyhow!("{plan}: {e}"),
    })?;
    files::write_atomic(&args.out, page.as_bytes())?;
    match &doc {
        AnyPlan::One(d) => out!(
            "wrote {} ({} bytes): the plan's {} steps on its {rows} x {cols} grid",
            args.out.display(),
            page.len(),
            d.path.len().saturating_sub(1),
        ),
        AnyPlan::Team(d) => out!(
            "wrote {} ({} bytes): {} robots, makespan {} steps, on their {rows} x {cols} grid",
            args.out.display(),
            page.len(),
            d.robots.len(),
            d.makespan_steps,
        ),
    }
    Ok(())
}

/// A plan document read for `view`: a single robot's or a team's.
enum AnyPlan {
    One(Box<PlanDocument>),
    Team(Box<TeamDocument>),
}

/// Read a plan's JSON: a team document (it has `robots`) or a single plan's (read and
/// checked as `resume` reads it).
fn read_any_plan(path: &Path) -> Result<AnyPlan> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        anyhow::anyhow!(
            "{}: cannot read the plan: {e} (expected the --json file of boustro plan)",
            path.display()
        )
    })?;
    let value = serde_json::from_str::<serde_json::Value>(&text).ok();
    if !crate::resume::is_team(value.as_ref()) {
        return crate::resume::plan_from_text(path, &text, value.as_ref())
            .map(|d| AnyPlan::One(Box::new(d)));
    }
    drop(value);
    let doc: TeamDocument = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}:{}:{}: not a Boustro team plan: {e} (expected the --json file of boustro plan --robots K)",
            path.display(),
            e.line(),
            e.column()
        )
    })?;
    Ok(AnyPlan::Team(Box::new(doc)))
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

/// The page of the team document `doc` on `grid` (or the grid of its areas), titled
/// after the map `name`.
pub fn team_page(
    doc: &TeamDocument,
    grid: Option<&Grid>,
    name: &str,
    max_cells: u64,
) -> Result<String, HtmlError> {
    let opts = HtmlOptions {
        title: Some(format!(
            "{name} — {} robots, {} planner",
            doc.robots.len(),
            doc.planner
        )),
        frame: None,
        max_cells,
    };
    team_document_html(doc, grid, &opts)
}
