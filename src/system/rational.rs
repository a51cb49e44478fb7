//! A strictly proper rational receptance (the paper's eq. 4, any order).

use super::fixed::{states, states_mut, Chain4, Part};
use super::poly;
use super::{eigenvalues, Receptance, StateSpace};
use crate::error::{validate, Error, Result};
use crate::limits::{MAX_RATIONAL_ORDER, MIN_POLE_DAMPING_RATIO, RECEPTANCE_SCALE_M_PER_N};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A strictly proper, strictly stable rational receptance
///
/// ```text
/// H(s) = (b₁ s^{n−1} + … + b_n) / (s^n + a₁ s^{n−1} + … + a_n),   s = iω
/// ```
///
/// in SI units (m/N), with every pole in the open left half-plane.
///
/// # Realisation
/// The direct companion form is badly scaled (`a₄ ~ 10¹²` for a track). The realisation uses
/// the time scale `ω₀ = a_n^{1/n}`: with `a'_i = a_i/ω₀^i`, `b'_j = b_j/ω₀^j` the states obey
/// `ż = ω₀ (A' z + B' u)`, `y = C' z`, with `A'` the companion matrix of the `a'` (all of order
/// one). The transfer function is unchanged.
///
/// # Passivity
/// A receptance is passive (the system cannot give energy to whatever drives it) when
/// `Im H(iω) ≤ 0` for every `ω > 0`. [`Rational::passivity`] decides this *exactly* for all
/// frequencies, not on a grid: `Im H(iω) = ω Q(ω²) / |D(iω)|²` with a real polynomial `Q` of
/// degree `n − 1`, and `Q ≤ 0` on `[0, ∞)` is checked from its positive real roots.
///
/// ```
/// use wheelrail::system::{Rational, Receptance};
/// // a mass-spring-damper: H = 1/(m s² + c s + k) = (1/m)/(s² + (c/m) s + k/m)
/// let (m, c, k) = (100.0, 2e4, 1e8);
/// let h = Rational::new(vec![0.0, 1.0 / m], vec![c / m, k / m]).unwrap();
/// assert!((h.static_receptance_m_per_n() - 1.0 / k).abs() < 1e-20);
/// assert!(h.passivity().is_passive());
/// // s²+1 has poles on the imaginary axis: refused
/// assert!(Rational::new(vec![0.0, 1.0], vec![0.0, 1.0]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Rational {
    b: Vec<f64>,
    a: Vec<f64>,
    omega0: f64,
    /// `a'_1 … a'_n`.
    a_scaled: Vec<f64>,
    /// Output vector `C' = [b'_n, …, b'_1]`: the coefficient of `s'^k` is `C'[k]`.
    c_scaled: Vec<f64>,
}

