//! The encodings of the page's data: the map, runs of cells, flags, the walk, varints
//! and base64.

use boustro_grid::{Cell, Grid};
use serde::Serialize;

/// The map: `enc` is `bits` or `runs`, `data` base64.
#[derive(Serialize)]
pub(super) struct Encoded {
    pub(super) enc: &'static str,
    pub(super) data: String,
}

/// The map as bits or as runs of free cells, whichever is shorter.
pub(super) fn encode_grid(grid: &Grid) -> Encoded {
    let mut bits = vec![0u8; grid.len().div_ceil(8)];
    let mut free_runs: Vec<(usize, usize)> = Vec::new();
    for i in 0..grid.len() {
        if grid.is_free_index(i) {
            bits[i / 8] |= 1 << (i % 8);
            match free_runs.last_mut() {
                Some((a, n)) if *a + *n == i => *n += 1,
                _ => free_runs.push((i, 1)),
            }
        }
    }
    let runs = index_runs(&free_runs);
    if runs.len() < bits.len() {
        Encoded {
            enc: "runs",
            data: base64(&runs),
        }
    } else {
        Encoded {
            enc: "bits",
            data: base64(&bits),
        }
    }
}

/// Sorted distinct indices as runs `(first, length)`.
pub(super) fn runs_of_indices(sorted: &[usize]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for &i in sorted {
        match out.last_mut() {
            Some((a, n)) if *a + *n == i => *n += 1,
            _ => out.push((i, 1)),
        }
    }
    out
}

/// Runs `(first, length)` in increasing order as varint pairs (skipped, length).
pub(super) fn index_runs(runs: &[(usize, usize)]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut at = 0;
    for &(a, n) in runs {
        varint(&mut out, a.saturating_sub(at) as u64);
        varint(&mut out, n as u64);
        at = a + n;
    }
    out
}

/// Alternating run lengths of `false` and `true`, starting with `false`.
pub(super) fn encode_flags(flags: &[bool]) -> Vec<u8> {
    let mut out = Vec::new();
    let (mut want, mut n) = (false, 0u64);
    for &f in flags {
        if f != want {
            varint(&mut out, n);
            want = f;
            n = 0;
        }
        n += 1;
    }
    varint(&mut out, n);
    out
}

/// The code of a one-cell step (east = 0, then clockwise on screen), if it is one.
fn step_code(a: Cell, b: Cell) -> Option<u64> {
    let dr = i64::from(b.row) - i64::from(a.row);
    let dc = i64::from(b.col) - i64::from(a.col);
    Some(match (dr, dc) {
        (0, 1) => 0,
        (1, 1) => 1,
        (1, 0) => 2,
        (1, -1) => 3,
        (0, -1) => 4,
        (-1, -1) => 5,
        (-1, 0) => 6,
        (-1, 1) => 7,
        _ => return None,
    })
}

/// The walk as runs of step codes, with jumps (a planner's straight transitions, or a
/// cell repeated) spelled out.
pub(super) fn encode_walk(path: &[Cell]) -> Vec<u8> {
    let mut out = Vec::with_capacity(path.len() / 2 + 16);
    let mut run: Option<(u64, u64)> = None;
    let flush = |out: &mut Vec<u8>, run: &mut Option<(u64, u64)>| {
        if let Some((code, n)) = run.take() {
            varint(out, n * 16 + code);
        }
    };
    for w in path.windows(2) {
        match step_code(w[0], w[1]) {
            Some(code) => match &mut run {
                Some((c, n)) if *c == code => *n += 1,
                _ => {
                    flush(&mut out, &mut run);
                    run = Some((code, 1));
                }
            },
            None => {
                flush(&mut out, &mut run);
                varint(&mut out, 16 + 8);
                let dr = i64::from(w[1].row) - i64::from(w[0].row);
                let dc = i64::from(w[1].col) - i64::from(w[0].col);
                varint(&mut out, zigzag(dr));
                varint(&mut out, zigzag(dc));
            }
        }
    }
    flush(&mut out, &mut run);
    out
}

pub(super) fn zigzag(v: i64) -> u64 {
    ((v << 1) ^ (v >> 63)) as u64
}

pub(super) fn varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8 & 0x7f) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

/// Standard base64 with padding.
pub(super) fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                s.push(char::from(ABC[(n >> (18 - 6 * k)) as usize & 63]));
            } else {
                s.push('=');
            }
        }
    }
    s
}
