//! The checks of a scenario as it is read (`TryFrom<ScenarioSpec>`), before anything is built.

use super::*;

pub(super) fn check_arrival(name: &str, arrival_s: Option<f64>) -> Result<()> {
    match arrival_s {
        Some(t) => validate::in_range(name, t, 0.0, 1e6).map(|_| ()),
        None => Ok(()),
    }
}

impl TryFrom<ScenarioSpec> for Scenario {
    type Error = Error;
    fn try_from(s: ScenarioSpec) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            s.speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        check_excitation(&s.excitation)?;
        check_track(&s)?;
        if s.wheels.is_some() && !matches!(s.track, TrackConfig::MovingLoadRail(_)) {
            return Err(Error::input(
                "wheels",
                "needs the moving_load_rail track (the wheels are coupled through its modes)",
            ));
        }
        check_outputs(&s)?;
        if let Some(l) = &s.lateral {
            lateral_parts(&s, l)?;
        }
        Ok(Self { s, base: None })
    }
}

/// The excitation's times, speeds, radii and positions.
fn check_excitation(excitation: &ExcitationConfig) -> Result<()> {
    match excitation {
        ExcitationConfig::PaperRoughness {
            fixed_at_speed_m_per_s: Some(v),
            ..
        } => {
            validate::in_limits(
                "excitation.paper_roughness.fixed_at_speed_m_per_s",
                *v,
                &crate::limits::SPEED_M_PER_S,
            )?;
        }
        ExcitationConfig::Flat { arrival_s, .. } => {
            check_arrival("excitation.flat.arrival_s", *arrival_s)?;
        }
        ExcitationConfig::MeasuredFlat {
            arrival_s,
            wheel_radius_m,
            ..
        } => {
            check_arrival("excitation.measured_flat.arrival_s", *arrival_s)?;
            validate::in_range(
                "excitation.measured_flat.wheel_radius_m",
                *wheel_radius_m,
                1e-3,
                10.0,
            )?;
        }
        ExcitationConfig::Joint {
            arrival_s,
            wheel_radius_m,
            ..
        } => {
            check_arrival("excitation.joint.arrival_s", *arrival_s)?;
            if let Some(r) = wheel_radius_m {
                validate::in_range("excitation.joint.wheel_radius_m", *r, 1e-3, 10.0)?;
            }
        }
        ExcitationConfig::MeasuredProfile {
            start_m: Some(x), ..
        } => {
            validate::in_range(
                "excitation.measured_profile.start_m",
                *x,
                -crate::limits::MAX_POSITION_M,
                crate::limits::MAX_POSITION_M,
            )?;
        }
        _ => {}
    }
    Ok(())
}

/// The track's positions and distances, and a moving-load rail's parts.
fn check_track(s: &ScenarioSpec) -> Result<()> {
    match &s.track {
        TrackConfig::Fit {
            target: FitTarget::Discrete { position_m, .. },
            ..
        } => {
            validate::in_range(
                "track.fit.target.discrete.position_m",
                *position_m,
                -1e6,
                1e6,
            )?;
        }
        TrackConfig::Fit {
            target: FitTarget::PinJointed { distance_m, .. },
            ..
        } => {
            validate::in_range(
                "track.fit.target.pin_jointed.distance_m",
                *distance_m,
                -1e6,
                1e6,
            )?;
        }
        TrackConfig::MovingLoadRail(b) => check_moving_load_rail(s, b)?,
        _ => {}
    }
    Ok(())
}

/// The outputs the scenario's excitation and track can give; the summary's bands resolved by
/// the recorded record (every band holds a line of its spectrum, the highest lies below the
/// Nyquist frequency).
fn check_outputs(s: &ScenarioSpec) -> Result<()> {
    crate::spectrum::check_bands_resolved_as(
        "settings.duration_s",
        usize::try_from(s.settings.recorded_samples()).unwrap_or(usize::MAX),
        s.settings.sample_rate_hz(),
        s.bands,
    )
    .map_err(|e| e.renamed("sample_rate_hz", "settings.sample_rate_hz"))?;
    // the record is transformed whole (its force's lines, band spectra): refused before the run
    let st = &s.settings;
    crate::limits::check_fft_record(
        "settings.duration_s",
        st.duration_s(),
        st.sample_rate_hz(),
        usize::try_from(st.recorded_samples()).unwrap_or(usize::MAX),
        "recorded samples, which the scenario's spectra transform whole",
    )?;
    let o = &s.outputs;
    // below one half an interval says little, and below 0.37 it may miss the estimate itself
    if !(o.confidence >= 0.5 && o.confidence < 1.0) {
        return Err(Error::param(
            "outputs.confidence",
            o.confidence,
            "must lie in [0.5, 1) (e.g. 0.9 for 90 %)",
        ));
    }
    // the widest interval asked for must have an upper end for the fewest degrees of freedom
    // a band may have (one line: ν = 1 at the Nyquist line, 2 otherwise)
    crate::spectrum::chi_squared_offsets_db(1.0, o.confidence)
        .map_err(|e| e.renamed("confidence", "outputs.confidence"))?;
    if let Some(e) = &s.ensemble {
        let name = "ensemble.seeds";
        if !(2..=MAX_ENSEMBLE_SEEDS).contains(&e.seeds) {
            return Err(Error::param(
                name,
                e.seeds as f64,
                format!("must lie between 2 and {MAX_ENSEMBLE_SEEDS}"),
            ));
        }
        if !s.excitation.is_spectrum() {
            return Err(Error::input(
                "ensemble",
                "needs a synthesised roughness excitation (paper_roughness, roughness, roughness_csv): only those have seeds",
            ));
        }
        if s.wheels.is_some() || s.lateral.is_some() {
            return Err(Error::input(
                "ensemble",
                "runs one wheel without lateral coupling (leave out wheels and lateral)",
            ));
        }
    }
    if o.advice && !s.excitation.is_spectrum() {
        return Err(Error::input(
            "outputs.advice",
            "needs a roughness spectrum excitation (paper_roughness, roughness, roughness_csv)",
        ));
    }
    if o.fit_report
        && matches!(
            s.track,
            TrackConfig::Model(_) | TrackConfig::MovingLoadRail(_)
        )
    {
        return Err(Error::input(
            "outputs.fit_report",
            "needs a fitted track (standard_fit or fit)",
        ));
    }
    if let Some(sound) = &o.sound {
        sound.filter.build(s.settings.preload_n())?;
    }
    Ok(())
}

