//! Hostile values: plausible numbers most of the time at low hostility, and NaN, ±∞, zero,
//! signs flipped, subnormals, extremes, empty, huge and unsorted vectors as hostility rises.

use crate::cx::Cx;
use rand::Rng;

const SPECIAL: [f64; 18] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    1e-12,
    1e12,
    1e30,
];

const SPECIAL_COUNTS: [usize; 12] = [
    0,
    1,
    2,
    3,
    63,
    64,
    65,
    1 << 20,
    1 << 32,
    1 << 40,
    usize::MAX / 2,
    usize::MAX,
];

impl Cx {
    fn hostile(&mut self) -> bool {
        self.rng.random_bool(self.hostility)
    }

    /// Any special float.
    pub fn special(&mut self) -> f64 {
        SPECIAL[self.rng.random_range(0..SPECIAL.len())]
    }

    /// A float near `typical` (within a factor 3), or, with the case's hostility, a special one
    /// or one scaled by up to 10^±8.
    pub fn num(&mut self, typical: f64) -> f64 {
        if self.hostile() {
            if self.rng.random_bool(0.6) {
                self.special()
            } else {
                let sign = if self.rng.random_bool(0.3) { -1.0 } else { 1.0 };
                sign * typical * 10f64.powf(self.rng.random_range(-8.0..8.0))
            }
        } else {
            typical * 10f64.powf(self.rng.random_range(-0.5..0.5))
        }
    }

    /// A float in `[lo, hi]`, or hostile.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        if self.hostile() {
            self.special()
        } else {
            self.rng.random_range(lo..=hi)
        }
    }

    /// A count near `typical`, or a special one (0, 1, 2⁴⁰, `usize::MAX`, …).
    pub fn count(&mut self, typical: usize) -> usize {
        if self.hostile() {
            SPECIAL_COUNTS[self.rng.random_range(0..SPECIAL_COUNTS.len())]
        } else {
            let t = typical.max(1) as f64;
            (t * 10f64.powf(self.rng.random_range(-0.5..0.5))).round() as usize
        }
    }

    /// A length for a vector the harness itself allocates (at most 2²⁰ elements).
    pub fn len(&mut self, typical: usize) -> usize {
        self.count(typical).min(1 << 20)
    }

    pub fn seed(&mut self) -> u64 {
        if self.hostile() {
            [0, 1, u64::MAX][self.rng.random_range(0..3)]
        } else {
            self.rng.random()
        }
    }

    /// A vector of `num(typical)` values, of length `len(typical_len)`.
    pub fn vec(&mut self, typical_len: usize, typical: f64) -> Vec<f64> {
        let n = self.len(typical_len);
        (0..n).map(|_| self.num(typical)).collect()
    }

    /// An increasing, log-spaced vector from `lo` to `hi` (sometimes shuffled, repeated or
    /// with hostile entries).
    pub fn log_grid(&mut self, typical_len: usize, lo: f64, hi: f64) -> Vec<f64> {
        let n = self.len(typical_len);
        let mut v: Vec<f64> = (0..n)
            .map(|i| lo * (hi / lo).powf(i as f64 / (n.max(2) - 1) as f64))
            .collect();
        if self.hostile() && n > 1 {
            match self.rng.random_range(0..3) {
                0 => v.reverse(),
                1 => v[n / 2] = v[0],
                _ => {
                    let i = self.rng.random_range(0..n);
                    v[i] = self.special();
                }
            }
        }
        v
    }

    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.rng.random_range(0..items.len())]
    }

    pub fn coin(&mut self, p: f64) -> bool {
        self.rng.random_bool(p)
    }

    pub fn int(&mut self, lo: i64, hi: i64) -> i64 {
        if self.hostile() {
            self.pick(&[
                i64::from(i32::MIN),
                -1000,
                -61,
                61,
                1000,
                i64::from(i32::MAX),
            ])
        } else {
            self.rng.random_range(lo..=hi)
        }
    }
}
