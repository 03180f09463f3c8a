//! The interactive HTML page (`output::plan_html`): self-contained, and small. The page
//! is drawn and played in a real browser by `crates/cli/tests/html.rs`; the sizes of
//! pages on larger maps are measured by `cargo xtask html` (docs/html.md).

use boustro::output::{
    HtmlOptions, PlanDocument, WaypointMode, document_grid, document_html, plan_html,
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
