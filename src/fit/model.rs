//! The fitted model: a denominator of stable quadratic (and at most one linear) factors whose
//! roots lie within a box, parameterised without constraints, and residues solved linearly.
//!
//! All quantities are in the normalised variable `s' = s/ω_n` and in units of a reference
//! receptance, so that they are of order one.

use crate::system::poly;
use num_complex::Complex64;

/// A parameter beyond this magnitude has its factor within 5e-5 of a search limit.
pub(crate) const PINNED: f64 = 10.0;

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

fn logit(y: f64) -> f64 {
    let y = y.clamp(1e-6, 1.0 - 1e-6);
    (y / (1.0 - y)).ln()
}

/// The box the roots must stay in (normalised units): `r_min ≤ |root| ≤ r_max`, damping ratio of
/// complex pairs at least `zeta_min`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub r_min: f64,
    pub r_max: f64,
    pub zeta_min: f64,
}

/// Denominator factors `s'² + a s' + b` and `s' + σ`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Poles {
    pub quadratic: Vec<(f64, f64)>,
    pub linear: Option<f64>,
}

impl Bounds {
    fn b_range(&self) -> (f64, f64) {
        (2.0 * self.r_min.ln(), 2.0 * self.r_max.ln())
    }

    /// `(a_low, a_high)` for a given `b`: at least `zeta_min` damping if complex, and real roots
    /// (if any) within `[r_min, r_max]`.
    fn a_range(&self, b: f64) -> (f64, f64) {
        let hi = (self.r_max + b / self.r_max).min(self.r_min + b / self.r_min);
        (2.0 * self.zeta_min * b.sqrt(), hi)
    }

    /// The factors of the unconstrained parameters `p` (two per quadratic, then one for the
    /// linear factor if `linear`).
    pub fn poles(&self, p: &[f64], n_quad: usize, linear: bool) -> Poles {
        let (lb0, lb1) = self.b_range();
        let quadratic = (0..n_quad)
            .map(|q| {
                let b = (lb0 + (lb1 - lb0) * sigmoid(p[2 * q])).exp();
                let (a0, a1) = self.a_range(b);
                (a0 + (a1 - a0) * sigmoid(p[2 * q + 1]), b)
            })
            .collect();
        let linear = linear.then(|| {
            let (l0, l1) = (self.r_min.ln(), self.r_max.ln());
            (l0 + (l1 - l0) * sigmoid(p[2 * n_quad])).exp()
        });
        Poles { quadratic, linear }
    }

    /// The parameters of `poles`, each factor moved inside the box.
    pub fn params(&self, poles: &Poles) -> Vec<f64> {
        let (lb0, lb1) = self.b_range();
        let mut p = Vec::new();
        for &(a, b) in &poles.quadratic {
            let lb = b.ln().clamp(lb0, lb1);
            p.push(logit((lb - lb0) / (lb1 - lb0)));
            let (a0, a1) = self.a_range(lb.exp());
            p.push(logit((a - a0) / (a1 - a0)));
        }
        if let Some(s) = poles.linear {
            let (l0, l1) = (self.r_min.ln(), self.r_max.ln());
            p.push(logit((s.ln().clamp(l0, l1) - l0) / (l1 - l0)));
        }
        p
    }

    /// Whether a factor sits on a search limit.
    pub fn pinned(p: &[f64]) -> bool {
        p.iter().any(|v| v.abs() > PINNED)
    }
}

impl Poles {
    /// The factors of a set of roots (conjugate pairs and real roots, any order); unstable roots
    /// are reflected into the left half-plane, real roots are paired.
    pub fn from_roots(roots: &[Complex64]) -> Self {
        let mut reals: Vec<f64> = Vec::new();
        let mut quadratic = Vec::new();
        for r in roots {
            let re = -r.re.abs().max(1e-12 * r.norm());
            if r.im > 1e-9 * r.norm() {
                quadratic.push((-2.0 * re, re * re + r.im * r.im));
            } else if r.im.abs() <= 1e-9 * r.norm() {
                reals.push(-re);
            }
        }
        reals.sort_by(f64::total_cmp);
        for pair in reals.chunks(2) {
            if let [s1, s2] = pair {
                quadratic.push((s1 + s2, s1 * s2));
            }
        }
        let linear = (reals.len() % 2 == 1).then(|| reals[reals.len() - 1]);
        Poles { quadratic, linear }
    }

