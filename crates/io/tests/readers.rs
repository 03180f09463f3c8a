//! The readers on small files written to temporary folders: valid maps, PGM comments,
//! and every kind of bad input giving a clear one-line error.

use boustro_io::{Format, LoadError, LoadOptions, UnknownCells, load};
use boustro_testkit::TempDir;
use std::path::Path;

/// A fresh empty directory for one test, removed when the guard is dropped (at the end
/// of the test, passed or failed).
fn tempdir(name: &str) -> TempDir {
    TempDir::new(&format!("boustro-io-{name}-{}", std::process::id()))
}

const YAML: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

fn err(path: &Path, opts: &LoadOptions) -> String {
    let e = load(path, opts).unwrap_err().to_string();
    assert!(!e.contains('\n'), "one line: {e}");
    e
}

#[test]
fn pgm_with_comments_in_the_header_reads() {
    let d = tempdir("comments");
    // comments after the magic, between width and height, and before maxval
    let mut bytes =
        b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n3 # width\n# another\n2\n# maxval next\n255\n"
            .to_vec();
    bytes.extend([254, 0, 205, 254, 254, 0]);
    std::fs::write(d.join("m.pgm"), &bytes).unwrap();
    let map = load(&d.join("m.pgm"), &LoadOptions::default()).unwrap();
    assert_eq!(map.format, Format::Image);
    assert_eq!(map.grid.to_ascii(), ".##\n..#\n");
    assert_eq!(map.meta, None);
    // and ASCII P2 with comments
    std::fs::write(d.join("a.pgm"), "P2\n# c\n2 2\n# c\n255\n255 0\n250 249\n").unwrap();
    let map = load(&d.join("a.pgm"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), ".#\n.#\n");
}

#[test]
fn truncated_pgm_is_an_error() {
    let d = tempdir("truncated");
    let mut bytes = b"P5\n10 10\n255\n".to_vec();
    bytes.extend([254u8; 37]);
    std::fs::write(d.join("t.pgm"), &bytes).unwrap();
    let e = err(&d.join("t.pgm"), &LoadOptions::default());
    assert!(
        e.contains("t.pgm") && e.contains("cannot decode the image"),
        "{e}"
    );
    // truncated inside the header
    std::fs::write(d.join("h.pgm"), b"P5\n10").unwrap();
    let e = err(&d.join("h.pgm"), &LoadOptions::default());
    assert!(e.contains("h.pgm"), "{e}");
    // not an image at all
    std::fs::write(d.join("x.png"), b"hello").unwrap();
    let e = err(&d.join("x.png"), &LoadOptions::default());
    assert!(e.contains("not a PNG or PGM image"), "{e}");
    std::fs::write(d.join("e.pgm"), b"").unwrap();
    let e = err(&d.join("e.pgm"), &LoadOptions::default());
    assert!(e.contains("empty file"), "{e}");
}