impl Rational {
    /// From numerator `b = [b₁ … b_n]` and denominator `a = [a₁ … a_n]` coefficients (SI units,
    /// highest power first, the denominator's leading 1 omitted).
    ///
    /// # Errors
    /// Empty, non-finite or mismatched coefficients; an order above
    /// [`MAX_RATIONAL_ORDER`]; `a_n ≤ 0`, or a time scale `a_n^{1/n}` outside
    /// `[10⁻⁶, 10¹³]` rad/s; a denominator with a root in the closed right
    /// half-plane (unstable), damped less than [`MIN_POLE_DAMPING_RATIO`], or whose roots cannot
    /// be computed; normalised denominator coefficients beyond 10¹⁵⁰; a numerator whose
    /// normalised coefficients `b_j / ω₀^j` (the receptance's scale, m/N) exceed
    /// [`RECEPTANCE_SCALE_M_PER_N`].
    pub fn new(numerator: Vec<f64>, denominator: Vec<f64>) -> Result<Self> {
        let (b, a) = (numerator, denominator);
        validate::finite_slice("a", &a)?;
        validate::finite_slice("b", &b)?;
        crate::limits::check("a", a.len(), MAX_RATIONAL_ORDER, "poles")?;
        validate::same_len("b", b.len(), a.len())?;
        let n = a.len();
        validate::positive(&format!("a[{}]", n - 1), a[n - 1])?;
        let omega0 = a[n - 1].powf(1.0 / n as f64);
        if !(1e-6..=1e13).contains(&omega0) {
            return Err(Error::param(
                &format!("a[{}]", n - 1),
                a[n - 1],
                format!(
                    "puts the time scale a_n^(1/n) = {omega0:e} rad/s outside [1e-6, 1e13] rad/s"
                ),
            ));
        }
        let a_scaled: Vec<f64> = a
            .iter()
            .enumerate()
            .map(|(i, ai)| ai / omega0.powi(i as i32 + 1))
            .collect();
        let c_scaled: Vec<f64> = (0..n)
            .map(|j| b[n - 1 - j] / omega0.powi((n - j) as i32))
            .collect();
        if !(omega0.is_finite() && omega0 > 0.0) || a_scaled.iter().any(|v| !(v.abs() <= 1e150)) {
            return Err(Error::input(
                "a",
                "the coefficients span too many orders of magnitude to be realised",
            ));
        }
        if let Some(j) = c_scaled
            .iter()
            .position(|v| !(v.abs() <= RECEPTANCE_SCALE_M_PER_N))
        {
            return Err(Error::input(
                "b",
                format!(
                    "b[{}] = {:e} puts a receptance scale of {:e} m/N beyond the {RECEPTANCE_SCALE_M_PER_N:e} m/N limit",
                    n - 1 - j,
                    b[n - 1 - j],
                    c_scaled[j]
                ),
            ));
        }
        let r = Self {
            b,
            a,
            omega0,
            a_scaled,
            c_scaled,
        };
        let poles = r.poles_checked()?;
        if let Some(p) = poles.iter().find(|p| p.re >= 0.0) {
            return Err(Error::input(
                "a",
                format!(
                    "the denominator has a root {:e}{:+e}i rad/s that is not stable",
                    p.re, p.im
                ),
            ));
        }
        if let Some(p) = poles
            .iter()
            .find(|p| !(-p.re >= MIN_POLE_DAMPING_RATIO * p.norm()))
        {
            return Err(Error::input(
                "a",
                format!(
                    "the denominator has a root {:e}{:+e}i rad/s damped less than the {MIN_POLE_DAMPING_RATIO:e} limit",
                    p.re, p.im
                ),
            ));
        }
        Ok(r)
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// Numerator coefficients `b₁ … b_n`.
    pub fn numerator(&self) -> &[f64] {
        &self.b
    }

    /// Denominator coefficients `a₁ … a_n`.
    pub fn denominator(&self) -> &[f64] {
        &self.a
    }

    /// The realisation's time scale `ω₀ = a_n^{1/n}`, rad/s.
    pub fn time_scale_rad_per_s(&self) -> f64 {
        self.omega0
    }

    /// Static receptance `H(0) = b_n / a_n`, m/N.
    pub fn static_receptance_m_per_n(&self) -> f64 {
        self.b[self.b.len() - 1] / self.a[self.a.len() - 1]
    }

    /// The poles (roots of the denominator), rad/s; all have `Re < 0`.
    pub fn poles(&self) -> Vec<Complex64> {
        // computed once successfully in `new`, so the capped iteration converges again
        self.poles_checked().unwrap_or_default()
    }

    fn poles_checked(&self) -> Result<Vec<Complex64>> {
        let n = self.order();
        let mut c = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            c[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            c[(n - 1, j)] = -self.a_scaled[n - 1 - j];
        }
        let ev = eigenvalues(&c).filter(|e| e.len() == n).ok_or_else(|| {
            Error::input("a", "the roots of the denominator could not be computed")
        })?;
        Ok(ev.into_iter().map(|p| p * self.omega0).collect())
    }

    /// The largest pole magnitude, rad/s: the fastest time scale of the realisation.
    pub fn max_pole_magnitude_rad_per_s(&self) -> f64 {
        self.poles().iter().map(|p| p.norm()).fold(0.0, f64::max)
    }

    /// Whether `Im H(iω) ≤ 0` at every frequency (exact, see the type's documentation).
    pub fn passivity(&self) -> Passivity {
        passivity(&self.c_scaled, &self.a_scaled, self.omega0)
    }

    /// The realisation `ż = ω₀ (A' z + B' u)`, `y = C' z`.
    ///
    /// # Errors
    /// None for a validated receptance (the entries are finite).
    pub fn state_space(&self) -> Result<StateSpace> {
        let n = self.order();
        let w0 = self.omega0;
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = w0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -w0 * self.a_scaled[n - 1 - j];
        }
        let mut b = DVector::zeros(n);
        b[n - 1] = w0;
        StateSpace::new(a, b, DVector::from_column_slice(&self.c_scaled))
    }

