//! Sound radiation of rail, wheel and (optionally) sleepers, TWINS-like: from the contact force
//! of the detailed linear model to sound power per one-third-octave band and its A-weighted total.
//!
//! # Model
//! With `F` the contact force (mean square `⟨F²⟩`) at angular frequency `ω`:
//!
//! * **Rail**: the rail velocity at the contact `v_r = iω α_r F` decays along the rail as the
//!   track's propagating wave, `|v(x)|² = |v(0)|² e^{−2β|x|}` with `β = Δ/8.686` Np/m (`Δ` the
//!   decay rate of [`WaveguideTrack`], dB/m), so `∫|v|²dx = |v(0)|²·8.686/Δ` over both sides and
//!   `W_rail = ρ₀c₀ σ_r b_r ⟨v_r²(0)⟩ · 8.686/Δ`, with `b_r` the width the efficiency `σ_r` refers
//!   to.
//! * **Wheel**: the flexible modes of the [`ModalWheel`] respond as
//!   `η_n = ψ_n F/(ω_n² − ω² + 2iζ_nω_nω)` (mass-normalised), the mass-weighted mean square
//!   velocity of the wheel is `⟨v_w²⟩ = (1/M) Σ_n ω²⟨η_n²⟩` (`M` the mass of the vibrating wheel,
//!   not of the wheelset), and `W_wheel = ρ₀c₀ S_w Σ_n σ_n ω²⟨η_n²⟩/M`, each mode with the
//!   efficiency of its family (radial or axial).
//! * **Sleepers** (optional): a sleeper of mass `m_s` on the ballast under a pad moves as
//!   `v_s = T v_r`, `T = k_p/(k_p + k_b − m_s ω²)`; summed over sleepers `d` apart,
//!   `W_sleeper = ρ₀c₀ σ_s A_s |T|² ⟨v_r²(0)⟩ · 8.686/(Δ d)`.
//!
//! Levels are dB re 1 pW. The sound power of a record is its mean power over the record; for a
//! transient (a flat's impact, a joint) choose the record as the averaging window (one wheel
//! revolution; 1/8 s) or rescale with [`SoundPower::rescaled`].
//!
//! The efficiencies are the TWINS structure with simple proxies (documented in
//! [`RailRadiation::reference`] and [`WheelRadiation::reference`]); absolute levels depend on them
//! and on the wheel's modal data, trends and differences much less.

mod efficiency;

pub use efficiency::RadiationEfficiency;

use crate::contact::filter::{gauss_legendre_nodes, ContactFilter};
use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::linear::LinearCoupling;
use crate::roughness::RoughnessSpectrum;
use crate::spectrum::{band_sums, BandSet, BandSpectrum, Reference, ThirdOctaveBand};
use crate::system::Receptance;
use crate::track::{FoundationSpec, TimoshenkoTrack, WaveguideTrack};
use crate::wheel::ModalWheel;
use num_complex::Complex64;
use std::f64::consts::PI;

/// 20 log₁₀ e: dB per neper.
const DB_PER_NEPER: f64 = 8.685_889_638_065_037;

/// The air the sound radiates into.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Air {
    density_kg_per_m3: f64,
    speed_of_sound_m_per_s: f64,
}

impl Air {
    /// Air at about 20 °C: 1.21 kg/m³, 343 m/s (`ρ₀c₀` = 415 Pa s/m).
    pub fn standard() -> Self {
        Self {
            density_kg_per_m3: 1.21,
            speed_of_sound_m_per_s: 343.0,
        }
    }

    /// Air of `density_kg_per_m3` and `speed_of_sound_m_per_s`.
    ///
    /// # Errors
    /// A density outside `[10⁻³, 10]` kg/m³, a speed of sound outside `[100, 2000]` m/s.
    pub fn new(density_kg_per_m3: f64, speed_of_sound_m_per_s: f64) -> Result<Self> {
        validate::in_range("density_kg_per_m3", density_kg_per_m3, 1e-3, 10.0)?;
        validate::in_range(
            "speed_of_sound_m_per_s",
            speed_of_sound_m_per_s,
            100.0,
            2000.0,
        )?;
        Ok(Self {
            density_kg_per_m3,
            speed_of_sound_m_per_s,
        })
    }