    /// Number of basis functions (the order).
    pub fn order(&self) -> usize {
        2 * self.quadratic.len() + usize::from(self.linear.is_some())
    }

    /// The basis `[s/Q₁, 1/Q₁, s/Q₂, …, 1/(s + σ)]` at `s`, into `out`.
    pub fn basis(&self, s: Complex64, out: &mut Vec<Complex64>) {
        out.clear();
        for &(a, b) in &self.quadratic {
            let d = 1.0 / (s * s + a * s + b);
            out.push(s * d);
            out.push(d);
        }
        if let Some(sig) = self.linear {
            out.push(1.0 / (s + sig));
        }
    }

    /// `Σ c_j φ_j(s)`.
    pub fn eval(&self, c: &[f64], s: Complex64, scratch: &mut Vec<Complex64>) -> Complex64 {
        self.basis(s, scratch);
        scratch.iter().zip(c).map(|(phi, c)| phi * *c).sum()
    }

    /// Ascending coefficients `(numerator, denominator)` of `Σ c_j φ_j` (the denominator monic).
    pub fn multiply_out(&self, c: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut factors: Vec<Vec<f64>> = self
            .quadratic
            .iter()
            .map(|&(a, b)| vec![b, a, 1.0])
            .collect();
        let mut nums: Vec<Vec<f64>> = (0..self.quadratic.len())
            .map(|q| vec![c[2 * q + 1], c[2 * q]])
            .collect();
        if let Some(sig) = self.linear {
            factors.push(vec![sig, 1.0]);
            nums.push(vec![c[c.len() - 1]]);
        }
        let den = factors.iter().fold(vec![1.0], |acc, f| poly::mul(&acc, f));
        let n = self.order();
        let mut num = vec![0.0; n];
        for (q, nq) in nums.iter().enumerate() {
            let others = factors
                .iter()
                .enumerate()
                .filter(|(r, _)| *r != q)
                .fold(vec![1.0], |acc, (_, f)| poly::mul(&acc, f));
            for (i, v) in poly::mul(nq, &others).iter().enumerate() {
                num[i] += v;
            }
        }
        (num, den)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_round_trip_and_stay_in_the_box() {
        let b = Bounds {
            r_min: 0.01,
            r_max: 100.0,
            zeta_min: 1e-3,
        };
        let poles = Poles {
            quadratic: vec![(0.6, 1.0), (30.0, 20.0)],
            linear: Some(3.0),
        };
        let p = b.params(&poles);
        let back = b.poles(&p, 2, true);
        for (x, y) in poles.quadratic.iter().zip(&back.quadratic) {
            assert!((x.0 / y.0 - 1.0).abs() < 1e-9 && (x.1 / y.1 - 1.0).abs() < 1e-9);
        }
        assert!((back.linear.unwrap() / 3.0 - 1.0).abs() < 1e-9);
        // any parameters give roots inside the box
        for v in [-50.0, -3.0, 0.0, 2.0, 50.0] {
            let ps = b.poles(&[v, -v, v], 1, true);
            let (a, bb) = ps.quadratic[0];
            let disc = a * a - 4.0 * bb;
            let roots: Vec<f64> = if disc >= 0.0 {
                vec![(a - disc.sqrt()) / 2.0, (a + disc.sqrt()) / 2.0]
            } else {
                vec![bb.sqrt()]
            };
            for r in roots {
                assert!(
                    (0.01 * (1.0 - 1e-6)..=100.0 * (1.0 + 1e-6)).contains(&r),
                    "{r}"
                );
            }
        }
    }

    #[test]
    fn multiplied_out_form_equals_the_partial_fractions() {
        let poles = Poles {
            quadratic: vec![(0.6, 1.0), (3.0, 20.0)],
            linear: Some(3.0),
        };
        let c = [0.1, 0.7, -0.2, 2.0, 0.4];
        let (num, den) = poles.multiply_out(&c);
        let mut scratch = Vec::new();
        for w in [0.01, 0.3, 1.0, 7.0] {
            let s = Complex64::new(0.0, w);
            let direct = poles.eval(&c, s, &mut scratch);
            let prod = poly::eval_complex(&num, s) / poly::eval_complex(&den, s);
            assert!((direct - prod).norm() < 1e-12 * direct.norm());
        }
        let r = poly::roots(&den).unwrap();
        let back = Poles::from_roots(&r);
        assert_eq!(back.order(), 5);
    }
}
