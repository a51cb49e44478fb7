//! The mattress benchmark's case, shared by `benches/sound.rs` and `examples/performance.rs`: a
//! 2 mm new flat at 30 km/h, 100 kN, one wheel revolution at 40.96 kHz (the examples'
//! settings), run by the mass–spring wheel on the preset track with the point Hertz law and
//! with the matched mattress contact.
#![allow(dead_code)]

use wheelrail::contact::{Hertz, Mattress, MattressContact};
use wheelrail::defect::{Passage, WheelFlat};
use wheelrail::excitation::{ProfileAtSpeed, SampledProfile};
use wheelrail::integrate::Rk4;
use wheelrail::presets;
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::track::RationalTrack;
use wheelrail::wheel::MassSpringWheel;

/// The static load, N.
pub const LOAD_N: f64 = 100e3;

/// The case: the flat's profile at speed (the point law's excitation), the run's settings, and
/// the point and the mattress solvers.
pub struct FlatCase {
    pub excitation: ProfileAtSpeed,
    pub settings: RunSettings,
    pub point: InteractionSolver<MassSpringWheel, RationalTrack, Hertz, Rk4>,
    pub mattress: InteractionSolver<MassSpringWheel, RationalTrack, MattressContact, Rk4>,
}

impl FlatCase {
    pub fn new() -> wheelrail::Result<Self> {
        let hertz = presets::hertz();
        let flat = WheelFlat::builder().build()?;
        let v = 30.0 / 3.6;
        let period = 2.0 * std::f64::consts::PI * flat.wheel_radius_m() / v;
        let pass = Passage::builder()
            .speed_m_per_s(v)
            .arrival_s(0.025 + 0.5 * flat.length_m() / v)
            .duration_s(0.03 + period)
            .spacing_m(2e-5)
            .build()?;
        let excitation = flat.excitation(&pass)?;
        let settings = RunSettings::builder()
            .preload_n(LOAD_N)
            .sample_rate_hz(40_960.0)
            .duration_s(period)
            .settle_s(0.02)
            .build()?;
        Ok(Self {
            point: InteractionSolver::new(
                presets::mass_spring_wheel(),
                presets::standard_track_fit(),
                hertz,
                Rk4::default(),
            ),
            mattress: mattress_solver(&excitation)?,
            excitation,
            settings,
        })
    }

    /// The same case with a 0.1 µm corrugation of 50 mm wavelength added to the flat's profile
    /// everywhere, so that the profile is nowhere constant under the patch (the mattress cannot
    /// take the smooth law anywhere): the point solver's excitation and the mattress solver.
    #[allow(clippy::type_complexity)]
    pub fn corrugated(
        &self,
    ) -> wheelrail::Result<(
        ProfileAtSpeed,
        InteractionSolver<MassSpringWheel, RationalTrack, MattressContact, Rk4>,
    )> {
        let p = self.excitation.profile();
        let samples: Vec<f64> = p
            .samples()
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let x = p.start_m() + i as f64 * p.spacing_m();
                r + 1e-7 * (2.0 * std::f64::consts::PI * x / 0.05).sin()
            })
            .collect();
        let excitation = ProfileAtSpeed::new(
            SampledProfile::new(p.start_m(), p.spacing_m(), samples)?,
            self.excitation.speed_m_per_s(),
            self.excitation.position_at_zero_m(),
        )?;
        let mattress = mattress_solver(&excitation)?;
        Ok((excitation, mattress))
    }
}

/// The mass–spring wheel on the preset track with the mattress matched to the preset Hertz law
/// at the load, rolling over `excitation`.
fn mattress_solver(
    excitation: &ProfileAtSpeed,
) -> wheelrail::Result<InteractionSolver<MassSpringWheel, RationalTrack, MattressContact, Rk4>> {
    let contact = MattressContact::new(
        Mattress::matched(&presets::hertz(), LOAD_N)?,
        excitation.clone(),
    )?;
    Ok(InteractionSolver::new(
        presets::mass_spring_wheel(),
        presets::standard_track_fit(),
        contact,
        Rk4::default(),
    ))
}
