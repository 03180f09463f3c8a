//! The worked example of docs/robot-maps.md (zones, poses, a stop and a resume) is what
//! the binary prints: its commands are run as the page gives them (outputs into a
//! temporary folder) and their summaries compared with the page's, so the page cannot go
//! stale. Needs the shared maps (see `boustro_testkit::shared`).

mod common;
use common::{boustro, repo, stderr, stdout, tempdir};

/// The `sh` and `text` blocks after `heading`, in order.
fn blocks(doc: &str, heading: &str) -> Vec<(String, String)> {
    let from = doc.find(heading).expect("the worked example");
    let to = doc[from..].find("\n## ").map_or(doc.len(), |k| from + k);
    let mut out = Vec::new();
    let mut rest = &doc[from..to];
    while let Some(a) = rest.find("```") {
        let lang_end = rest[a..].find('\n').unwrap() + a;
        let lang = rest[a + 3..lang_end].to_string();
        let body_end = rest[lang_end..].find("```").unwrap() + lang_end;
        out.push((lang, rest[lang_end + 1..body_end].to_string()));
        rest = &rest[body_end + 3..];
    }
    out
}

/// A shell command of the page as arguments (continuation lines joined), with output
/// files moved into `dir`.
fn args(sh: &str, dir: &std::path::Path) -> Vec<String> {
    let words: Vec<String> = sh
        .replace("\\\n", " ")
        .split_whitespace()
        .skip(1) // `boustro`
        .map(String::from)
        .collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < words.len() {
        let w = &words[k];
        out.push(w.clone());
        if ["--json", "--csv", "--png"].contains(&w.as_str()) {
            k += 1;
            out.push(dir.join(&words[k]).display().to_string());
        } else if w == "resume" {
            // the plan the first command wrote
            k += 1;
            out.push(dir.join(&words[k]).display().to_string());
        }
        k += 1;
    }
    out
}

#[test]
fn the_worked_example_of_robot_maps_is_the_binarys_output() {
    let Some(map) = boustro_testkit::shared("ros/turtlebot3/map.yaml") else {
        return;
    };
    let shared = map
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .to_path_buf();
    let doc = std::fs::read_to_string(repo().join("docs/robot-maps.md")).unwrap();
    let b = blocks(&doc, "### A worked example");
    let sh: Vec<&String> = b
        .iter()
        .filter(|(l, _)| l == "sh")
        .map(|(_, t)| t)
        .collect();
    let text: Vec<&String> = b
        .iter()
        .filter(|(l, _)| l == "text")
        .map(|(_, t)| t)
        .collect();
    assert_eq!((sh.len(), text.len()), (2, 3), "the page's blocks changed");
    let d = tempdir("worked-example");
    // the page names the shared maps as ../shared/maps beside the repository
    let shared_here = shared.display().to_string();
    let run = |sh: &str| {
        let a: Vec<String> = args(sh, &d)
            .into_iter()
            .map(|w| w.replace("../shared/maps", &shared_here))
            .collect();
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let o = boustro(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    // `plan` prints the map as given; `resume` the plan's map file, made absolute
    let as_given = |s: String| s.replace(&shared_here, "../shared/maps");
    let canonical = std::fs::canonicalize(&shared)
        .unwrap()
        .display()
        .to_string();
    let absolute = |s: String| s.replace(&canonical, "/path/to/shared/maps");
    assert_eq!(
        as_given(run(sh[0])),
        *text[0],
        "docs/robot-maps.md: the plan's summary is stale"
    );
    let csv = std::fs::read_to_string(d.join("plan.csv")).unwrap();
    let head: String = csv
        .lines()
        .take(text[1].lines().count())
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        head, *text[1],
        "docs/robot-maps.md: the CSV lines are stale"
    );
    assert_eq!(
        absolute(run(sh[1])),
        *text[2],
        "docs/robot-maps.md: the resume summary is stale"
    );
}
