//! Headers that claim enormous maps: refused by the cell limit before decoding, and with
//! the limit raised to `u64::MAX`, an error instead of an aborted process (found while
//! building the bad-input corpus: the grid and the image decoder allocated first and
//! aborted on failure; the netpbm decoder's 32-bit size arithmetic overflowed).

use boustro_grid::io::{MapError, ReadOptions, parse_movingai};
use boustro_io::{LoadError, LoadOptions, load_image_from_bytes};
use std::path::Path;

fn png_header(width: u32, height: u32) -> Vec<u8> {
    // signature, a valid IHDR (8-bit grey), an empty IDAT and IEND: no image data
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = width.to_be_bytes().to_vec();
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    for (kind, data) in [(&b"IHDR"[..], &ihdr[..]), (b"IDAT", &[]), (b"IEND", &[])] {
        png.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        png.extend(&body);
        png.extend(crc32(&body).to_be_bytes());
    }
    png
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn unlimited() -> LoadOptions {
    LoadOptions {
        max_cells: u64::MAX,
        ..LoadOptions::default()
    }
}

#[test]
fn huge_png_header_is_refused_by_the_cell_limit() {
    let png = png_header(1_000_000_000, 1_000_000_000);
    let e = load_image_from_bytes(&png, Path::new("h.png"), &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            LoadError::TooLarge {
                rows: 1_000_000_000,
                cols: 1_000_000_000,
                limit: 100_000_000,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn huge_png_with_no_limit_is_an_error_not_an_abort() {
    let png = png_header(1_000_000_000, 1_000_000_000);
    let e = load_image_from_bytes(&png, Path::new("h.png"), &unlimited())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("h.png: cannot allocate memory"), "{e}");
}

#[test]
fn huge_pgm_with_no_limit_is_an_error_not_a_panic() {
    // 10^5 x 10^5: the netpbm decoder's u32 byte count overflows
    let e = load_image_from_bytes(
        b"P5\n100000 100000\n255\n",
        Path::new("h.pgm"),
        &unlimited(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("too large for a netpbm image"), "{e}");
    // 10^9 x 10^9: the decoder would allocate 10^18 bytes
    let e = load_image_from_bytes(
        b"P5\n1000000000 1000000000\n255\n",
        Path::new("h.pgm"),
        &unlimited(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("too large for a netpbm image"), "{e}");
}

#[test]
fn pgm_shorter_than_its_pixels_is_refused_before_decoding() {
    // within every limit, but 2 bytes for 20000 x 20000 pixels
    let e = load_image_from_bytes(
        b"P5\n20000 20000\n255\n\0\0",
        Path::new("t.pgm"),
        &unlimited(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("t.pgm: cannot decode the image (20000 x 20000 pixels): the file has 21 bytes (expected at least 400000000 bytes"),
        "{e}"
    );
    // a P4 bitmap packs 8 pixels a byte: 2 rows of 9 pixels need 4 bytes
    let ok = load_image_from_bytes(b"P4\n9 2\n\0\0\0\0", Path::new("b.pbm"), &unlimited());
    assert!(ok.is_ok(), "{:?}", ok.err());
}

#[test]
fn huge_movingai_header_with_no_limit_is_an_error_not_an_abort() {
    let e = parse_movingai(
        "type octile\nheight 1000000000\nwidth 1000000000\nmap\n",
        Path::new("h.map"),
        ReadOptions {
            max_cells: u64::MAX,
        },
    )
    .unwrap_err();
    assert!(matches!(e, MapError::Parse { line: 4, .. }), "{e}");
    assert!(e.to_string().contains("cannot allocate memory"), "{e}");
}
