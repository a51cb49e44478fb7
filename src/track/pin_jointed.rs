//! A continuously supported rail with a pin joint (a hinge: fish-plated rail joint).

use super::support::{Foundation, Rail};
use super::timoshenko::timoshenko_roots;
use super::BeamTheory;
use crate::error::{validate, Error, Result};
use crate::system::Receptance;
use nalgebra::{Matrix4, Vector4};
use num_complex::Complex64;

/// An infinite rail on a continuous one- or two-layer support with a pin joint at `x = 0`: the
/// model of a fish-plated rail joint, whose fish plates carry the shear but hardly any bending
/// moment (the paper's §4, after Wu & Thompson's joint studies).
///
/// # Model
/// The rail (Euler–Bernoulli or Timoshenko, [`BeamTheory`]) is the smeared track of
/// [`TimoshenkoTrack`](super::TimoshenkoTrack) / [`EulerBernoulliTrack`](super::EulerBernoulliTrack)
/// cut at `x = 0` and joined by a hinge: the displacement and the shear force are continuous
/// there, the bending moment is zero on both sides, the slope may jump. A unit force at the
/// distance `a` from the joint gives the infinite rail's field plus the two free waves on
/// each side that the hinge scatters, found from the four joint conditions; the point
/// receptance at `a` is
///
/// ```text
/// α(a) = α_∞ + Σ_j A_j e^{−i k_j a}
/// ```
///
/// Exact limits (checked in the tests): for Euler–Bernoulli the receptance *at* the joint is
/// twice the continuous rail's at every frequency (each half is a semi-infinite beam with a
/// free end, four times as flexible as the infinite rail, carrying half the force); far from
/// the joint it is the continuous rail's.
///
/// Use [`PinJointedTrack::at`] for a [`Receptance`] at one distance: in the linear model, as
/// the rail of the hybrid method's equivalent roughness at a joint (the paper's correction for
/// the pin-jointed rail), or fitted by [`RationalTrack::fit`](super::RationalTrack::fit) for a
/// time-domain run at the joint.
///
/// Configuration form: as [`DiscreteTrack`](super::DiscreteTrack) ([`SupportedRailSpec`](super::SupportedRailSpec)).
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::{BeamTheory, EulerBernoulliTrack, PinJointedTrack};
/// let pin = PinJointedTrack::standard().with_beam(BeamTheory::EulerBernoulli);
/// let w = 2.0 * std::f64::consts::PI * 300.0;
/// let at_joint = pin.receptance_at(w, 0.0)?;
/// assert!((at_joint / EulerBernoulliTrack::standard().receptance(w) - 2.0).norm() < 1e-9);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinJointedTrack {
    rail: Rail,
    foundation: Foundation,
    beam: BeamTheory,
}

/// The two waves of the rail at one frequency: amplitudes of the unit-force Green's function,
/// wavenumbers, and per unit displacement the bending moment and (right-going) shear force.
struct Waves {
    a: [Complex64; 2],
    k: [Complex64; 2],
    moment: [Complex64; 2],
    shear: [Complex64; 2],
}

impl PinJointedTrack {
    /// A rail of the given beam theory on a foundation with a pin joint.
    ///
    /// # Errors
    /// As [`TimoshenkoTrack::new`](super::TimoshenkoTrack::new).
    pub fn new(rail: Rail, foundation: Foundation, beam: BeamTheory) -> Result<Self> {
        super::TimoshenkoTrack::new(rail, foundation)?;
        Ok(Self {
            rail,
            foundation,
            beam,
        })
    }

    /// UIC60, Timoshenko, on the standard ballasted support.
    pub fn standard() -> Self {
        Self {
            rail: Rail::uic60(),
            foundation: Foundation::standard_ballasted(),
            beam: BeamTheory::Timoshenko,
        }
    }

    /// The same track with another beam theory.
    pub fn with_beam(self, beam: BeamTheory) -> Self {
        Self { beam, ..self }
    }

    /// The beam theory.
    pub fn beam(&self) -> BeamTheory {
        self.beam
    }