/// The moving-load rail at the scenario's speed (its own speed 0 or the same).
pub(super) fn moving_load_rail(
    b: &MovingLoadRailBuilder,
    speed_m_per_s: f64,
) -> Result<MovingLoadRail> {
    let field = "track.moving_load_rail";
    let rail = b
        .speed_m_per_s(speed_m_per_s)
        .build()
        .map_err(|e| e.within(field))?;
    // the builder's own speed (private) by comparison: left out (0) or the scenario's
    if *b != b.speed_m_per_s(0.0) && *b != b.speed_m_per_s(speed_m_per_s) {
        let own = b.build().map_err(|e| e.within(field))?.speed_m_per_s();
        return Err(Error::param(
            "track.moving_load_rail.speed_m_per_s",
            own,
            format!(
                "differs from the scenario's speed_m_per_s ({speed_m_per_s:e} m/s), at which the rail runs: leave it out"
            ),
        ));
    }
    Ok(rail)
}

/// The last time of a run, s (the last sample, settling included; as the solvers count it).
pub(super) fn run_end_s(st: &RunSettings) -> f64 {
    (st.settling_samples() + st.recorded_samples()).saturating_sub(1) as f64 / st.sample_rate_hz()
}

/// Refuses the exponential integrator and the outputs that need the linear vertical model, each
/// with its reason (for the scenario kinds that have neither).
pub(super) fn refuse_exponential_and_linear_outputs(
    s: &ScenarioSpec,
    integrator_reason: &str,
    output_reason: &str,
) -> Result<()> {
    if matches!(s.integrator, AnyIntegrator::Exponential(_)) {
        return Err(Error::input("integrator", integrator_reason));
    }
    let o = &s.outputs;
    for (asked, name) in [
        (o.linear, "outputs.linear"),
        (o.equivalent_roughness, "outputs.equivalent_roughness"),
        (o.advice, "outputs.advice"),
        (o.sound.is_some(), "outputs.sound"),
    ] {
        if asked {
            return Err(Error::input(name, output_reason));
        }
    }
    Ok(())
}

/// The checks of a moving-load rail scenario that need the rail: its parameters (named), its
/// speed, the wheels' offsets on it, the run's duration against the rail's length, and what the
/// outputs and the integrator need.
pub(super) fn check_moving_load_rail(s: &ScenarioSpec, b: &MovingLoadRailBuilder) -> Result<()> {
    let rail = moving_load_rail(b, s.speed_m_per_s)?;
    refuse_exponential_and_linear_outputs(
        s,
        "the exponential integrator needs a time-invariant track, and the moving-load rail changes as the wheel rolls: use rk4 or dormand_prince",
        "needs a time-invariant track (the moving-load rail's receptance changes along the bay): fit a discrete track at a position instead",
    )?;
    let (until, who) = match &s.wheels {
        Some(w) => {
            w.check()?;
            let set = WheelSetSolver::new(
                &s.wheel,
                rail.clone(),
                &s.contact,
                s.integrator,
                w.offsets_m.clone(),
            )
            .map_err(|e| e.within("wheels"))?;
            (set.valid_until_s(), "the leading wheel")
        }
        None => (rail.valid_until_s(), "the contact"),
    };
    let end = run_end_s(&s.settings);
    if end > until {
        return Err(Error::param(
            "settings.duration_s",
            s.settings.duration_s(),
            format!(
                "with the settling time the run lasts {end:e} s, but at {:e} m/s {who} comes within a quarter of the rail's length ({:e} m) of its end after {until:e} s: use more bays (track.moving_load_rail.bays), a shorter run or a start further back (start_m)",
                s.speed_m_per_s,
                0.25 * rail.length_m()
            ),
        ));
    }
    Ok(())
}