    /// Density, kg/m³.
    pub fn density_kg_per_m3(&self) -> f64 {
        self.density_kg_per_m3
    }
    /// Speed of sound, m/s.
    pub fn speed_of_sound_m_per_s(&self) -> f64 {
        self.speed_of_sound_m_per_s
    }
    /// Characteristic impedance `ρ₀c₀`, Pa s/m.
    pub fn impedance_pa_s_per_m(&self) -> f64 {
        self.density_kg_per_m3 * self.speed_of_sound_m_per_s
    }
}

/// How the rail radiates: an efficiency and the width it refers to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailRadiation {
    efficiency: RadiationEfficiency,
    width_m: f64,
}

impl RailRadiation {
    /// The reference proxy: `σ_r = 1/(1 + (600 Hz/f)³)` with a width of 0.15 m (a UIC60 foot):
    /// compact-dipole behaviour `∝ f³` at low frequency, efficient above about 1 kHz.
    pub fn reference() -> Self {
        Self {
            efficiency: RadiationEfficiency::high_pass(600.0, 3.0)
                .unwrap_or_else(|_| RadiationEfficiency::unity()),
            width_m: 0.15,
        }
    }

    /// The exact line dipole of a rigid cylinder of `radius_m` moving vertically
    /// ([`RadiationEfficiency::cylinder`] of order 1), whose efficiency refers to the width `π a`
    /// (half the perimeter, since the mean square normal velocity over the surface is half the
    /// vertical one). With 80 mm its corner is near the proxy's 600 Hz.
    ///
    /// # Errors
    /// As [`RadiationEfficiency::cylinder`].
    pub fn cylinder(radius_m: f64) -> Result<Self> {
        Ok(Self {
            efficiency: RadiationEfficiency::cylinder(radius_m, 1)?,
            width_m: PI * radius_m,
        })
    }

    /// Any efficiency with the width it refers to.
    ///
    /// # Errors
    /// A width outside `[1 mm, 10 m]`.
    pub fn new(efficiency: RadiationEfficiency, width_m: f64) -> Result<Self> {
        validate::in_range("width_m", width_m, 1e-3, 10.0)?;
        Ok(Self {
            efficiency,
            width_m,
        })
    }

    /// The efficiency.
    pub fn efficiency(&self) -> &RadiationEfficiency {
        &self.efficiency
    }
    /// The width it refers to, m.
    pub fn width_m(&self) -> f64 {
        self.width_m
    }
}

/// The family of a wheel mode, which decides its radiation efficiency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ModeFamily {
    /// Mainly radial motion of the rim (the modes excited most by vertical contact forces
    /// above about 1.5 kHz).
    Radial,
    /// Mainly axial motion of the web and rim (one-nodal-circle and zero-nodal-circle modes).
    Axial,
}

/// How the wheel radiates.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelRadiation {
    area_m2: f64,
    vibrating_mass_kg: f64,
    radial: RadiationEfficiency,
    axial: RadiationEfficiency,
    families: Vec<ModeFamily>,
}

impl WheelRadiation {
    /// A 920 mm wheel: both sides of the disc `S_w = 2π(R² − R_hub²)` with `R = 0.46 m`,
    /// `R_hub = 0.1 m` (1.27 m²), a vibrating mass of 350 kg, and the proxies
    /// `σ = 1/(1 + (f_c/f)⁴)` with `f_c = 1 kHz` for radial and 500 Hz for axial modes (efficient
    /// above about 1–2 kHz, as TWINS-type calculations give); every mode radial.
    pub fn reference() -> Self {
        let hp = |fc: f64| {
            RadiationEfficiency::high_pass(fc, 4.0).unwrap_or_else(|_| RadiationEfficiency::unity())
        };
        Self {
            area_m2: 2.0 * PI * (0.46f64.powi(2) - 0.1f64.powi(2)),
            vibrating_mass_kg: 350.0,
            radial: hp(1000.0),
            axial: hp(500.0),
            families: Vec::new(),
        }
    }

    /// A wheel radiating from `area_m2` with a vibrating mass `vibrating_mass_kg`.
    ///
    /// # Errors
    /// An area outside `[10⁻⁴, 100]` m², a mass outside [`MASS_KG`](crate::limits::MASS_KG).
    pub fn new(area_m2: f64, vibrating_mass_kg: f64) -> Result<Self> {
        validate::in_range("area_m2", area_m2, 1e-4, 100.0)?;
        validate::in_limits(
            "vibrating_mass_kg",
            vibrating_mass_kg,
            &crate::limits::MASS_KG,
        )?;
        Ok(Self {
            area_m2,
            vibrating_mass_kg,
            ..Self::reference()
        })
    }