    /// `ż` for input `u` (allocation-free; slices of length `n`).
    #[inline(always)]
    pub(crate) fn derivative(&self, z: &[f64], u: f64, dz: &mut [f64]) {
        if let Some(k) = self.chain4() {
            // the paper's fourth-order track, unrolled
            return k.derivative(states(z), u, states_mut(dz));
        }
        let (w0, n) = (self.omega0, self.a_scaled.len());
        // a slice shorter than the order panics here, as the order-4 kernel's does
        let (z, dz) = (&z[..n], &mut dz[..n]);
        let acc = u - self
            .a_scaled
            .iter()
            .rev()
            .zip(z)
            .map(|(a, z)| a * z)
            .sum::<f64>();
        for i in 0..n - 1 {
            dz[i] = w0 * z[i + 1];
        }
        dz[n - 1] = w0 * acc;
    }

    /// The order-4 kernel of [`Rational::derivative`] and [`Rational::output`].
    #[inline(always)]
    fn chain4(&self) -> Option<Chain4> {
        match (self.a_scaled.as_slice(), self.c_scaled.as_slice()) {
            (&[a1, a2, a3, a4], &[c0, c1, c2, c3]) => Some(Chain4 {
                omega0: self.omega0,
                a: [a1, a2, a3, a4],
                c: [c0, c1, c2, c3],
            }),
            _ => None,
        }
    }

    /// The order-4 form.
    pub(crate) fn fixed_form(&self) -> Option<super::FixedForm> {
        self.chain4()
            .map(|k| super::FixedForm(super::Form::Chain4(k)))
    }

    /// `y = C' z`.
    #[inline(always)]
    pub(crate) fn output(&self, z: &[f64]) -> f64 {
        if let Some(k) = self.chain4() {
            return k.output(states(z));
        }
        self.c_scaled
            .iter()
            .zip(&z[..self.c_scaled.len()])
            .map(|(c, z)| c * z)
            .sum()
    }

    /// The state at rest under a constant input `u`.
    pub(crate) fn static_state(&self, u: f64, state: &mut [f64]) {
        state.fill(0.0);
        state[0] = u / self.a_scaled[self.order() - 1];
    }
}

impl Receptance for Rational {
    fn receptance(&self, w: f64) -> Complex64 {
        // evaluate in the scaled variable s' = iω/ω₀; above |s'| = 1 in u = 1/s', so that no
        // power of s' can overflow
        let s = Complex64::new(0.0, w / self.omega0);
        if s.im.abs() <= 1.0 {
            let mut den = Complex64::new(1.0, 0.0);
            for ai in &self.a_scaled {
                den = den * s + ai;
            }
            let mut num = Complex64::new(0.0, 0.0);
            for c in self.c_scaled.iter().rev() {
                num = num * s + c;
            }
            num / den
        } else {
            // H = u (c_{n−1} + c_{n−2} u + … + c_0 u^{n−1}) / (1 + a'_1 u + … + a'_n u^n)
            let u = 1.0 / s;
            let mut den = Complex64::new(0.0, 0.0);
            for ai in self.a_scaled.iter().rev() {
                den = (den + ai) * u;
            }
            den += 1.0;
            let mut num = Complex64::new(0.0, 0.0);
            for c in &self.c_scaled {
                num = num * u + c;
            }
            u * num / den
        }
    }
}

/// The outcome of an exact passivity test.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Passivity {
    violation: Option<FrequencyInterval>,
}

impl Passivity {
    /// Whether `Im H(iω) ≤ 0` for every `ω > 0`.
    pub fn is_passive(&self) -> bool {
        self.violation.is_none()
    }

    /// The first frequency interval in which `Im H > 0`.
    pub fn violation(&self) -> Option<FrequencyInterval> {
        self.violation
    }
}

/// A frequency interval `[low, high)`, Hz, possibly unbounded above.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FrequencyInterval {
    low_hz: f64,
    high_hz: Option<f64>,
}

impl FrequencyInterval {
    pub(crate) fn new(low_hz: f64, high_hz: f64) -> Self {
        Self {
            low_hz,
            high_hz: Some(high_hz).filter(|h| h.is_finite()),
        }
    }
    /// Lower end, Hz.
    pub fn low_hz(&self) -> f64 {
        self.low_hz
    }
    /// Upper end, Hz (`None`: the interval extends to all higher frequencies).
    pub fn high_hz(&self) -> Option<f64> {
        self.high_hz
    }
    /// `(low, high)`, Hz, with `high = ∞` for an unbounded interval.
    pub(crate) fn bounds(&self) -> (f64, f64) {
        (self.low_hz, self.high_hz.unwrap_or(f64::INFINITY))
    }
}

impl std::fmt::Display for FrequencyInterval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.high_hz {
            Some(h) => write!(f, "between {:e} and {h:e} Hz", self.low_hz),
            None => write!(f, "above {:e} Hz", self.low_hz),
        }
    }
}

