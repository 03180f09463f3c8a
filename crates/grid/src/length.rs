use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign};

/// An exact walk length on a grid: `straight + diagonal * sqrt(2)` units.
///
/// Both counts are whole numbers, so two lengths compare exactly (no floating point
/// rounding): the comparison squares integers in `i128`.
///
/// ```
/// use boustro_grid::Length;
/// let a = Length::new(3, 0); // 3
/// let b = Length::new(0, 2); // 2.828...
/// assert!(b < a);
/// assert!(Length::new(1, 1) < Length::new(0, 2) + Length::new(1, 0));
/// assert!((Length::new(1, 1).to_f64() - 2.414213562373095).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Length {
    /// Number of straight (unit) steps.
    pub straight: u64,
    /// Number of diagonal (`sqrt(2)`) steps.
    pub diagonal: u64,
}

impl Length {
    /// Zero length.
    pub const ZERO: Length = Length {
        straight: 0,
        diagonal: 0,
    };
    /// One straight step.
    pub const STRAIGHT: Length = Length {
        straight: 1,
        diagonal: 0,
    };
    /// One diagonal step.
    pub const DIAGONAL: Length = Length {
        straight: 0,
        diagonal: 1,
    };

    /// A length of `straight` unit steps and `diagonal` diagonal steps.
    pub const fn new(straight: u64, diagonal: u64) -> Self {
        Length { straight, diagonal }
    }

    /// The value in units, `straight + diagonal * sqrt(2)`.
    pub fn to_f64(self) -> f64 {
        self.straight as f64 + self.diagonal as f64 * std::f64::consts::SQRT_2
    }

    /// Total number of steps.
    pub fn steps(self) -> u64 {
        self.straight + self.diagonal
    }

    /// The octile distance between two cells: the shortest 8-connected walk length
    /// on an empty grid.
    pub fn octile(dr: u64, dc: u64) -> Length {
        let (lo, hi) = if dr < dc { (dr, dc) } else { (dc, dr) };
        Length::new(hi - lo, lo)
    }
}

impl Ord for Length {
    fn cmp(&self, other: &Self) -> Ordering {
        // sign of (a1 - a2) + (b1 - b2) * sqrt(2)
        let da = self.straight as i128 - other.straight as i128;
        let db = self.diagonal as i128 - other.diagonal as i128;
        match (da.signum(), db.signum()) {
            (0, s) | (s, 0) => s.cmp(&0),
            (1, 1) => Ordering::Greater,
            (-1, -1) => Ordering::Less,
            (1, _) => (da * da).cmp(&(2 * db * db)), // da > 0 > db
            _ => (2 * db * db).cmp(&(da * da)),      // db > 0 > da
        }
    }
}

impl PartialOrd for Length {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Add for Length {
    type Output = Length;
    fn add(self, rhs: Length) -> Length {
        Length::new(self.straight + rhs.straight, self.diagonal + rhs.diagonal)
    }
}

impl AddAssign for Length {
    fn add_assign(&mut self, rhs: Length) {
        self.straight += rhs.straight;
        self.diagonal += rhs.diagonal;
    }
}

impl fmt::Display for Length {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.to_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn order_matches_float_when_far_apart(a in 0u64..10_000, b in 0u64..10_000, c in 0u64..10_000, d in 0u64..10_000) {
            let x = Length::new(a, b);
            let y = Length::new(c, d);
            let fx = x.to_f64();
            let fy = y.to_f64();
            if (fx - fy).abs() > 1e-6 {
                prop_assert_eq!(x < y, fx < fy);
            }
            prop_assert_eq!(x == y, a == c && b == d);
            prop_assert_eq!(x.cmp(&y), y.cmp(&x).reverse());
        }
    }

    #[test]
    fn close_values_compare_exactly() {
        // 99 diagonal steps = 140.0071..., 140 straight steps = 140
        assert!(Length::new(140, 0) < Length::new(0, 99));
        // 41 diagonal = 57.982..., 58 straight
        assert!(Length::new(0, 41) < Length::new(58, 0));
        assert!(Length::octile(3, 5) == Length::new(2, 3));
    }
}
