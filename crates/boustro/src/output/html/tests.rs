//! Tests of the page and its encodings.

use super::encode::{
    base64, encode_flags, encode_grid, encode_walk, index_runs, runs_of_indices, varint, zigzag,
};
use super::page::cover_flags;
use super::*;
use crate::output::team::robot_colours;

fn unbase64(s: &str) -> Vec<u8> {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = Vec::new();
    let (mut acc, mut bits) = (0u32, 0);
    for ch in s.bytes().filter(|&b| b != b'=') {
        let v = ABC.iter().position(|&a| a == ch).unwrap() as u32;
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    out
}

fn unvarints(b: &[u8]) -> Vec<u64> {
    let mut out = Vec::new();
    let (mut x, mut shift) = (0u64, 0);
    for &byte in b {
        x |= u64::from(byte & 0x7f) << shift;
        shift += 7;
        if byte & 0x80 == 0 {
            out.push(x);
            x = 0;
            shift = 0;
        }
    }
    out
}

#[test]
fn base64_matches_the_standard() {
    assert_eq!(base64(b""), "");
    assert_eq!(base64(b"f"), "Zg==");
    assert_eq!(base64(b"fo"), "Zm8=");
    assert_eq!(base64(b"foo"), "Zm9v");
    assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    let all: Vec<u8> = (0..=255).collect();
    assert_eq!(unbase64(&base64(&all)), all);
}

#[test]
fn varints_and_zigzag() {
    let mut b = Vec::new();
    for v in [0, 1, 127, 128, 300, u64::from(u32::MAX)] {
        varint(&mut b, v);
    }
    assert_eq!(unvarints(&b), [0, 1, 127, 128, 300, u64::from(u32::MAX)]);
    assert_eq!([0, -1, 1, -2, 2].map(zigzag), [0, 1, 2, 3, 4]);
}

/// Decode a walk the way the viewer does.
fn decode_walk(start: Cell, b: &[u8]) -> Vec<Cell> {
    const DR: [i64; 8] = [0, 1, 1, 1, 0, -1, -1, -1];
    const DC: [i64; 8] = [1, 1, 0, -1, -1, -1, 0, 1];
    let v = unvarints(b);
    let (mut r, mut c) = (i64::from(start.row), i64::from(start.col));
    let mut out = vec![start];
    let mut k = 0;
    let unzig = |z: u64| ((z >> 1) as i64) ^ -((z & 1) as i64);
    while k < v.len() {
        let (code, n) = ((v[k] % 16) as usize, v[k] / 16);
        k += 1;
        if code < 8 {
            for _ in 0..n {
                r += DR[code];
                c += DC[code];
                out.push(Cell::new(r as u32, c as u32));
            }
        } else {
            r += unzig(v[k]);
            c += unzig(v[k + 1]);
            k += 2;
            out.push(Cell::new(r as u32, c as u32));
        }
    }
    out
}

#[test]
fn walks_round_trip_with_jumps() {
    let c = |r, c| Cell::new(r, c);
    let path = vec![
        c(5, 5),
        c(5, 6),
        c(5, 7),
        c(6, 8),
        c(6, 8),
        c(2, 1),
        c(1, 0),
        c(0, 0),
        c(0, 1),
    ];
    let enc = encode_walk(&path);
    assert_eq!(decode_walk(path[0], &enc), path);
    // a straight run of 1000 steps is two bytes
    let line: Vec<Cell> = (0..=1000).map(|k| c(3, k)).collect();
    assert_eq!(encode_walk(&line).len(), 2);
}

#[test]
fn flags_and_runs() {
    let f = [true, true, false, true];
    assert_eq!(unvarints(&encode_flags(&f)), [0, 2, 1, 1]);
    assert_eq!(unvarints(&encode_flags(&[])), [0]);
    assert_eq!(
        unvarints(&index_runs(&runs_of_indices(&[3, 4, 5, 9]))),
        [3, 3, 3, 1]
    );
    assert!(cover_flags(&[[0, 2], [2, 3]], 5).is_err());
    assert!(cover_flags(&[[0, 5]], 5).is_err());
    assert_eq!(
        cover_flags(&[[1, 1], [3, 4]], 5).unwrap(),
        [false, true, false, true, true]
    );
}

#[test]
fn the_grid_takes_the_shorter_encoding() {
    let open = Grid::from_ascii(&format!("{}\n", ".".repeat(200)).repeat(50)).unwrap();
    assert_eq!(encode_grid(&open).enc, "runs");
    let checker: String = (0..20)
        .map(|r| {
            (0..20)
                .map(|c| if (r + c) % 2 == 0 { '.' } else { '#' })
                .collect::<String>()
                + "\n"
        })
        .collect();
    assert_eq!(
        encode_grid(&Grid::from_ascii(&checker).unwrap()).enc,
        "bits"
    );
}

/// The data block of a page, as JSON.
fn data_of(page: &str) -> serde_json::Value {
    let open = "<script id=\"boustro-data\" type=\"application/json\">";
    let at = page.find(open).unwrap() + open.len();
    let len = page[at..].find("</script>").unwrap();
    serde_json::from_str(&page[at..at + len]).unwrap()
}

/// The area label of every cell (0 for blocked cells and cells of no area), from
/// the pairs (label, cells) over the free cells.
fn decode_areas(grid: &Grid, b: &[u8]) -> Vec<u64> {
    let mut free = (0..grid.len()).filter(|&k| grid.is_free_index(k));
    let mut out = vec![0; grid.len()];
    for pair in unvarints(b).chunks(2) {
        for _ in 0..pair[1] {
            out[free.next().unwrap()] = pair[0];
        }
    }
    assert!(free.next().is_none(), "the areas end before the free cells");
    out
}

#[test]
fn a_team_page_holds_every_robot_walk_area_and_colour() {
    use crate::team::{TeamOptions, plan_team};
    let grid = Grid::from_ascii("........\n.##.....\n........\n.....#..").unwrap();
    let starts = [Cell::new(0, 0), Cell::new(3, 7), Cell::new(2, 3)];
    let team = plan_team(&grid, &starts, &TeamOptions::default()).unwrap();
    let page = team_html(&grid, &team, &HtmlOptions::default());
    assert!(page.contains("<title>Boustro team plan</title>"));
    let d = data_of(&page);
    // the team's walks replace the single walk's fields
    assert!(d.get("walk").is_none() && d.get("cells").is_none());
    let robots = d["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 3);
    let areas = decode_areas(&grid, &unbase64(d["areas"].as_str().unwrap()));
    for (i, (r, p)) in robots.iter().zip(&team.robots).enumerate() {
        let cells = &p.path.cells;
        assert_eq!(r["cells"], cells.len());
        assert_eq!(r["start"], serde_json::json!([cells[0].row, cells[0].col]));
        let end = cells[cells.len() - 1];
        assert_eq!(r["end"], serde_json::json!([end.row, end.col]));
        let walk = unbase64(r["walk"].as_str().unwrap());
        assert_eq!(decode_walk(cells[0], &walk), *cells, "robot {i}");
        let cover = unbase64(r["cover"].as_str().unwrap());
        assert_eq!(cover, encode_flags(&p.cover_flags(&grid)), "robot {i}");
        let want: Vec<usize> = (0..grid.len())
            .filter(|&k| team.split.area_of[k] == i as u32)
            .collect();
        let area: Vec<usize> = (0..grid.len())
            .filter(|&k| areas[k] == i as u64 + 1)
            .collect();
        assert_eq!(area, want, "robot {i}'s area");
        let (colour, tint) = robot_colours(i);
        assert_eq!(
            (r["colour"].as_str(), r["tint"].as_str()),
            (Some(colour.as_str()), Some(tint.as_str()))
        );
    }
    // the metrics panel: the makespan, its bound, the total, a line per robot
    let labels: Vec<&str> = d["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m[0].as_str().unwrap())
        .collect();
    for want in [
        "makespan",
        "lower bound",
        "makespan / LB",
        "total",
        "robot 0",
        "robot 1",
        "robot 2",
    ] {
        assert!(labels.contains(&want), "no {want:?} in {labels:?}");
    }
    // a single plan's page keeps its walk at the top level
    let one = plan_html(&grid, &team.robots[0], &HtmlOptions::default());
    let d1 = data_of(&one);
    assert!(d1.get("robots").is_none() && d1.get("walk").is_some());
}

#[test]
fn a_bad_team_document_names_its_robot() {
    use crate::team::{TeamOptions, plan_team};
    let grid = Grid::from_ascii("......\n......").unwrap();
    let team = plan_team(
        &grid,
        &[Cell::new(0, 0), Cell::new(1, 5)],
        &TeamOptions::default(),
    )
    .unwrap();
    let doc = TeamDocument::new(&grid, &team, &team.validate(&grid), None);
    let opts = HtmlOptions::default();
    let mut bad = doc.clone();
    bad.robots[1].path[0] = Cell::new(0, 1);
    let e = team_document_html(&bad, Some(&grid), &opts).unwrap_err();
    assert!(matches!(&e, HtmlError::Robot { robot: 1, .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("robot 1: the plan's path begins at"),
        "{e}"
    );
    let mut bad = doc.clone();
    bad.robots[0].area.push([0, 0, 9]);
    let e = team_document_grid(&bad, u64::MAX).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("robot 0: area run (row 0, columns 0-9)"),
        "{e}"
    );
    let mut bad = doc;
    bad.robots.clear();
    assert_eq!(
        team_document_html(&bad, Some(&grid), &opts),
        Err(HtmlError::NoRobots)
    );
}

#[test]
fn the_template_has_its_marks_once() {
    assert_eq!(TEMPLATE.matches(DATA_MARK).count(), 1);
    assert_eq!(TEMPLATE.matches(TITLE_MARK).count(), 2);
    // a title holding a mark is not filled again
    let page = fill("__BOUSTRO_DATA__", "[]");
    assert_eq!(page.matches(DATA_MARK).count(), 2);
    assert!(!page.contains(TITLE_MARK));
}