/// The exact passivity test on `N(s')/D(s')` with ascending numerator coefficients `num` and the
/// monic denominator `s'^n + a'_1 s'^{n−1} + … + a'_n`, in the variable `s' = s/ω₀`.
fn passivity(num: &[f64], a_scaled: &[f64], omega0: f64) -> Passivity {
    let mut den: Vec<f64> = a_scaled.iter().rev().copied().collect();
    den.push(1.0);
    let to_hz = |w: f64| omega0 * w / (2.0 * std::f64::consts::PI);
    Passivity {
        violation: poly::first_active_interval(num, &den)
            .map(|(lo, hi)| FrequencyInterval::new(to_hz(lo), to_hz(hi))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;
    use crate::system::StateSpaceModel;

    /// Grid oracle: the sign of `Im H` on a dense log grid.
    fn grid_passive(h: &Rational) -> bool {
        (0..20_000).all(|i| {
            let f = 1e-3 * 1e9f64.powf(i as f64 / 19_999.0);
            h.receptance_hz(f).im <= 1e-12 * h.receptance_hz(f).norm()
        })
    }

    struct Wrap(Rational);
    impl Receptance for Wrap {
        fn receptance(&self, w: f64) -> Complex64 {
            self.0.receptance(w)
        }
    }
    impl StateSpaceModel for Wrap {
        fn state_dim(&self) -> usize {
            self.0.order()
        }
        fn state_space(&self) -> Result<StateSpace> {
            self.0.state_space()
        }
        fn derivative(&self, z: &[f64], u: f64, dz: &mut [f64]) {
            self.0.derivative(z, u, dz)
        }
        fn output(&self, z: &[f64]) -> f64 {
            self.0.output(z)
        }
    }

    fn reference_fit() -> Rational {
        Rational::new(
            vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
            vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
        )
        .unwrap()
    }

    #[test]
    fn realisation_and_poles() {
        let t = reference_fit();
        assert_realises_receptance(&Wrap(t.clone()), 1e-9);
        let mut p = t.poles();
        p.sort_by(|x, y| x.im.total_cmp(&y.im));
        let expect = [
            (-641.0, -3292.0),
            (-396.0, -496.0),
            (-396.0, 496.0),
            (-641.0, 3292.0),
        ];
        for (p, (re, im)) in p.iter().zip(expect) {
            assert!((p.re - re).abs() < 2.0 && (p.im - im).abs() < 2.0, "{p}");
        }
        // order 6 takes the generic (non-unrolled) path
        let six = Rational::new(
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            vec![6.0, 15.0, 20.0, 15.0, 6.0, 1.0],
        )
        .unwrap();
        assert_realises_receptance(&Wrap(six), 1e-9);
        let mut z = vec![0.0; 4];
        t.static_state(1e5, &mut z);
        assert!((t.output(&z) / (1e5 * t.static_receptance_m_per_n()) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn exact_passivity_agrees_with_a_dense_grid() {
        let t = reference_fit();
        assert!(t.passivity().is_passive() && grid_passive(&t));
        // a negative numerator s-term makes Im H > 0 at low frequency: H = (−s + 1)/(s² + s + 1)
        let bad = Rational::new(vec![-1.0, 1.0], vec![1.0, 1.0]).unwrap();
        assert!(!grid_passive(&bad));
        let v = bad.passivity();
        assert!(!v.is_passive());
        let (lo, hi) = v.violation().unwrap().bounds();
        // Im H = ω(−(1 − ω²) − 1)/|D|² ... positive for ω² < 2? check the reported band holds a violation
        let mid = if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            2.0 * lo.max(0.1)
        };
        assert!(bad.receptance_hz(mid).im > 0.0, "{lo} {hi}");
        // random stable rationals: exact and grid tests agree
        let mut seed = 12345u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 10_000) as f64 / 10_000.0
        };
        let mut agreed = 0;
        for _ in 0..200 {
            // product of two stable quadratics, random numerator
            let (w1, z1, w2, z2) = (
                0.2 + 3.0 * rnd(),
                0.05 + rnd(),
                0.2 + 3.0 * rnd(),
                0.05 + rnd(),
            );
            let d = poly::mul(
                &[w1 * w1, 2.0 * z1 * w1, 1.0],
                &[w2 * w2, 2.0 * z2 * w2, 1.0],
            );
            let a = vec![d[3], d[2], d[1], d[0]];
            let b: Vec<f64> = (0..4).map(|_| rnd() - 0.3).collect();
            let Ok(h) = Rational::new(b, a) else { continue };
            assert_eq!(h.passivity().is_passive(), grid_passive(&h), "{h:?}");
            agreed += 1;
        }
        assert!(agreed > 150);
    }
}
