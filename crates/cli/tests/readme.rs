//! The README's example summary is what the binary prints (so it cannot go stale).

mod common;
use common::{boustro, repo, stdout};

#[test]
fn the_readme_example_is_the_binarys_output() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let intro = "Example (`boustro plan maps/h2.map --planner paper`):\n\n```\n";
    let at = readme.find(intro).expect("the README's example block") + intro.len();
    let block = &readme[at..at + readme[at..].find("```").unwrap()];
    let o = boustro(&["plan", "maps/h2.map", "--planner", "paper"]);
    assert!(o.status.success());
    assert_eq!(
        block,
        stdout(&o),
        "README.md's example is stale: paste the output above"
    );
}
