//! The interactive HTML page (`plan --html`, `view`) in a real browser: headless Chromium
//! (`chromium` from the Debian packages; `.ci/run` installs it when missing) opens the
//! page with URL fragments the page understands (`#at=0.5`, `#hover=ROW,COL`, `#step=K`,
//! `#keys=...`, `#play`), takes screenshots and dumps the DOM, whose hidden `#status`
//! element the page fills (errors caught, current step, scrubber value, hover text, the
//! canvas's place). Without Chromium the browser tests fail under CI (`CI` set) and skip
//! elsewhere, saying so.

mod common;
use common::{boustro, repo, stderr, tempdir};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Walk colours of the page (cover teal, transit red).
const WALK: [[u8; 3]; 2] = [[0, 139, 139], [214, 39, 40]];
/// The window the pages are opened in.
const WINDOW: (u32, u32) = (1200, 900);

/// True when Chromium can be run; otherwise fails under CI and skips elsewhere.
fn have_chromium() -> bool {
    let ok = Command::new("chromium")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        let msg = "Chromium is not installed: the HTML page tests need `chromium` on the PATH \
                   (Debian: apt-get install -y chromium; .ci/run installs it)";
        assert!(std::env::var_os("CI").is_none(), "{msg}");
        eprintln!("skipping: {msg}");
    }
    ok
}

/// What one page load shows: the page's status object and, if asked, its screenshot.
struct Load {
    status: serde_json::Value,
    png: Option<image::RgbImage>,
}

/// Open `page#fragment` in headless Chromium, dump the DOM (and take a screenshot).
fn open(page: &Path, fragment: &str, screenshot: bool, dir: &Path, name: &str) -> Load {
    let shot = dir.join(format!("{name}.png"));
    let mut cmd = Command::new("chromium");
    cmd.args([
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--force-color-profile=srgb",
        "--no-first-run",
        "--virtual-time-budget=2000",
    ])
    .arg(format!("--window-size={},{}", WINDOW.0, WINDOW.1))
    .arg(format!(
        "--user-data-dir={}",
        dir.join(format!("profile-{name}")).display()
    ));
    if screenshot {
        cmd.arg(format!("--screenshot={}", shot.display()));
    }
    cmd.arg("--dump-dom")
        .arg(format!("file://{}#{fragment}", page.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    let mut child = cmd.spawn().expect("run chromium");
    let mut stdout = child.stdout.take().expect("chromium's stdout");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stdout, &mut s);
        s
    });
    let t0 = Instant::now();
    loop {
        if child.try_wait().expect("wait for chromium").is_some() {
            break;
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("chromium took over 60 s on {}#{fragment}", page.display());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let dom = reader.join().expect("chromium's output");
    let status = status_of(&dom)
        .unwrap_or_else(|| panic!("no #status in the page's DOM for #{fragment}:\n{dom:.2000}"));
    let png = screenshot.then(|| {
        image::open(&shot)
            .unwrap_or_else(|e| panic!("screenshot {}: {e}", shot.display()))
            .to_rgb8()
    });
    Load { status, png }
}

/// The JSON text of `<pre id="status" hidden="">...</pre>` in a dumped DOM.
fn status_of(dom: &str) -> Option<serde_json::Value> {
    let at = dom.find("<pre id=\"status\"")?;
    let open = at + dom[at..].find('>')? + 1;
    let close = open + dom[open..].find("</pre>")?;
    let text = dom[open..close]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str(&text).ok()
}

fn errors(s: &serde_json::Value) -> Vec<String> {
    s["errors"]
        .as_array()
        .map(|a| a.iter().map(|e| e.to_string()).collect())
        .unwrap_or_else(|| vec!["no errors list in the status".into()])
}

fn assert_clean(s: &serde_json::Value, what: &str) {
    assert_eq!(s["ready"], true, "{what}: the page is not ready: {s}");
    assert!(errors(s).is_empty(), "{what}: errors in the page: {s}");
}

/// Pixels of the walk's colours inside the canvas.
fn walk_pixels(img: &image::RgbImage, canvas: &serde_json::Value) -> usize {
    let f = |k: usize| canvas[k].as_f64().unwrap_or(0.0).max(0.0) as u32;
    let (x0, y0) = (f(0), f(1));
    let (x1, y1) = ((x0 + f(2)).min(img.width()), (y0 + f(3)).min(img.height()));
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            if WALK.iter().any(|w| {
                (0..3)
                    .map(|i| (i32::from(p[i]) - i32::from(w[i])).abs())
                    .sum::<i32>()
                    <= 24
            }) {
                n += 1;
            }
        }
    }
    n
}