#[test]
fn huge_header_is_refused_before_decoding() {
    let d = tempdir("huge");
    std::fs::write(d.join("big.pgm"), b"P5\n1000000 1000000\n255\n\0\0").unwrap();
    let e = load(&d.join("big.pgm"), &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            LoadError::TooLarge {
                rows: 1_000_000,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("exceeds the limit"), "{e}");
    // a small limit applies to small maps too
    std::fs::write(d.join("s.pgm"), b"P5\n4 4\n255\n0000000000000000").unwrap();
    let opts = LoadOptions {
        max_cells: 15,
        ..LoadOptions::default()
    };
    assert!(matches!(
        load(&d.join("s.pgm"), &opts),
        Err(LoadError::TooLarge { .. })
    ));
}

#[test]
fn ros_yaml_reads_every_key() {
    let d = tempdir("ros");
    std::fs::write(d.join("m.pgm"), b"P2\n3 1\n255\n254 205 0\n").unwrap();
    std::fs::write(d.join("m.yaml"), YAML).unwrap();
    let map = load(&d.join("m.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), ".##\n");
    assert_eq!(
        (map.counts.free, map.counts.occupied, map.counts.unknown),
        (1, 1, 1)
    );
    let meta = map.meta.unwrap();
    assert_eq!((meta.resolution_m, meta.origin), (0.05, [-1.0, -2.0, 0.0]));
    // unknown as free
    let opts = LoadOptions {
        unknown: UnknownCells::Free,
        ..LoadOptions::default()
    };
    assert_eq!(
        load(&d.join("m.yaml"), &opts).unwrap().grid.to_ascii(),
        "..#\n"
    );
    // free_thresh 0.25 makes 205 free: thresholds are read
    std::fs::write(d.join("m.yaml"), YAML.replace("0.196", "0.25")).unwrap();
    assert_eq!(
        load(&d.join("m.yaml"), &LoadOptions::default())
            .unwrap()
            .grid
            .to_ascii(),
        "..#\n"
    );
    // negate: black is free, white occupied
    std::fs::write(d.join("m.yaml"), YAML.replace("negate: 0", "negate: 1")).unwrap();
    assert_eq!(
        load(&d.join("m.yaml"), &LoadOptions::default())
            .unwrap()
            .grid
            .to_ascii(),
        "##.\n"
    );
    // occupied_thresh is read: with 0.1, grey 205 (p = 0.196) is occupied
    std::fs::write(
        d.join("m.yaml"),
        YAML.replace("0.65", "0.1").replace("0.196", "0.05"),
    )
    .unwrap();
    let map = load(&d.join("m.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(
        (map.counts.free, map.counts.occupied, map.counts.unknown),
        (1, 2, 0)
    );
}

#[test]
fn ros_modes_scale_and_raw() {
    let d = tempdir("modes");
    // raw: values are occupancy percentages, 255 unknown
    std::fs::write(d.join("m.pgm"), b"P2\n4 1\n255\n0 100 50 255\n").unwrap();
    std::fs::write(d.join("m.yaml"), format!("{YAML}mode: raw\n")).unwrap();
    let map = load(&d.join("m.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(
        (map.counts.free, map.counts.occupied, map.counts.unknown),
        (1, 1, 2)
    );
    assert_eq!(map.grid.to_ascii(), ".###\n");
    // scale: a transparent pixel is unknown even if white
    let png = d.join("s.png");
    let img =
        image::RgbaImage::from_raw(2, 1, vec![255, 255, 255, 255, 255, 255, 255, 100]).unwrap();
    img.save(&png).unwrap();
    let yaml = YAML.replace("m.pgm", "s.png");
    std::fs::write(d.join("s.yaml"), format!("{yaml}mode: scale\n")).unwrap();
    let map = load(&d.join("s.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), ".#\n");
    assert_eq!(map.counts.unknown, 1);
    std::fs::write(d.join("s.yaml"), format!("{yaml}mode: fancy\n")).unwrap();
    let e = err(&d.join("s.yaml"), &LoadOptions::default());
    assert!(
        e.contains("`mode` is \"fancy\" (expected trinary, scale or raw)"),
        "{e}"
    );
}

#[test]
fn bad_yamls_give_clear_errors() {
    let d = tempdir("bad-yaml");
    std::fs::write(d.join("m.pgm"), b"P2\n1 1\n255\n254\n").unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "missing-image.yaml",
            YAML.replace("m.pgm", "nope.pgm"),
            "cannot read the image",
        ),
        (
            "negative.yaml",
            YAML.replace("0.05", "-0.05"),
            "`resolution` is -0.05 (expected metres per pixel",
        ),
        ("zero.yaml", YAML.replace("0.05", "0"), "`resolution` is 0"),
        (
            "no-res.yaml",
            YAML.replace("resolution: 0.05\n", ""),
            "missing key `resolution`",
        ),
        (
            "no-image.yaml",
            YAML.replace("image: m.pgm\n", ""),
            "missing key `image`",
        ),
        (
            "no-origin.yaml",
            YAML.replace("origin: [-1.0, -2.0, 0.0]\n", ""),
            "missing key `origin`",
        ),
        (
            "no-negate.yaml",
            YAML.replace("negate: 0\n", ""),
            "missing key `negate`",
        ),
        (
            "no-free.yaml",
            YAML.replace("free_thresh: 0.196\n", ""),
            "missing key `free_thresh`",
        ),
        (
            "short-origin.yaml",
            YAML.replace("[-1.0, -2.0, 0.0]", "[1, 2]"),
            "expected three finite numbers",
        ),
        (
            "negate2.yaml",
            YAML.replace("negate: 0", "negate: 2"),
            "`negate` is 2 (expected 0 or 1)",
        ),
        (
            "thresh.yaml",
            YAML.replace("0.65", "65"),
            "`occupied_thresh` is 65",
        ),
        (
            "order.yaml",
            YAML.replace("0.196", "0.9"),
            "above `occupied_thresh`",
        ),
        (
            "garbage.yaml",
            "image: [unclosed\n  : : :\n\t@@@".into(),
            "garbage.yaml:",
        ),
        ("list.yaml", "- 1\n- 2\n".into(), "list.yaml"),
        ("type.yaml", YAML.replace("0.05", "fast"), "type.yaml:2:"),
        ("empty.yaml", String::new(), "empty file"),
    ];
    for (name, text, needle) in cases {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let e = err(&p, &LoadOptions::default());
        eprintln!("{e}");
        assert!(e.contains(needle), "{name}: {e}");
        assert!(e.contains(name), "{name}: error names the file: {e}");
    }
    // not UTF-8
    std::fs::write(d.join("bin.yaml"), b"image: \xff\xfe\n").unwrap();
    let e = err(&d.join("bin.yaml"), &LoadOptions::default());
    assert!(e.contains("not UTF-8"), "{e}");
}

#[test]
fn plain_png_uses_luminance_alpha_and_threshold() {
    let d = tempdir("png");
    // white, light grey 251, grey 249, red, transparent white
    let px = [
        [255, 255, 255, 255],
        [251, 251, 251, 255],
        [249, 249, 249, 255],
        [255, 0, 0, 255],
        [255, 255, 255, 0],
    ];
    let img = image::RgbaImage::from_raw(5, 1, px.concat()).unwrap();
    img.save(d.join("p.png")).unwrap();
    let map = load(&d.join("p.png"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), "..###\n");
    assert_eq!(map.counts.unknown, 1);
    let opts = LoadOptions {
        free_threshold: 200,
        unknown: UnknownCells::Free,
        resolution_m: Some(0.1),
        ..LoadOptions::default()
    };
    let map = load(&d.join("p.png"), &opts).unwrap();
    assert_eq!(map.grid.to_ascii(), "...#.\n");
    assert_eq!(map.meta.unwrap().resolution_m, 0.1);
}

#[test]
fn format_by_extension_override_and_contents() {
    let d = tempdir("format");
    std::fs::write(d.join("m.txt"), "..#\n...\n").unwrap();
    assert_eq!(
        load(&d.join("m.txt"), &LoadOptions::default())
            .unwrap()
            .format,
        Format::Ascii
    );
    // a Moving AI map under a strange name, read by override and by sniffing
    let text = "type octile\nheight 1\nwidth 2\nmap\n.@\n";
    std::fs::write(d.join("m.grid"), text).unwrap();
    let opts = LoadOptions {
        format: Some(Format::MovingAi),
        ..LoadOptions::default()
    };
    assert_eq!(
        load(&d.join("m.grid"), &opts).unwrap().grid.to_ascii(),
        ".#\n"
    );
    assert_eq!(
        load(&d.join("m.grid"), &LoadOptions::default())
            .unwrap()
            .format,
        Format::MovingAi
    );
    std::fs::write(d.join("m.bin"), b"\x00\x01").unwrap();
    let e = err(&d.join("m.bin"), &LoadOptions::default());
    assert!(e.contains("unknown map format"), "{e}");
    // an ASCII file read as an image fails cleanly
    let opts = LoadOptions {
        format: Some(Format::Image),
        ..LoadOptions::default()
    };
    let e = err(&d.join("m.txt"), &opts);
    assert!(e.contains("not a PNG or PGM image"), "{e}");
    let e = err(&d.join("missing.map"), &LoadOptions::default());
    assert!(e.contains("missing.map"), "{e}");
}

#[test]
fn pgm_maxval_and_16_bit_are_scaled_to_8_bit() {
    let d = tempdir("maxval");
    // maxval 100: 100 is white (free), 50 mid grey, 0 black
    std::fs::write(d.join("m.pgm"), "P2\n3 1\n100\n100 50 0\n").unwrap();
    let map = load(&d.join("m.pgm"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), ".##\n");
    // 16-bit binary: 65535 white, 32768 grey
    let mut b = b"P5\n2 1\n65535\n".to_vec();
    b.extend([0xff, 0xff, 0x80, 0x00]);
    std::fs::write(d.join("w.pgm"), &b).unwrap();
    let map = load(&d.join("w.pgm"), &LoadOptions::default()).unwrap();
    assert_eq!(map.grid.to_ascii(), ".#\n");
    // a ROS map over the maxval-100 image: 50 of 100 is p = 0.5, unknown
    std::fs::write(d.join("m.yaml"), YAML).unwrap();
    let map = load(&d.join("m.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!(
        (map.counts.free, map.counts.unknown, map.counts.occupied),
        (1, 1, 1)
    );
}

mod no_panic {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Arbitrary bytes, or a valid PGM header followed by arbitrary bytes, read as an image
        /// or as a ROS YAML: an error or a map, never a panic.
        #[test]
        fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200), pgm in any::<bool>()) {
            // one folder per case, removed when the case ends
            let d = TempDir::new(&format!("boustro-io-fuzz-{}", std::process::id()));
            let mut data = if pgm { b"P5\n# c\n7 5\n255\n".to_vec() } else { Vec::new() };
            data.extend(&bytes);
            std::fs::write(d.join("x.pgm"), &data).unwrap();
            let _ = load(&d.join("x.pgm"), &LoadOptions::default());
            let mut yaml = b"image: x.pgm\nresolution: 0.05\n".to_vec();
            yaml.extend(&bytes);
            std::fs::write(d.join("x.yaml"), &yaml).unwrap();
            if let Err(e) = load(&d.join("x.yaml"), &LoadOptions::default()) {
                prop_assert!(!e.to_string().contains('\n'), "{}", e);
            }
        }
    }
}