    fn waves(&self, w: f64) -> Waves {
        let r = &self.rail;
        let damp = Complex64::new(1.0, r.loss_factor());
        let ei = r.youngs_modulus_pa() * r.second_moment_m4() * damp;
        let s = self.foundation.stiffness_per_m(w);
        let i = Complex64::i();
        match self.beam {
            BeamTheory::EulerBernoulli => {
                let k = super::euler_bernoulli::fourth_root((r.mass_per_m() * w * w - s) / ei);
                let k3 = k * k * k;
                let ks = [k, -i * k];
                Waves {
                    a: [-i / (4.0 * ei * k3), -1.0 / (4.0 * ei * k3)],
                    k: ks,
                    // w = W e^{−iκx}: M = EI w'' = −EI κ² W, Q = −EI w''' = −i EI κ³ W
                    moment: ks.map(|kj| -ei * kj * kj),
                    shear: ks.map(|kj| -i * ei * kj * kj * kj),
                }
            }
            BeamTheory::Timoshenko => {
                let (k1, k2, b1, b2, kga) = timoshenko_roots(r, s, w);
                let c = -i / (2.0 * kga * (b2 - b1));
                let ks = [k1, k2];
                let bs = [b1, b2];
                // ψ = −iκβ W: M = EI ψ' = −EI κ² β W, Q = κGA (w' − ψ) = −iκ κGA (1 − β) W
                Waves {
                    a: [c * b2 / k1, -c * b1 / k2],
                    k: ks,
                    moment: [0, 1].map(|j| -ei * ks[j] * ks[j] * bs[j]),
                    shear: [0, 1].map(|j| -i * ks[j] * kga * (1.0 - bs[j])),
                }
            }
        }
    }

    /// The point receptance at `distance_m` from the joint (either side), m/N, at
    /// `omega_rad_per_s`.
    ///
    /// # Errors
    /// A non-finite frequency or distance, a distance beyond 1e6 m; joint equations that
    /// cannot be solved (overflowing parameters).
    pub fn receptance_at(&self, omega_rad_per_s: f64, distance_m: f64) -> Result<Complex64> {
        validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        let a = validate::in_range("distance_m", distance_m, -1e6, 1e6)?.abs();
        let g = self.waves(omega_rad_per_s.abs());
        let i = Complex64::i();
        let e: [Complex64; 2] = [(-i * g.k[0] * a).exp(), (-i * g.k[1] * a).exp()];
        // the infinite rail's moment at the joint under the force at a
        let m_p = g.a[0] * g.moment[0] * e[0] + g.a[1] * g.moment[1] * e[1];
        let one = Complex64::new(1.0, 0.0);
        let zero = Complex64::new(0.0, 0.0);
        // unknowns [A₁, A₂, C₁, C₂]: scattered waves to the right (e^{−iκx}) and left (e^{iκx});
        // the shear of a left-going wave has the opposite sign, the moment the same
        let m = Matrix4::new(
            one,
            one,
            -one,
            -one, // displacement continuous
            g.shear[0],
            g.shear[1],
            g.shear[0],
            g.shear[1], // shear continuous
            g.moment[0],
            g.moment[1],
            zero,
            zero, // no moment, right side
            zero,
            zero,
            g.moment[0],
            g.moment[1], // no moment, left side
        );
        let rhs = Vector4::new(zero, zero, -m_p, -m_p);
        let x = m
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::input("track", "the joint equations are singular"))?;
        let alpha = g.a[0] + g.a[1] + x[0] * e[0] + x[1] * e[1];
        if !(alpha.re.is_finite() && alpha.im.is_finite()) {
            return Err(Error::input(
                "track",
                format!("its parameters give a receptance of {alpha} (overflow)"),
            ));
        }
        Ok(alpha)
    }

    /// The point receptance at one distance from the joint, as a [`Receptance`].
    ///
    /// # Errors
    /// A distance that is not finite or beyond 1e6 m.
    pub fn at(&self, distance_m: f64) -> Result<PinJointedPoint> {
        validate::in_range("distance_m", distance_m, -1e6, 1e6)?;
        Ok(PinJointedPoint {
            track: *self,
            distance_m,
        })
    }
}