    /// The efficiencies of radial and axial modes.
    #[must_use]
    pub fn with_efficiencies(
        mut self,
        radial: RadiationEfficiency,
        axial: RadiationEfficiency,
    ) -> Self {
        self.radial = radial;
        self.axial = axial;
        self
    }

    /// The family of each flexible mode, in the wheel's order (modes not listed are radial).
    ///
    /// # Errors
    /// More than [`MAX_MODES`](crate::limits::MAX_MODES) entries.
    pub fn with_families(mut self, families: Vec<ModeFamily>) -> Result<Self> {
        crate::limits::check(
            "families",
            families.len(),
            crate::limits::MAX_MODES,
            "modes",
        )?;
        self.families = families;
        Ok(self)
    }

    /// The radiating area, m².
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }
    /// The vibrating mass, kg.
    pub fn vibrating_mass_kg(&self) -> f64 {
        self.vibrating_mass_kg
    }
    /// The family of mode `i`.
    pub fn family(&self, i: usize) -> ModeFamily {
        self.families.get(i).copied().unwrap_or(ModeFamily::Radial)
    }
}

/// How the sleepers radiate (optional; needs a two-layer foundation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperRadiation {
    area_m2: f64,
    efficiency: RadiationEfficiency,
}

impl SleeperRadiation {
    /// Half a concrete monobloc sleeper per rail (1.25 m × 0.25 m, 0.31 m²), efficient above
    /// about 250 Hz: `σ = 1/(1 + (250 Hz/f)²)`.
    pub fn reference() -> Self {
        Self {
            area_m2: 1.25 * 0.25,
            efficiency: RadiationEfficiency::high_pass(250.0, 2.0)
                .unwrap_or_else(|_| RadiationEfficiency::unity()),
        }
    }

    /// A sleeper radiating from `area_m2` (per rail) with `efficiency`.
    ///
    /// # Errors
    /// An area outside `[10⁻⁴, 100]` m².
    pub fn new(area_m2: f64, efficiency: RadiationEfficiency) -> Result<Self> {
        validate::in_range("area_m2", area_m2, 1e-4, 100.0)?;
        Ok(Self {
            area_m2,
            efficiency,
        })
    }
}

/// Sound power per one-third-octave band of rail, wheel and sleepers (mean over the record or
/// window it was computed for), dB re 1 pW.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SoundPower {
    rail: BandSpectrum,
    wheel: BandSpectrum,
    sleeper: BandSpectrum,
    total: BandSpectrum,
}

impl SoundPower {
    /// The powers computed from the caller's `input` (named when one is out of range).
    fn new(
        bands: BandSet,
        [rail_w, wheel_w, sleeper_w]: [Vec<f64>; 3],
        input: &str,
    ) -> Result<Self> {
        let total: Vec<f64> = (0..bands.len())
            .map(|i| rail_w[i] + wheel_w[i] + sleeper_w[i])
            .collect();
        let spectrum = |name: &str, w: Vec<f64>| {
            BandSpectrum::response_of(bands, w, Reference::SoundPower, input).map_err(|e| match e {
                Error::InvalidInput { name: n, reason } => Error::InvalidInput {
                    name: n,
                    reason: format!("{reason} (the {name} sound power)"),
                },
                other => other,
            })
        };
        Ok(Self {
            rail: spectrum("rail", rail_w)?,
            wheel: spectrum("wheel", wheel_w)?,
            sleeper: spectrum("sleeper", sleeper_w)?,
            total: spectrum("total", total)?,
        })
    }

    /// The bands.
    pub fn bands(&self) -> BandSet {
        self.total.bands()
    }
    /// The rail's sound power (mean squares in W), dB re 1 pW.
    pub fn rail(&self) -> &BandSpectrum {
        &self.rail
    }
    /// The wheel's sound power (zero without a wheel model).
    pub fn wheel(&self) -> &BandSpectrum {
        &self.wheel
    }
    /// The sleepers' sound power (zero unless requested).
    pub fn sleeper(&self) -> &BandSpectrum {
        &self.sleeper
    }
    /// The sum of the components.
    pub fn total(&self) -> &BandSpectrum {
        &self.total
    }
    /// The A-weighted total level `L_WA`, dB(A) re 1 pW (−∞ for silence).
    pub fn lwa_db(&self) -> f64 {
        self.total.a_weighted_db()
    }

