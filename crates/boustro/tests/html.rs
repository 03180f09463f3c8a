//! The interactive HTML page (`output::plan_html`): self-contained, and small. The page
//! is drawn and played in a real browser by `crates/cli/tests/html.rs`; the sizes of
//! pages on larger maps are measured by `cargo xtask html` (docs/html.md).

use boustro::output::{
    HtmlOptions, PlanDocument, WaypointMode, document_grid, document_html, plan_html, team_html,
};
use boustro::{Effort, PlanOptions, generate};

/// What a page may not hold: anything fetched from elsewhere.
fn assert_self_contained(page: &str) {
    for needle in ["http://", "https://", "<link", " src=", "@import", "url("] {
        assert!(!page.contains(needle), "the page holds {needle:?}");
    }
}

#[test]
fn a_512x512_plan_fits_in_2_mb() {
    let grid = generate::random(512, 512, 0.2, 1);
    let start = generate::start_in_largest_component(&grid).unwrap();
    for (planner, effort) in [("paper", Effort::Normal), ("best", Effort::Fast)] {
        let opts = PlanOptions {
            effort,
            ..PlanOptions::default()
        };
        let plan = boustro::plan(&grid, start, planner, &opts).unwrap();
        let page = plan_html(&grid, &plan, &HtmlOptions::default());
        assert_self_contained(&page);
        let steps = plan.path.cells.len() - 1;
        eprintln!(
            "512x512 random 20 %, {planner}: {} bytes for {steps} steps",
            page.len()
        );
        assert!(
            page.len() <= 2 * 1024 * 1024,
            "{planner}: {} bytes",
            page.len()
        );
        // bits of the map + at most a byte a step, in base64, + the viewer
        let bound = (grid.len() / 8 + steps + 2 * plan.path.cells.len() / 8) * 4 / 3 + 64 * 1024;
        assert!(page.len() <= bound, "{planner}: {} > {bound}", page.len());
    }
}

#[test]
fn a_512x512_team_of_4_fits_in_2_mb() {
    use boustro::team::{TeamOptions, plan_team, spread_starts};
    let grid = generate::random(512, 512, 0.2, 1);
    let opts = TeamOptions {
        plan: PlanOptions {
            effort: Effort::Fast,
            ..PlanOptions::default()
        },
        ..TeamOptions::default()
    };
    let starts = spread_starts(&grid, 4, opts.plan.connectivity).unwrap();
    let team = plan_team(&grid, &starts, &opts).unwrap();
    let page = team_html(&grid, &team, &HtmlOptions::default());
    assert_self_contained(&page);
    let steps: usize = team.robots.iter().map(|p| p.path.cells.len() - 1).sum();
    eprintln!(
        "512x512 random 20 %, 4 robots (fast): {} bytes for {steps} steps",
        page.len()
    );
    assert!(page.len() <= 2 * 1024 * 1024, "{} bytes", page.len());
    // bits of the map + at most a byte a step + the areas' runs, in base64, + the viewer
    let bound = (grid.len() / 8 + steps + grid.rows() as usize * 64) * 4 / 3 + 64 * 1024;
    assert!(page.len() <= bound, "{} > {bound}", page.len());
}

#[test]
fn a_page_with_zones_and_a_frame_from_the_json_alone() {
    let grid = generate::rooms(40, 60, 10, 3);
    let start = generate::start_in_largest_component(&grid).unwrap();
    let zones = boustro::Zones {
        region: Some((0..grid.len()).map(|i| grid.cell(i).col < 40).collect()),
        keepout: Some(
            (0..grid.len())
                .map(|i| grid.cell(i).row == 20 && grid.cell(i).col >= 45)
                .collect(),
        ),
        stay_inside: false,
    };
    let plan =
        boustro::plan_with_zones(&grid, start, "best", &PlanOptions::default(), &zones).unwrap();
    let frame = boustro::robot::MapMeta::new(0.05, [-1.0, 2.0, 0.0]);
    let opts = HtmlOptions {
        title: Some("rooms".into()),
        frame: Some(frame),
        ..HtmlOptions::default()
    };
    let page = plan_html(&grid, &plan, &opts);
    assert_self_contained(&page);
    assert!(page.contains("\"keepout\":\"") && page.contains("\"resolution_m\":0.05"));
    // the same page from the plan's JSON, its grid rebuilt from the segments
    let doc = PlanDocument::new(&grid, &plan).with_map(&frame, WaypointMode::All);
    let read: PlanDocument = serde_json::from_str(&doc.to_json()).unwrap();
    assert_eq!(document_html(&read, Some(&grid), &opts).unwrap(), page);
    // the planner's grid: the map with the keep-out blocked
    let rebuilt = document_grid(&read, u64::MAX).unwrap();
    assert_eq!(rebuilt, zones.passable(&grid));
    // drawn from the JSON alone, the keep-out is drawn whole, and said to be
    let alone = document_html(&read, None, &opts).unwrap();
    assert!(alone.contains("the keep-out is drawn whole"));
    assert_ne!(alone, page);
}

/// With `stay_inside`, the cells outside the region are blocked for the planner: a page
/// from the JSON alone still shades them as outside the region (not as plain obstacles).
#[test]
fn staying_inside_from_the_json_alone_shades_the_outside() {
    let grid = generate::rooms(30, 40, 10, 2);
    let region: Vec<bool> = (0..grid.len()).map(|i| grid.cell(i).col < 20).collect();
    let start = (0..grid.len())
        .map(|i| grid.cell(i))
        .find(|&c| region[grid.index(c)] && grid.is_free(c))
        .unwrap();
    let zones = boustro::Zones {
        region: Some(region),
        keepout: None,
        stay_inside: true,
    };
    let plan =
        boustro::plan_with_zones(&grid, start, "best", &PlanOptions::default(), &zones).unwrap();
    let opts = HtmlOptions::default();
    let doc = PlanDocument::new(&grid, &plan);
    let read: PlanDocument = serde_json::from_str(&doc.to_json()).unwrap();
    let outside = |page: &str| -> String {
        let at = page.find("\"outside\":\"").expect("an outside field") + 11;
        page[at..at + page[at..].find('"').unwrap()].to_string()
    };
    // with the map there are free cells outside; alone, every cell outside is shaded
    assert!(!outside(&plan_html(&grid, &plan, &opts)).is_empty());
    assert!(!outside(&document_html(&read, None, &opts).unwrap()).is_empty());
}