impl TryFrom<super::SupportedRailSpec> for PinJointedTrack {
    type Error = Error;
    fn try_from(s: super::SupportedRailSpec) -> Result<Self> {
        PinJointedTrack::new(s.rail, s.foundation, s.beam)
    }
}
impl From<PinJointedTrack> for super::SupportedRailSpec {
    fn from(t: PinJointedTrack) -> Self {
        super::SupportedRailSpec {
            rail: t.rail,
            foundation: t.foundation,
            beam: t.beam,
        }
    }
}
serde_via!(PinJointedTrack, super::SupportedRailSpec);

/// A [`PinJointedTrack`]'s point receptance at one distance from the joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinJointedPoint {
    track: PinJointedTrack,
    distance_m: f64,
}

impl PinJointedPoint {
    /// The distance from the joint, m.
    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }
}

impl Receptance for PinJointedPoint {
    /// As [`PinJointedTrack::receptance_at`]; NaN for a non-finite frequency.
    fn receptance(&self, w: f64) -> Complex64 {
        self.track
            .receptance_at(w, self.distance_m)
            .unwrap_or(Complex64::new(f64::NAN, f64::NAN))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{EulerBernoulliTrack, TimoshenkoTrack};
    use std::f64::consts::PI;

    #[test]
    fn euler_bernoulli_joint_is_twice_as_flexible() {
        let pin = PinJointedTrack::standard().with_beam(BeamTheory::EulerBernoulli);
        let cont = EulerBernoulliTrack::standard();
        for f in [0.0, 30.0, 100.0, 500.0, 2000.0, 5000.0] {
            let w = 2.0 * PI * f;
            let r = pin.receptance_at(w, 0.0).unwrap() / cont.receptance(w);
            assert!((r - 2.0).norm() < 1e-9, "{f} Hz: {r}");
        }
    }

    /// Far from the joint both theories are the continuous rail again; at it the rail is
    /// more flexible; the Timoshenko joint tends to the Euler–Bernoulli factor 2 as the shear
    /// modulus grows; every receptance is passive.
    #[test]
    fn far_from_the_joint_and_low_frequency_limits() {
        for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            let pin = PinJointedTrack::standard().with_beam(beam);
            let cont: Box<dyn Receptance> = match beam {
                BeamTheory::Timoshenko => Box::new(TimoshenkoTrack::standard()),
                BeamTheory::EulerBernoulli => Box::new(EulerBernoulliTrack::standard()),
            };
            for f in [100.0, 1000.0, 3000.0] {
                let w = 2.0 * PI * f;
                let far = pin.receptance_at(w, 150.0).unwrap();
                assert!(
                    (far / cont.receptance(w) - 1.0).norm() < 1e-6,
                    "{beam:?} {f} Hz"
                );
                // at the joint the rail is more flexible (for Euler–Bernoulli exactly twice)
                let at = pin.receptance_at(w, 0.0).unwrap();
                assert!(
                    at.norm() > 1.2 * cont.receptance(w).norm(),
                    "{beam:?} {f} Hz: {at}"
                );
            }
            for i in 0..=40 {
                let w = 2.0 * PI * 10f64.powf(1.0 + i as f64 / 10.0);
                for a in [0.0, 0.3, 1.0] {
                    let v = pin.receptance_at(w, a).unwrap();
                    assert!(v.im <= 1e-12 * v.norm(), "{beam:?} {w} {a}: {v}");
                }
            }
        }
        // the Timoshenko joint tends to the Euler–Bernoulli factor 2 as shear stiffens; with a
        // real rail the shear flexibility, which the hinge does not double, brings it below 2
        let stiff = Rail::builder().shear_modulus_pa(8.1e16).build().unwrap();
        let found = Foundation::standard_ballasted();
        let w = 2.0 * PI * 20.0;
        let r = PinJointedTrack::new(stiff, found, BeamTheory::Timoshenko)
            .unwrap()
            .receptance_at(w, 0.0)
            .unwrap()
            / TimoshenkoTrack::new(stiff, found).unwrap().receptance(w);
        assert!((r - 2.0).norm() < 1e-3, "{r}");
        let pin = PinJointedTrack::standard();
        let r = pin.receptance_at(w, 0.0).unwrap() / TimoshenkoTrack::standard().receptance(w);
        assert!(r.norm() > 1.8 && r.norm() < 2.0, "{r}");
        assert!(pin.receptance_at(f64::NAN, 0.0).is_err());
        assert!(pin.at(f64::INFINITY).is_err());
    }
}