    /// The A-weighted sound energy of this power taken over `duration_s` (s):
    /// `L_EA = L_WA + 10 log₁₀(duration_s / 1 s)`, dB(A) re 1 pJ (1 pW for 1 s). For the power of
    /// a transient averaged over a record of `duration_s` that holds the whole event (an
    /// impact's response decayed within it), the level of the event's energy: it does not
    /// change when the record is lengthened around the same event, while [`SoundPower::lwa_db`]
    /// falls by `10 log₁₀` of the lengthening. Per band, the energy levels (dB re 1 pJ) are
    /// those of `self.rescaled(duration_s, 1.0)?.total()`: the power spread over one second.
    ///
    /// # Errors
    /// A duration outside 1 µs – 10⁶ s; a power that is zero in every band (silence has no
    /// level).
    pub fn energy_level_a_db(&self, duration_s: f64) -> Result<f64> {
        validate::in_range("duration_s", duration_s, 1e-6, 1e6)?;
        let lwa = self.lwa_db();
        if !lwa.is_finite() {
            return Err(Error::input(
                "sound",
                "the sound power is zero in every band: silence has no energy level",
            ));
        }
        Ok(lwa + 10.0 * duration_s.log10())
    }

    /// The same energy averaged over `window_s` instead of `record_s` (e.g. a joint's record
    /// expressed as the power within 1/8 s): every band scaled by `record_s / window_s`.
    ///
    /// # Errors
    /// Times outside 1 µs – 10⁶ s.
    pub fn rescaled(&self, record_s: f64, window_s: f64) -> Result<Self> {
        validate::in_range("record_s", record_s, 1e-6, 1e6)?;
        validate::in_range("window_s", window_s, 1e-6, 1e6)?;
        let f = record_s / window_s;
        let s = |b: &BandSpectrum| b.mean_squares().iter().map(|x| x * f).collect();
        Self::new(
            self.bands(),
            [s(&self.rail), s(&self.wheel), s(&self.sleeper)],
            "record_s",
        )
    }

    /// The A-weighted level of one event per `spacing_m` of track, time-averaged:
    /// `L_avg = L_WA + 10 log₁₀(window_s · V / spacing_m)` for this power taken over `window_s`
    /// (one joint every `spacing_m`, passed at `speed_m_per_s`).
    ///
    /// # Errors
    /// A window outside 1 µs – 10⁶ s, a speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S),
    /// a spacing outside (0, [`MAX_SPACING_M`](crate::limits::MAX_SPACING_M)], a window longer
    /// than the time between events, a power that is zero in every band.
    pub fn spacing_average_lwa_db(
        &self,
        window_s: f64,
        speed_m_per_s: f64,
        spacing_m: f64,
    ) -> Result<f64> {
        validate::in_range("window_s", window_s, 1e-6, 1e6)?;
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        validate::positive("spacing_m", spacing_m)?;
        validate::in_range("spacing_m", spacing_m, 0.0, crate::limits::MAX_SPACING_M)?;
        let ratio = window_s * speed_m_per_s / spacing_m;
        if ratio > 1.0 {
            return Err(Error::param(
                "window_s",
                window_s,
                format!(
                    "is longer than the {:e} s between events",
                    spacing_m / speed_m_per_s
                ),
            ));
        }
        let lwa = self.lwa_db();
        if !lwa.is_finite() {
            return Err(Error::input(
                "sound power",
                "is zero in every band, so it has no finite level",
            ));
        }
        Ok(lwa + 10.0 * ratio.log10())
    }
}

/// What radiates: air, rail, and optionally wheel and sleepers.
#[derive(Debug, Clone, PartialEq)]
pub struct Radiation {
    air: Air,
    rail: RailRadiation,
    wheel: Option<WheelRadiation>,
    sleeper: Option<SleeperRadiation>,
}