/// `boustro args... --html OUT` (and `--json` beside it), returning the page's path.
fn make_page(dir: &Path, name: &str, args: &[&str]) -> (PathBuf, PathBuf) {
    let html = dir.join(format!("{name}.html"));
    let json = dir.join(format!("{name}.json"));
    let mut all: Vec<&str> = args.to_vec();
    let (h, j) = (html.display().to_string(), json.display().to_string());
    all.extend(["--html", &h, "--json", &j]);
    let o = boustro(&all);
    assert!(o.status.success(), "boustro {all:?}: {}", stderr(&o));
    (html, json)
}

/// The first cell of the plan's JSON path that the walk visits more than once, and the
/// path indices of its visits.
fn revisited(json: &Path) -> ([u64; 2], Vec<usize>) {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let path: Vec<[u64; 2]> = doc["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| [c[0].as_u64().unwrap(), c[1].as_u64().unwrap()])
        .collect();
    let visits =
        |cell: [u64; 2]| -> Vec<usize> { (0..path.len()).filter(|&k| path[k] == cell).collect() };
    path.iter()
        .map(|&c| (c, visits(c)))
        .find(|(_, v)| v.len() > 1)
        .expect("a cell visited twice")
}

#[test]
fn the_h3_page_plays_scrubs_and_hovers_without_errors() {
    if !have_chromium() {
        return;
    }
    let t0 = Instant::now();
    let dir = tempdir("h3");
    // the paper's planner: cover and transit, and cells visited more than once
    let (page, json) = make_page(&dir, "h3", &["plan", "maps/h3.map", "--planner", "paper"]);
    let size = std::fs::metadata(&page).unwrap().len();
    assert!(size < 200_000, "the H3 page is {size} bytes");

    // the walk drawn at a quarter, half, three quarters and all of it
    let mut counts = Vec::new();
    let mut scrubber = Vec::new();
    let mut last = 0;
    for (k, at) in [0.25, 0.5, 0.75, 1.0].into_iter().enumerate() {
        let l = open(&page, &format!("at={at}"), true, &dir, &format!("at{k}"));
        assert_clean(&l.status, &format!("#at={at}"));
        last = l.status["last"].as_u64().unwrap();
        let step = l.status["step"].as_u64().unwrap();
        assert_eq!(step, (at * last as f64).round() as u64, "{}", l.status);
        scrubber.push(
            l.status["scrubber"]
                .as_str()
                .unwrap()
                .parse::<u64>()
                .unwrap(),
        );
        counts.push(walk_pixels(l.png.as_ref().unwrap(), &l.status["canvas"]));
    }
    eprintln!("walk pixels at 25, 50, 75, 100 %: {counts:?}; scrubber {scrubber:?}");
    assert!(
        counts.windows(2).all(|w| w[0] < w[1]),
        "the walk does not grow: {counts:?}"
    );
    let half = counts[1] as f64 / counts[3] as f64;
    assert!(
        (0.35..=0.65).contains(&half),
        "at 50 % the walk is {:.0} % of its pixels at 100 % ({counts:?})",
        half * 100.0
    );
    assert!(
        scrubber.windows(2).all(|w| w[0] < w[1]) && scrubber[3] == last,
        "the scrubber does not move with the walk: {scrubber:?} of {last}"
    );

    // hovering a cell the walk visits twice: its ROW,COL and the steps, as in the JSON
    let (cell, steps) = revisited(&json);
    let [r, c] = cell;
    let l = open(
        &page,
        &format!("at=0.5&hover={r},{c}"),
        false,
        &dir,
        "hover",
    );
    assert_clean(&l.status, "hover");
    let text = l.status["hover"].as_str().unwrap().to_string();
    assert!(text.starts_with(&format!("cell {r},{c}: free")), "{text}");
    assert!(
        text.contains(&format!("visited {} time", steps.len())),
        "{text}"
    );
    let shown: Vec<usize> = text
        .lines()
        .find_map(|l| l.strip_prefix("at steps "))
        .unwrap_or_else(|| panic!("no steps in {text:?}"))
        .split(", ")
        .map(|k| k.trim_end_matches(" cover").parse().unwrap())
        .collect();
    assert_eq!(shown, steps, "{text}");
    assert!(!text.contains("map frame"), "H3 has no map frame: {text}");
    // the first obstacle of the map file
    let map = std::fs::read_to_string(repo().join("maps/h3.map")).unwrap();
    let rows: Vec<&str> = map.lines().skip(4).collect();
    let (r, c) = rows
        .iter()
        .enumerate()
        .find_map(|(r, line)| line.find('@').map(|c| (r, c)))
        .expect("an obstacle in H3");
    let l = open(&page, &format!("hover={r},{c}"), false, &dir, "obstacle");
    assert_clean(&l.status, "obstacle hover");
    assert!(
        l.status["hover"]
            .as_str()
            .unwrap()
            .starts_with(&format!("cell {r},{c}: obstacle")),
        "{}",
        l.status
    );

    // keyboard shortcuts and playing
    let l = open(
        &page,
        "step=10&keys=ArrowRight,ArrowRight,ArrowRight,ArrowLeft",
        false,
        &dir,
        "keys",
    );
    assert_clean(&l.status, "keys");
    assert_eq!(l.status["step"], 12, "{}", l.status);
    let l = open(&page, "speed=100&play", false, &dir, "play");
    assert_clean(&l.status, "play");
    let played = l.status["step"].as_u64().unwrap();
    assert!(
        played >= 20 && played < last,
        "2 s of play at 100 steps/s reached step {played}: {}",
        l.status
    );
    eprintln!("browser checks took {:.1} s", t0.elapsed().as_secs_f64());
}

#[test]
fn a_page_with_a_map_frame_shows_map_coordinates() {
    if !have_chromium() {
        return;
    }
    let dir = tempdir("frame");
    // H1 at 0.1 m a cell, origin (0, 0): cell 4,0 (the bottom row) is centred at 0.05, 0.05
    let (page, _) = make_page(&dir, "h1", &["plan", "maps/h1.map", "--resolution", "0.1"]);
    let l = open(&page, "hover=4,0", false, &dir, "frame");
    assert_clean(&l.status, "frame");
    let text = l.status["hover"].as_str().unwrap();
    assert!(text.starts_with("cell 4,0: free"), "{text}");
    assert!(
        text.contains("map frame x 0.050 m, y 0.050 m"),
        "{text} (expected the centre of cell 4,0 at 0.05, 0.05 m)"
    );
}

/// The JSON data block of a page (everything it draws; the title is outside it).
fn data_block(page: &Path) -> String {
    let text = std::fs::read_to_string(page).unwrap();
    let at = text
        .find("<script id=\"boustro-data\" type=\"application/json\">")
        .expect("the data block");
    let rest = &text[at..];
    rest[..rest.find("</script>").unwrap()].to_string()
}

#[test]
fn view_draws_the_same_page_from_the_json_alone() {
    let dir = tempdir("view");
    let (page, json) = make_page(&dir, "plan", &["plan", "maps/h3.map", "--planner", "paper"]);
    let (j, v) = (json.display().to_string(), dir.join("view.html"));
    let o = boustro(&["view", &j, "-o", &v.display().to_string()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(data_block(&v), data_block(&page));
    // over the map file, the same
    let vm = dir.join("view-map.html");
    let o = boustro(&[
        "view",
        &j,
        "--map",
        "maps/h3.map",
        "-o",
        &vm.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(data_block(&vm), data_block(&page));
    // another map: refused in one line
    let o = boustro(&[
        "view",
        &j,
        "--map",
        "maps/h1.map",
        "-o",
        &vm.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("is for a 50 x 50 grid, the map is 5 x 5"),
        "{err}"
    );
    // the page is the plan's output too under --html, and its input may not be its output
    let o = boustro(&["view", &j, "-o", &j]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("would overwrite"), "{}", stderr(&o));
}

#[test]
fn resume_writes_a_page_too() {
    let dir = tempdir("resume");
    let (_, json) = make_page(&dir, "plan", &["plan", "maps/h2.map"]);
    let out = dir.join("rest.html");
    let o = boustro(&[
        "resume",
        &json.display().to_string(),
        "--done",
        "40",
        "--html",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = std::fs::read_to_string(&out).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.contains("boustro-data"));
}

/// The strong colour (`#rrggbb`) of each robot of a team page, from its data block.
fn robot_colours(page: &Path) -> Vec<[u8; 3]> {
    let block = data_block(page);
    let json = &block[block.find('>').unwrap() + 1..];
    let data: serde_json::Value = serde_json::from_str(json).unwrap();
    data["robots"]
        .as_array()
        .expect("a team page's robots")
        .iter()
        .map(|r| {
            let h = r["colour"].as_str().unwrap();
            let at = |k: usize| u8::from_str_radix(&h[k..k + 2], 16).unwrap();
            [at(1), at(3), at(5)]
        })
        .collect()
}

/// Pixels of colour `c` inside the canvas.
fn colour_pixels(img: &image::RgbImage, canvas: &serde_json::Value, c: [u8; 3]) -> usize {
    let f = |k: usize| canvas[k].as_f64().unwrap_or(0.0).max(0.0) as u32;
    let (x0, y0) = (f(0), f(1));
    let (x1, y1) = ((x0 + f(2)).min(img.width()), (y0 + f(3)).min(img.height()));
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            let d: i32 = (0..3)
                .map(|i| (i32::from(p[i]) - i32::from(c[i])).abs())
                .sum();
            if d <= 24 {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn a_team_page_plays_every_robot_in_its_colour() {
    if !have_chromium() {
        return;
    }
    let dir = tempdir("team");
    let (page, json) = make_page(&dir, "team", &["plan", "maps/h3.map", "--robots", "3"]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let makespan = doc["makespan_steps"].as_u64().unwrap();
    let colours = robot_colours(&page);
    assert_eq!(colours.len(), 3);

    // each robot's walk grows between a quarter and three quarters of the makespan
    let mut counts: Vec<Vec<usize>> = Vec::new();
    for (k, at) in [0.25, 0.75].into_iter().enumerate() {
        let l = open(&page, &format!("at={at}"), true, &dir, &format!("team{k}"));
        assert_clean(&l.status, &format!("team #at={at}"));
        assert_eq!(l.status["robots"], 3, "{}", l.status);
        let step = l.status["step"].as_u64().unwrap();
        assert_eq!(step, (at * makespan as f64).round() as u64, "{}", l.status);
        let img = l.png.as_ref().unwrap();
        counts.push(
            colours
                .iter()
                .map(|&c| colour_pixels(img, &l.status["canvas"], c))
                .collect(),
        );
    }
    eprintln!("robot colour pixels at 25 and 75 %: {counts:?}");
    for (i, (a, b)) in counts[0].iter().zip(&counts[1]).enumerate() {
        assert!(
            a < b && *a > 0,
            "robot {i}'s walk does not grow: {a} pixels at 25 %, {b} at 75 %"
        );
    }

    // the scrubber runs to the makespan, in steps
    let l = open(&page, "at=1", false, &dir, "team-end");
    assert_clean(&l.status, "team #at=1");
    assert_eq!(l.status["last"], makespan, "{}", l.status);
    assert_eq!(l.status["scrubMax"], makespan, "{}", l.status);
    assert_eq!(l.status["scrubber"], makespan.to_string(), "{}", l.status);

    // a cell robot 1 covers: the page says whose area it is and at which step
    let robot = &doc["robots"][1];
    let runs = robot["cover"].as_array().unwrap();
    let run = &runs[runs.len() / 2];
    let k = run[0].as_u64().unwrap() as usize;
    let cell = &robot["path"][k];
    let (r, c) = (cell[0].as_u64().unwrap(), cell[1].as_u64().unwrap());
    let l = open(
        &page,
        &format!("at=0.5&hover={r},{c}"),
        false,
        &dir,
        "team-hover",
    );
    assert_clean(&l.status, "team hover");
    let text = l.status["hover"].as_str().unwrap();
    assert!(
        text.starts_with(&format!("cell {r},{c}: free, area of robot 1")),
        "{text}"
    );
    assert!(
        text.contains(&format!("covered by robot 1 at step {k}")),
        "{text} (expected robot 1 to cover it at step {k})"
    );
}

#[test]
fn view_draws_a_team_page_from_its_json() {
    let dir = tempdir("team-view");
    let (page, json) = make_page(&dir, "team", &["plan", "maps/h3.map", "--robots", "3"]);
    assert!(data_block(&page).contains("\"robots\":[{"));
    let (j, v) = (json.display().to_string(), dir.join("view.html"));
    let o = boustro(&["view", &j, "-o", &v.display().to_string()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        common::stdout(&o).contains("3 robots, makespan"),
        "{}",
        common::stdout(&o)
    );
    assert_eq!(data_block(&v), data_block(&page));
    let o = boustro(&[
        "view",
        &j,
        "--map",
        "maps/h3.map",
        "-o",
        &v.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(data_block(&v), data_block(&page));
    // another map: refused in one line
    let o = boustro(&[
        "view",
        &j,
        "--map",
        "maps/h1.map",
        "-o",
        &v.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("is for a 50 x 50 grid, the map is 5 x 5"),
        "{err}"
    );
}