impl Radiation {
    /// Standard air, the reference rail and wheel, no sleepers.
    pub fn reference() -> Self {
        Self {
            air: Air::standard(),
            rail: RailRadiation::reference(),
            wheel: Some(WheelRadiation::reference()),
            sleeper: None,
        }
    }
    /// With `air`.
    #[must_use]
    pub fn with_air(mut self, air: Air) -> Self {
        self.air = air;
        self
    }
    /// With `rail`.
    #[must_use]
    pub fn with_rail(mut self, rail: RailRadiation) -> Self {
        self.rail = rail;
        self
    }
    /// With `wheel` (`None`: the wheel does not radiate).
    #[must_use]
    pub fn with_wheel(mut self, wheel: Option<WheelRadiation>) -> Self {
        self.wheel = wheel;
        self
    }
    /// With `sleeper` (`None`: the sleepers do not radiate).
    #[must_use]
    pub fn with_sleeper(mut self, sleeper: Option<SleeperRadiation>) -> Self {
        self.sleeper = sleeper;
        self
    }
    /// The air.
    pub fn air(&self) -> &Air {
        &self.air
    }
}

/// The detailed linear model (a modal wheel, a waveguide track, the contact stiffness at the
/// load) with its radiation: sound power from a roughness (rolling noise), or from the contact
/// force of a simple non-linear model (the hybrid method, paper §3.2).
///
/// ```
/// use wheelrail::radiation::{NoiseModel, Radiation};
/// use wheelrail::roughness::PaperRoughness;
/// use wheelrail::spectrum::BandSet;
/// use wheelrail::{presets, track::TimoshenkoTrack};
/// let wheel = presets::modal_wheel();
/// let track = TimoshenkoTrack::standard();
/// let model = NoiseModel::new(&wheel, &track, &presets::hertz(), 100e3, Radiation::reference())?;
/// let v = 80.0 / 3.6;
/// let rough = PaperRoughness::Moderate.spectrum(v)?;
/// let p = model.rolling_noise(&rough, v, BandSet::rolling_noise())?;
/// assert!(p.lwa_db() > 80.0 && p.lwa_db() < 130.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub struct NoiseModel<'a> {
    wheel: &'a ModalWheel,
    track: &'a dyn WaveguideTrack,
    contact_receptance_m_per_n: f64,
    radiation: Radiation,
    sleeper_transfer: Option<SleeperTransfer>,
    sleeper_spacing_m: f64,
    filter: Option<&'a dyn ContactFilter>,
}

/// The sleeper's displacement per rail displacement, `k_p / (k_p + k_b − m_s ω²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SleeperTransfer {
    pad: crate::track::SupportLayer,
    sleeper_mass_kg: f64,
    ballast: crate::track::SupportLayer,
}

impl SleeperTransfer {
    fn ratio(&self, w: f64) -> Complex64 {
        let (kp, kb) = (
            self.pad.complex_stiffness(w),
            self.ballast.complex_stiffness(w),
        );
        kp / (kp + kb - self.sleeper_mass_kg * w * w)
    }
}

impl<'a> NoiseModel<'a> {
    /// The detailed model of `wheel` on `track` with `contact` linearised at `preload_n`.
    ///
    /// # Errors
    /// A contact law that cannot be linearised there.
    pub fn new<C: ContactLaw + ?Sized>(
        wheel: &'a ModalWheel,
        track: &'a dyn WaveguideTrack,
        contact: &C,
        preload_n: f64,
        radiation: Radiation,
    ) -> Result<Self> {
        let k = contact.linearised(preload_n)?.stiffness_n_per_m();
        Ok(Self {
            wheel,
            track,
            contact_receptance_m_per_n: 1.0 / k,
            radiation,
            sleeper_transfer: None,
            sleeper_spacing_m: 0.6,
            filter: None,
        })
    }

    /// Sleeper radiation from the two-layer foundation of `track` (its pad, sleeper mass, ballast
    /// and spacing) with `sleeper`.
    ///
    /// # Errors
    /// A track on a one-layer foundation (no sleeper mass).
    pub fn with_sleepers(
        mut self,
        track: &'a TimoshenkoTrack,
        sleeper: SleeperRadiation,
    ) -> Result<Self> {
        let FoundationSpec::TwoLayer {
            pad,
            sleeper_mass_kg,
            ballast,
            spacing_m,
        } = *track.foundation().spec()
        else {
            return Err(Error::input(
                "track",
                "sleeper radiation needs a two-layer foundation (pad, sleeper, ballast)",
            ));
        };
        self.sleeper_transfer = Some(SleeperTransfer {
            pad,
            sleeper_mass_kg,
            ballast,
        });
        self.sleeper_spacing_m = spacing_m;
        self.radiation.sleeper = Some(sleeper);
        Ok(self)
    }

    /// With a contact filter applied to the roughness (rolling noise) or to the equivalent
    /// roughness (hybrid), at the wavelength `λ = V/f`.
    #[must_use]
    pub fn with_filter<'b>(&'b self, filter: &'b dyn ContactFilter) -> NoiseModel<'b>
    where
        'a: 'b,
    {
        NoiseModel {
            wheel: self.wheel,
            track: self.track,
            contact_receptance_m_per_n: self.contact_receptance_m_per_n,
            radiation: self.radiation.clone(),
            sleeper_transfer: self.sleeper_transfer,
            sleeper_spacing_m: self.sleeper_spacing_m,
            filter: Some(filter),
        }
    }

    /// The track whose rail radiates (an Euler–Bernoulli rail radiates too much above about
    /// 1 kHz: [`diagnostics::euler_bernoulli_radiation`](crate::diagnostics::euler_bernoulli_radiation)).
    pub fn track(&self) -> &'a dyn WaveguideTrack {
        self.track
    }
    /// The contact filter applied, if any ([`NoiseModel::with_filter`]).
    pub fn contact_filter(&self) -> Option<&'a dyn ContactFilter> {
        self.filter
    }

    /// The coupled receptance sum `S = α_w + α_r + α_c` of the detailed model, m/N.
    fn s(&self, w: f64) -> Complex64 {
        self.wheel.receptance(w) + self.track.receptance(w) + self.contact_receptance_m_per_n
    }

    /// Sound power of rail, wheel and sleepers per unit mean-square contact force at `f_hz`,
    /// W/N².
    fn power_per_force(&self, f_hz: f64) -> [f64; 3] {
        let w = 2.0 * PI * f_hz;
        let r = &self.radiation;
        let rho_c = r.air.impedance_pa_s_per_m();
        let v_r2 = w * w * self.track.receptance(w).norm_sqr();
        let decay = self.track.decay_rate_db_per_m(w);
        // a wave that does not decay radiates without bound: NaN here, refused by the callers
        let length = if decay > 0.0 && decay.is_finite() {
            DB_PER_NEPER / decay
        } else {
            f64::NAN
        };
        let rail = rho_c * r.rail.efficiency.value(f_hz, &r.air) * r.rail.width_m * v_r2 * length;
        let wheel = r.wheel.as_ref().map_or(0.0, |wr| {
            let sum: f64 = self
                .wheel
                .modes()
                .iter()
                .enumerate()
                .map(|(i, m)| {
                    let wn = 2.0 * PI * m.frequency_hz();
                    let d = Complex64::new(wn * wn - w * w, 2.0 * m.damping_ratio() * wn * w);
                    let psi2 = 1.0 / m.modal_mass_kg();
                    let sigma = match wr.family(i) {
                        ModeFamily::Radial => wr.radial.value(f_hz, &r.air),
                        ModeFamily::Axial => wr.axial.value(f_hz, &r.air),
                    };
                    sigma * w * w * psi2 / d.norm_sqr()
                })
                .sum();
            rho_c * wr.area_m2 * sum / wr.vibrating_mass_kg
        });
        let sleeper = match (&r.sleeper, &self.sleeper_transfer) {
            (Some(s), Some(t)) => {
                rho_c
                    * s.efficiency.value(f_hz, &r.air)
                    * s.area_m2
                    * t.ratio(w).norm_sqr()
                    * v_r2
                    * length
                    / self.sleeper_spacing_m
            }
            _ => 0.0,
        };
        [rail, wheel, sleeper]
    }

    /// The filter's attenuation as a power factor at `f_hz` and `speed` (1 without a filter).
    ///
    /// # Errors
    /// A filter that is not finite at the line's wavelength: the filter's fault, named as
    /// [`ContactFilter::apply`] names it in `rolling_noise`.
    fn filter_factor(&self, f_hz: f64, speed: f64) -> Result<f64> {
        let Some(c) = self.filter else {
            return Ok(1.0);
        };
        let wavelength = speed / f_hz;
        let a = c.band_attenuation_db(wavelength);
        if !a.is_finite() {
            return Err(Error::param(
                "wavelength_m",
                wavelength,
                "the contact filter is not finite there",
            ));
        }
        Ok(10f64.powf(a / 10.0))
    }

    /// Rolling noise: the sound power excited by `roughness` at `speed_m_per_s` (the linear
    /// model: `F = r/S` band by band, each band averaged over 256 frequencies).
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S); as
    /// [`RoughnessSpectrum::to_frequency_bands`] and [`ContactFilter::apply`].
    pub fn rolling_noise(
        &self,
        roughness: &RoughnessSpectrum,
        speed_m_per_s: f64,
        bands: BandSet,
    ) -> Result<SoundPower> {
        let rough = match self.filter {
            Some(f) => f.apply(roughness)?,
            None => roughness.clone(),
        };
        let r_ms = rough.to_frequency_bands(speed_m_per_s, bands)?;
        let mut out = [Vec::new(), Vec::new(), Vec::new()];
        for (band, ms) in bands.bands().zip(r_ms.mean_squares()) {
            let p = self.band_average(band, |f| {
                let s2 = self.s(2.0 * PI * f).norm_sqr();
                self.power_per_force(f).map(|x| x / s2)
            });
            if !p.iter().all(|x| x.is_finite()) {
                return Err(self.radiation_error(band.center_hz()));
            }
            for c in 0..3 {
                out[c].push(p[c] * ms);
            }
        }
        SoundPower::new(bands, out, "roughness")
    }

    /// The hybrid method from narrow-band lines of the simple model's contact force
    /// (`frequencies_hz`, mean squares `force_mean_squares_n2` of `F − W`): each line's
    /// equivalent roughness `R = F S_simple` (through `simple`, the linear model of the same
    /// simple elements) drives the detailed model, `F_d = R/S_d`, optionally through the
    /// contact filter at `λ = V/f`; line powers are summed into `bands`.
    ///
    /// Lines outside `bands` are ignored.
    ///
    /// # Errors
    /// Mismatched, non-finite or negative lines; a track whose decay rate is not positive in
    /// the bands (an undamped rail radiates without bound); more work than
    /// [`MAX_RADIATION_WORK`](crate::limits::MAX_RADIATION_WORK) (lines × (wheel modes +
    /// [`RADIATION_LINE_COST`](crate::limits::RADIATION_LINE_COST))); a speed outside
    /// [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
    pub fn from_force_lines(
        &self,
        frequencies_hz: &[f64],
        force_mean_squares_n2: &[f64],
        simple: &LinearCoupling,
        speed_m_per_s: f64,
        bands: BandSet,
    ) -> Result<SoundPower> {
        validate::finite_slice("frequencies_hz", frequencies_hz)?;
        validate::finite_slice("force_mean_squares_n2", force_mean_squares_n2)?;
        validate::same_len(
            "force_mean_squares_n2",
            force_mean_squares_n2.len(),
            frequencies_hz.len(),
        )?;
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let work = frequencies_hz
            .len()
            .saturating_mul(self.wheel.modes().len() + crate::limits::RADIATION_LINE_COST);
        crate::limits::check(
            "frequencies_hz",
            work,
            crate::limits::MAX_RADIATION_WORK,
            "force lines × (wheel modes + RADIATION_LINE_COST)",
        )?;
        let mut lines = [
            Vec::with_capacity(frequencies_hz.len()),
            Vec::with_capacity(frequencies_hz.len()),
            Vec::with_capacity(frequencies_hz.len()),
        ];
        if let Some(i) = force_mean_squares_n2.iter().position(|m| *m < 0.0) {
            return Err(Error::param(
                &format!("force_mean_squares_n2[{i}]"),
                force_mean_squares_n2[i],
                "a mean square cannot be negative",
            ));
        }
        let (f_lo, f_hi) = (
            *crate::limits::FREQUENCY_HZ.start(),
            *crate::limits::FREQUENCY_HZ.end(),
        );
        for (&f, &ms) in frequencies_hz.iter().zip(force_mean_squares_n2) {
            // lines outside the bands (or the crate's frequency range) do not radiate into them
            let in_bands = f >= bands.lower_hz() && f < bands.upper_hz() && f >= f_lo && f <= f_hi;
            let p = if in_bands && ms > 0.0 {
                self.line_power(f, ms, simple, speed_m_per_s)?
            } else {
                [0.0; 3]
            };
            for c in 0..3 {
                lines[c].push(p[c]);
            }
        }
        let [rail, wheel, sleeper] = lines;
        let sums = [
            band_sums(frequencies_hz, &rail, bands)?,
            band_sums(frequencies_hz, &wheel, bands)?,
            band_sums(frequencies_hz, &sleeper, bands)?,
        ];
        SoundPower::new(bands, sums, "force_mean_squares_n2")
    }

    /// The rail, wheel and sleeper power of one force line (`f` Hz, mean square `ms` N²) of the
    /// simple model through the detailed one ([`NoiseModel::from_force_lines`]).
    fn line_power(
        &self,
        f: f64,
        ms: f64,
        simple: &LinearCoupling,
        speed_m_per_s: f64,
    ) -> Result<[f64; 3]> {
        let w = 2.0 * PI * f;
        let ratio = simple.total_receptance(w).norm_sqr() / self.s(w).norm_sqr();
        let fd = ms * ratio * self.filter_factor(f, speed_m_per_s)?;
        let p = self.power_per_force(f).map(|x| x * fd);
        if p.iter().all(|x| x.is_finite()) {
            return Ok(p);
        }
        Err(if self.power_per_force(f).iter().all(|x| x.is_finite()) {
            Error::param(
                "force_mean_squares_n2",
                ms,
                format!("at {f:e} Hz gives a sound power that overflows"),
            )
        } else {
            self.radiation_error(f)
        })
    }

    /// The hybrid method from a contact-force record `force_n` of the simple non-linear model,
    /// sampled at `sample_rate_hz`, under the static load `preload_n`: the narrow-band lines of
    /// `F − W` (their mean square over the record) through [`NoiseModel::from_force_lines`].
    ///
    /// # Errors
    /// As [`narrowband_mean_squares`](crate::spectrum::narrowband_mean_squares) and
    /// [`NoiseModel::from_force_lines`].
    pub fn from_force_record(
        &self,
        force_n: &[f64],
        sample_rate_hz: f64,
        preload_n: f64,
        simple: &LinearCoupling,
        speed_m_per_s: f64,
        bands: BandSet,
    ) -> Result<SoundPower> {
        validate::finite("preload_n", preload_n)?;
        validate::in_limits(
            "sample_rate_hz",
            sample_rate_hz,
            &crate::limits::FREQUENCY_HZ,
        )?;
        let fluct: Vec<f64> = force_n.iter().map(|f| f - preload_n).collect();
        let (f, ms) = crate::spectrum::narrowband_mean_squares(&fluct, sample_rate_hz)?;
        self.from_force_lines(&f, &ms, simple, speed_m_per_s, bands)
            .map_err(|e| e.renamed("force_mean_squares_n2", "force_n"))
    }

    /// Why the power per unit force is not finite at `f_hz`: the track's decay rate (a wave
    /// that does not decay), or a receptance that overflows.
    fn radiation_error(&self, f_hz: f64) -> Error {
        let decay = self.track.decay_rate_db_per_m(2.0 * PI * f_hz);
        if !(decay > 0.0 && decay.is_finite()) {
            Error::input(
                "track",
                format!(
                    "its decay rate at {f_hz:e} Hz is {decay:e} dB/m: a rail wave that does not \
                     decay radiates without bound (give the rail or its support some damping)"
                ),
            )
        } else {
            Error::input(
                "track",
                format!("its rail radiation at {f_hz:e} Hz is not finite (decay {decay:e} dB/m)"),
            )
        }
    }

    /// `(1/Δf) ∫_band g(f) df` of a vector-valued integrand, 32 panels of 8-point
    /// Gauss–Legendre (256 frequencies).
    fn band_average(&self, band: ThirdOctaveBand, g: impl Fn(f64) -> [f64; 3]) -> [f64; 3] {
        let (lo, hi) = (band.lower_hz(), band.upper_hz());
        let mut out = [0.0; 3];
        for (f, weight) in gauss_legendre_nodes(lo, hi, 32) {
            let v = g(f);
            for c in 0..3 {
                out[c] += weight * v[c];
            }
        }
        out.map(|x| x / (hi - lo))
    }
}

impl std::fmt::Debug for NoiseModel<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NoiseModel")
            .field("wheel", &self.wheel)
            .field(
                "contact_receptance_m_per_n",
                &self.contact_receptance_m_per_n,
            )
            .field("radiation", &self.radiation)
            .field("sleepers", &self.sleeper_transfer.is_some())
            .field("filter", &self.filter.is_some())
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests;
