//! The building blocks an engineer calls directly: roughness spectra and their synthesis,
//! measured-profile analysis, receptances on a frequency array, eq. 3, the equivalent
//! roughness, contact filters, rolling-noise sound power. Each is one call of the crate.

use crate::{array, bad_argument, finite_floats, model, supervised, to_python, IntoPy};
use num_complex::Complex64;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use wheelrail::config::{AnyContact, AnyWheel};
use wheelrail::contact::ContactLaw;
use wheelrail::linear::LinearCoupling;
use wheelrail::roughness::{
    Amplitudes, BrakeType, PaperRoughness, ProfileAnalysis, ProfileAnalysisSpec, RoughnessSpectrum,
    Synthesis, Verdict, ISO3095_LONGEST_M,
};
use wheelrail::scenario::{FilterConfig, FitTarget, SoundSpec, TrackConfig};
use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
use wheelrail::system::Receptance;

/// The most frequencies a receptance is evaluated at in one call.
const MAX_FREQUENCIES: usize = 10_000_000;

/// A roughness spectrum in one-third-octave wavelength bands, dB re 1 µm (a physical surface).
#[pyclass(module = "wheelrail._wheelrail", frozen)]
#[derive(Clone)]
pub struct Roughness {
    pub(crate) inner: RoughnessSpectrum,
}

fn paper_case(name: &str) -> PyResult<PaperRoughness> {
    Ok(match name {
        "moderate" => PaperRoughness::Moderate,
        "intermediate" => PaperRoughness::Intermediate,
        "corrugated" => PaperRoughness::Corrugated,
        "extreme" => PaperRoughness::Extreme,
        _ => {
            return Err(bad_argument(
                "case",
                format!("`{name}` is not one of moderate, intermediate, corrugated, extreme"),
            ))
        }
    })
}

#[pymethods]
impl Roughness {
    /// From band-centre wavelengths (m, one-third-octave bands, in any order) and levels
    /// (dB re 1 µm).
    #[new]
    fn new(
        py: Python<'_>,
        wavelengths_m: &Bound<'_, PyAny>,
        levels_db: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let w = crate::floats(py, "wavelengths_m", wavelengths_m)?;
        let l = crate::floats(py, "levels_db", levels_db)?;
        Ok(Self {
            inner: RoughnessSpectrum::new(w, l).py()?,
        })
    }

    /// One of the paper's roughness cases (`moderate`, `intermediate`, `corrugated`,
    /// `extreme`) as the spectrum it has at `speed_m_per_s` (scaled to the paper's r.m.s. over
    /// 250–5000 Hz at that speed).
    #[staticmethod]
    fn paper(case: &str, speed_m_per_s: f64) -> PyResult<Self> {
        Ok(Self {
            inner: paper_case(case)?.spectrum(speed_m_per_s).py()?,
        })
    }

    /// The ISO 3095 limit spectrum.
    #[staticmethod]
    fn iso3095_limit() -> Self {
        Self {
            inner: RoughnessSpectrum::iso3095_limit(),
        }
    }

    /// The CNOSSOS-EU wheel roughness for a brake type: `cast_iron_block`, `composite_block`
    /// or `disc`.
    #[staticmethod]
    fn cnossos_wheel(brake: &str) -> PyResult<Self> {
        let b = match brake {
            "cast_iron_block" => BrakeType::CastIronBlock,
            "composite_block" => BrakeType::CompositeBlock,
            "disc" => BrakeType::Disc,
            _ => {
                return Err(bad_argument(
                    "brake",
                    format!("`{brake}` is not one of cast_iron_block, composite_block, disc"),
                ))
            }
        };
        Ok(Self {
            inner: RoughnessSpectrum::cnossos_wheel(b),
        })
    }

    /// Reads a CSV file `wavelength_m,level_db` (the crate's format).
    #[staticmethod]
    fn from_csv(path: PathBuf) -> PyResult<Self> {
        let text = wheelrail::scenario::read_text_file("path", &path).py()?;
        Ok(Self {
            inner: wheelrail::csv::roughness_spectrum_from_csv(&text).py()?,
        })
    }

    /// The spectrum as CSV text (`wavelength_m,level_db_re_1um`).
    fn to_csv(&self) -> String {
        wheelrail::csv::roughness_spectrum_to_csv(&self.inner)
    }

    /// Band-centre wavelengths, m (longest first).
    #[getter]
    fn wavelengths_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.wavelengths_m().to_vec())
    }

    /// Band levels, dB re 1 µm.
    #[getter]
    fn levels_db<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.levels_db().to_vec())
    }

    /// The spectrum on one-third-octave frequency bands `low_hz … high_hz` at `speed_m_per_s`
    /// (`f = V/λ`): a dict of the fields of `wheelrail.Bands`, reference displacement.
    #[pyo3(signature = (speed_m_per_s, low_hz = 50.0, high_hz = 5000.0))]
    fn to_frequency_bands<'py>(
        &self,
        py: Python<'py>,
        speed_m_per_s: f64,
        low_hz: f64,
        high_hz: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = BandSet::new(low_hz, high_hz).py()?;
        bands_dict(py, &self.inner.to_frequency_bands(speed_m_per_s, b).py()?)
    }

    /// The r.m.s. roughness, m, over `low_hz … high_hz` at `speed_m_per_s`.
    fn rms_m(&self, speed_m_per_s: f64, low_hz: f64, high_hz: f64) -> PyResult<f64> {
        self.inner.rms_m(speed_m_per_s, low_hz, high_hz).py()
    }

    /// The spectrum through a contact filter (the `outputs.sound.filter` form, e.g.
    /// `{"cnossos": {"wheel_diameter_m": 0.92, "load_n": 50000}}`); a CNOSSOS filter without its
    /// own load takes `preload_n`.
    #[pyo3(signature = (filter, preload_n = 50e3))]
    fn filtered(
        &self,
        py: Python<'_>,
        filter: &Bound<'_, PyAny>,
        preload_n: f64,
    ) -> PyResult<Self> {
        let f: FilterConfig = model(py, "filter", filter)?;
        Ok(match f.build(preload_n).py()? {
            None => self.clone(),
            Some(f) => Self {
                inner: f.apply(&self.inner).py()?,
            },
        })
    }

    /// A time history of the roughness passing the contact at `speed_m_per_s` (m, positive for
    /// an indentation), `samples` long at `sample_rate_hz`, with random phases from `seed`
    /// (ChaCha8); `amplitudes` `deterministic` (the paper's) or `gaussian`.
    #[pyo3(signature = (speed_m_per_s, sample_rate_hz, samples, seed, amplitudes = "deterministic"))]
    fn synthesize<'py>(
        &self,
        py: Python<'py>,
        speed_m_per_s: f64,
        sample_rate_hz: f64,
        samples: usize,
        seed: u64,
        amplitudes: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let amplitudes = match amplitudes {
            "deterministic" => Amplitudes::Deterministic,
            "gaussian" => Amplitudes::Gaussian,
            _ => {
                return Err(bad_argument(
                    "amplitudes",
                    format!("`{amplitudes}` is not deterministic or gaussian"),
                ))
            }
        };
        let s = Synthesis::builder()
            .speed_m_per_s(speed_m_per_s)
            .sample_rate_hz(sample_rate_hz)
            .samples(samples)
            .seed(seed)
            .amplitudes(amplitudes)
            .build()
            .py()?;
        let inner = &self.inner;
        let h = supervised(py, None, |_| inner.synthesize(&s))?;
        Ok(array(py, h.samples().to_vec()))
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<crate::scenario::Reduced<'py, (Vec<f64>, Vec<f64>)>> {
        Ok((
            py.get_type::<Roughness>().into_any(),
            (
                self.inner.wavelengths_m().to_vec(),
                self.inner.levels_db().to_vec(),
            ),
        ))
    }

    fn __repr__(&self) -> String {
        let (a, b) = self.inner.wavelength_range_m();
        format!(
            "Roughness(bands={}, wavelengths {:.4}–{:.4} m)",
            self.inner.levels_db().len(),
            a,
            b
        )
    }
}

/// A band spectrum as a dict of the fields of `wheelrail.Bands`.
pub(crate) fn bands_dict<'py>(py: Python<'py>, b: &BandSpectrum) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let bands = b.bands();
    d.set_item(
        "centre_hz",
        array(py, bands.bands().map(|x| x.center_hz()).collect()),
    )?;
    d.set_item(
        "nominal_hz",
        array(py, bands.bands().map(|x| x.nominal_hz()).collect()),
    )?;
    let levels = b
        .levels_db()
        .into_iter()
        .map(|l| if l.is_finite() { l } else { f64::NAN })
        .collect();
    d.set_item("level_db", array(py, levels))?;
    d.set_item("mean_square", array(py, b.mean_squares().to_vec()))?;
    d.set_item("reference", reference_name(b.reference()))?;
    Ok(d)
}

fn reference_name(r: Reference) -> &'static str {
    match r {
        Reference::Force => "force",
        Reference::Displacement => "displacement",
        Reference::Velocity => "velocity",
        _ => "sound_power",
    }
}

/// A band spectrum from a `wheelrail.Bands` (or any object with `centre_hz`, `mean_square` and
/// `reference`): consecutive one-third-octave bands.
fn band_spectrum(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<BandSpectrum> {
    let get = |field: &str| {
        obj.getattr(field)
            .or_else(|_| obj.get_item(field))
            .map_err(|_| {
                bad_argument(
                    name,
                    format!("has no `{field}` (a wheelrail.Bands is expected)"),
                )
            })
    };
    let centres = finite_floats(py, &format!("{name}.centre_hz"), &get("centre_hz")?)?;
    let ms = finite_floats(py, &format!("{name}.mean_square"), &get("mean_square")?)?;
    let reference: String = get("reference")?.extract().map_err(|_| {
        bad_argument(
            &format!("{name}.reference"),
            "must be a text: force, displacement, velocity or sound_power",
        )
    })?;
    let reference = match reference.as_str() {
        "force" => Reference::Force,
        "displacement" => Reference::Displacement,
        "velocity" => Reference::Velocity,
        "sound_power" => Reference::SoundPower,
        _ => {
            return Err(bad_argument(
                &format!("{name}.reference"),
                format!("`{reference}` is not force, displacement, velocity or sound_power"),
            ))
        }
    };
    let (Some(first), Some(last)) = (centres.first(), centres.last()) else {
        return Err(bad_argument(
            &format!("{name}.centre_hz"),
            "must not be empty",
        ));
    };
    let bands = BandSet::new(*first, *last)
        .map_err(|e| match e {
            wheelrail::Error::EmptyBandRange { .. } => wheelrail::Error::InvalidInput {
                name: format!("{name}.centre_hz"),
                reason: "must increase from band to band".into(),
            },
            e => e.within(&format!("{name}.centre_hz")),
        })
        .py()?;
    let exact = bands.len() == centres.len()
        && bands
            .bands()
            .zip(&centres)
            .all(|(b, c)| (b.center_hz() - c).abs() <= 1e-9 * c);
    if !exact {
        return Err(bad_argument(
            &format!("{name}.centre_hz"),
            "are not the mid-band frequencies of consecutive one-third-octave bands",
        ));
    }
    BandSpectrum::from_mean_squares(bands, ms, reference)
        .map_err(|e| e.within(name))
        .py()
}

/// A receptance model: a track given as a scenario's `track` (built, fitted) or as a fit target
/// (the continuous model itself).
enum AnyReceptance {
    Wheel(AnyWheel),
    Built(wheelrail::config::AnyTrack),
    Target(FitTarget),
}

impl AnyReceptance {
    /// `f` of the model's receptance (a discrete or pin-jointed track at its position).
    fn with<T>(
        &self,
        f: impl FnOnce(&dyn Receptance) -> wheelrail::Result<T>,
    ) -> wheelrail::Result<T> {
        match self {
            AnyReceptance::Wheel(w) => f(w),
            AnyReceptance::Built(t) => f(t),
            AnyReceptance::Target(FitTarget::Timoshenko(t)) => f(t),
            AnyReceptance::Target(FitTarget::EulerBernoulli(t)) => f(t),
            AnyReceptance::Target(FitTarget::Discrete { track, position_m }) => {
                f(&track.at(*position_m)?)
            }
            AnyReceptance::Target(FitTarget::PinJointed { track, distance_m }) => {
                f(&track.at(*distance_m)?)
            }
            AnyReceptance::Target(_) => Err(wheelrail::Error::InvalidInput {
                name: "track".into(),
                reason: "is a fit target this version does not evaluate".into(),
            }),
        }
    }
}

/// The frequencies of `freqs_hz`, each finite and positive (else an error naming
/// `freqs_hz[i]` and its value).
fn frequencies(py: Python<'_>, freqs_hz: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let f = finite_floats(py, "freqs_hz", freqs_hz)?;
    if let Some((i, x)) = f.iter().enumerate().find(|(_, x)| **x <= 0.0) {
        return Err(crate::py_error(wheelrail::Error::InvalidParameter {
            name: format!("freqs_hz[{i}]"),
            value: *x,
            reason: "must be positive".into(),
        }));
    }
    Ok(f)
}

fn evaluate(
    py: Python<'_>,
    model: AnyReceptance,
    freqs_hz: &Bound<'_, PyAny>,
) -> PyResult<Vec<Complex64>> {
    let f = frequencies(py, freqs_hz)?;
    if f.len() > MAX_FREQUENCIES {
        return Err(crate::py_error(wheelrail::Error::TooLarge {
            name: "freqs_hz".into(),
            value: f.len() as f64,
            what: "frequencies",
            requested: f.len() as f64,
            limit: MAX_FREQUENCIES as f64,
        }));
    }
    supervised(py, None, move |monitor| {
        model.with(|r| {
            let mut out = Vec::with_capacity(f.len());
            for (i, fi) in f.iter().enumerate() {
                // Ctrl-C between frequencies (a discrete track's takes milliseconds)
                if i % 64 == 0 && monitor.cancelled() {
                    return Err(wheelrail::Error::Cancelled {
                        task: "receptance",
                        done: i as u64,
                        total: f.len() as u64,
                    });
                }
                let a = r.receptance(2.0 * std::f64::consts::PI * fi);
                if !(a.re.is_finite() && a.im.is_finite()) {
                    return Err(wheelrail::Error::InvalidParameter {
                        name: format!("freqs_hz[{i}]"),
                        value: *fi,
                        reason: "the model's receptance is not finite there \
                             (a resonance without damping?)"
                            .into(),
                    });
                }
                out.push(a);
            }
            Ok(out)
        })
    })
}

/// The point receptance of a wheel model (`{"rigid": {"mass_kg": 600}}`, `{"mass_spring":
/// …}`, `{"modal": …}`) at each frequency of `freqs_hz` (Hz, positive), m/N, complex
/// (`e^{iωt}`: a passive model has `Im α ≤ 0`).
#[pyfunction]
fn wheel_receptance<'py>(
    py: Python<'py>,
    wheel: &Bound<'_, PyAny>,
    freqs_hz: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let w: AnyWheel = model(py, "wheel", wheel)?;
    Ok(evaluate(py, AnyReceptance::Wheel(w), freqs_hz)?.into_pyarray(py))
}

/// A track from its document: a continuous model (`{"timoshenko": …}`, `{"euler_bernoulli":
/// …}`, `{"discrete": {"track": …, "position_m": …}}`, `{"pin_jointed": {"track": …,
/// "distance_m": …}}`) or a scenario's time-domain track (`"standard_fit"`, `{"fit": …}` —
/// fitted here — or `{"model": …}`).
fn track_model(py: Python<'_>, track: &Bound<'_, PyAny>) -> PyResult<AnyReceptance> {
    let text = crate::json_text(py, "track", track)?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad_argument("track", format!("is not JSON: {e}")))?;
    let key = match &value {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Object(o) if o.len() == 1 => {
            o.keys().next().cloned().unwrap_or_default()
        }
        _ => String::new(),
    };
    let doc = pyo3::types::PyString::new(py, &text);
    match key.as_str() {
        "timoshenko" | "euler_bernoulli" | "discrete" | "pin_jointed" => {
            Ok(AnyReceptance::Target(model(py, "track", doc.as_any())?))
        }
        _ => {
            let t: TrackConfig = model(py, "track", doc.as_any())?;
            let built = supervised(py, None, |m| t.build_observed(&mut crate::Watch(m)))?;
            Ok(AnyReceptance::Built(built))
        }
    }
}

/// The point receptance of a track at each frequency of `freqs_hz` (Hz, positive), m/N,
/// complex. `track` is a continuous model (`{"timoshenko": …}`, `{"euler_bernoulli": …}`,
/// `{"discrete": {"track": …, "position_m": …}}`, `{"pin_jointed": …}`) or a scenario's
/// time-domain track (`"standard_fit"`, `{"fit": …}`, `{"model": …}`).
#[pyfunction]
fn track_receptance<'py>(
    py: Python<'py>,
    track: &Bound<'_, PyAny>,
    freqs_hz: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let t = track_model(py, track)?;
    Ok(evaluate(py, t, freqs_hz)?.into_pyarray(py))
}

/// Runs `f` with the linear coupling (paper eq. 3) of a wheel, a track and a contact law
/// linearised at `preload_n`.
fn with_coupling<'py, T>(
    py: Python<'py>,
    wheel: &Bound<'_, PyAny>,
    track: &Bound<'_, PyAny>,
    contact: &Bound<'_, PyAny>,
    preload_n: f64,
    f: impl FnOnce(&LinearCoupling) -> wheelrail::Result<T> + Send,
) -> PyResult<T>
where
    T: Send,
{
    let w: AnyWheel = model(py, "wheel", wheel)?;
    let t = track_model(py, track)?;
    let c: AnyContact = model(py, "contact", contact)?;
    supervised(py, None, move |_| {
        t.with(|r| {
            let coupling = LinearCoupling::from_contact(&w, r, &c as &dyn ContactLaw, preload_n)?;
            f(&coupling)
        })
    })
}

/// Paper eq. 3: the band spectra of the contact force, the wheel and the rail displacement for
/// a roughness band spectrum (`wheelrail.Bands`, reference displacement), the contact
/// linearised at `preload_n`. Returns a dict `force`, `wheel`, `rail` of `wheelrail.Bands`
/// fields.
#[pyfunction]
fn eq3<'py>(
    py: Python<'py>,
    wheel: &Bound<'_, PyAny>,
    track: &Bound<'_, PyAny>,
    contact: &Bound<'_, PyAny>,
    preload_n: f64,
    roughness: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = band_spectrum(py, "roughness", roughness)?;
    let (f, w, x) = with_coupling(py, wheel, track, contact, preload_n, |c| {
        Ok((
            c.force_spectrum(&r)?,
            c.wheel_spectrum(&r)?,
            c.rail_spectrum(&r)?,
        ))
    })?;
    let d = PyDict::new(py);
    d.set_item("force", bands_dict(py, &f)?)?;
    d.set_item("wheel", bands_dict(py, &w)?)?;
    d.set_item("rail", bands_dict(py, &x)?)?;
    Ok(d)
}

/// The hybrid method's equivalent roughness (dB re 1 µm on frequency bands) of a contact-force
/// band spectrum (`wheelrail.Bands`, reference force) through the linear model of the same
/// wheel, track and contact: `R = F · S`.
#[pyfunction]
fn equivalent_roughness<'py>(
    py: Python<'py>,
    force: &Bound<'_, PyAny>,
    wheel: &Bound<'_, PyAny>,
    track: &Bound<'_, PyAny>,
    contact: &Bound<'_, PyAny>,
    preload_n: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let f = band_spectrum(py, "force", force)?;
    let r = with_coupling(py, wheel, track, contact, preload_n, |c| {
        wheelrail::hybrid::equivalent_roughness(&f, c)
    })?;
    bands_dict(py, &r)
}

/// The attenuation of a contact filter (the `outputs.sound.filter` form) in the one-third-octave
/// wavelength band centred on each wavelength of `wavelengths_m` (m, positive), dB (≤ 0), and
/// the filter's description.
#[pyfunction]
#[pyo3(signature = (filter, wavelengths_m, preload_n = 50e3))]
fn contact_filter_db<'py>(
    py: Python<'py>,
    filter: &Bound<'_, PyAny>,
    wavelengths_m: &Bound<'_, PyAny>,
    preload_n: f64,
) -> PyResult<(Bound<'py, PyArray1<f64>>, String)> {
    let f: FilterConfig = model(py, "filter", filter)?;
    let w = finite_floats(py, "wavelengths_m", wavelengths_m)?;
    let Some(filter) = f.build(preload_n).py()? else {
        return Ok((array(py, vec![0.0; w.len()]), "no contact filter".into()));
    };
    let mut out = Vec::with_capacity(w.len());
    for (i, x) in w.iter().enumerate() {
        let a = filter.band_attenuation_db(*x);
        if !a.is_finite() {
            return Err(crate::py_error(wheelrail::Error::InvalidParameter {
                name: format!("wavelengths_m[{i}]"),
                value: *x,
                reason: "the filter has no finite value there (a wavelength must be positive)"
                    .into(),
            }));
        }
        out.push(a);
    }
    Ok((array(py, out), filter.describe()))
}

/// Rolling-noise sound power (dB re 1 pW per band) of a roughness at `speed_m_per_s`, through
/// the crate's detailed models (a scenario's `outputs.sound`: the contact `filter`,
/// `detailed_wheel`, `detailed_track`, `sleepers`), the contact linearised at `preload_n`.
/// Returns a dict `rail`, `wheel`, `sleeper`, `total` of `wheelrail.Bands` fields, `lwa_db`
/// (dB(A) re 1 pW) and `contact_filter`.
#[pyfunction]
#[pyo3(signature = (roughness, speed_m_per_s, contact, preload_n, sound = None, low_hz = 50.0, high_hz = 5000.0))]
#[allow(clippy::too_many_arguments)]
fn rolling_noise<'py>(
    py: Python<'py>,
    roughness: &Roughness,
    speed_m_per_s: f64,
    contact: &Bound<'_, PyAny>,
    preload_n: f64,
    sound: Option<&Bound<'_, PyAny>>,
    low_hz: f64,
    high_hz: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let c: AnyContact = model(py, "contact", contact)?;
    let spec: SoundSpec = match sound {
        Some(s) => model(py, "sound", s)?,
        None => SoundSpec::default(),
    };
    let bands = BandSet::new(low_hz, high_hz).py()?;
    let rough = &roughness.inner;
    let (power, described) = supervised(py, None, move |_| {
        spec.with_noise_model(&c, preload_n, "sound", |m| {
            m.rolling_noise(rough, speed_m_per_s, bands)
        })
    })?;
    if !power.lwa_db().is_finite() {
        return Err(bad_argument(
            "roughness",
            format!(
                "has no energy in the bands {low_hz} … {high_hz} Hz at {speed_m_per_s:e} m/s \
                 (its wavelengths {:e} … {:e} m map outside them)",
                rough.wavelength_range_m().0,
                rough.wavelength_range_m().1
            ),
        ));
    }
    let d = PyDict::new(py);
    d.set_item("rail", bands_dict(py, power.rail())?)?;
    d.set_item("wheel", bands_dict(py, power.wheel())?)?;
    d.set_item("sleeper", bands_dict(py, power.sleeper())?)?;
    d.set_item("total", bands_dict(py, power.total())?)?;
    d.set_item("lwa_db", power.lwa_db())?;
    d.set_item("contact_filter", described)?;
    Ok(d)
}

/// The one-third-octave wavelength spectrum of a measured record (`distance_m` increasing and
/// uniform, `displacement_m` positive for an indentation) and its ISO 3095 comparison, as the
/// command `wheelrail roughness` computes them. By default the segments are long enough to
/// resolve the limit's longest wavelength when the record allows. Returns a dict: `spectrum`
/// (a `Roughness`), `segments`, `segment_length_m`, `spikes_removed`,
/// `longest_resolved_wavelength_m`, `iso3095` (the comparison as plain data).
#[pyfunction]
#[pyo3(signature = (distance_m, displacement_m, segment_length_m = None, spike_curvature_per_m = Some(1e3)))]
fn analyse_profile<'py>(
    py: Python<'py>,
    distance_m: &Bound<'_, PyAny>,
    displacement_m: &Bound<'_, PyAny>,
    segment_length_m: Option<f64>,
    spike_curvature_per_m: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let x = crate::floats(py, "distance_m", distance_m)?;
    let r = crate::floats(py, "displacement_m", displacement_m)?;
    let mut spec = ProfileAnalysisSpec {
        spike_curvature_per_m,
        ..ProfileAnalysisSpec::default()
    };
    spec.segment_length_m = match segment_length_m {
        Some(l) => l,
        None => spec.segment_length_resolving_m(ISO3095_LONGEST_M).py()?,
    };
    let (m, iso) = supervised(py, None, move |_| {
        let a = ProfileAnalysis::new(spec)?;
        let m = a.analyse_record(&x, &r)?;
        let iso = m.compare_iso3095()?;
        Ok((m, iso))
    })?;
    let d = PyDict::new(py);
    d.set_item(
        "spectrum",
        Roughness {
            inner: m.spectrum().clone(),
        },
    )?;
    d.set_item("segments", m.segments())?;
    d.set_item("segment_length_m", m.segment_length_m())?;
    d.set_item("spikes_removed", m.spikes_removed())?;
    d.set_item(
        "longest_resolved_wavelength_m",
        m.longest_resolved_wavelength_m(),
    )?;
    let comparison = to_python(py, &iso)?;
    let verdict = match iso.verdict() {
        Verdict::Met => "met",
        Verdict::Exceeded => "exceeded",
        _ => "not_assessed",
    };
    comparison.set_item("verdict", verdict)?;
    d.set_item("iso3095", comparison)?;
    Ok(d)
}

/// The A-weighting (IEC 61672-1) at each frequency of `freqs_hz`, dB.
#[pyfunction]
fn a_weighting_db<'py>(
    py: Python<'py>,
    freqs_hz: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let f = frequencies(py, freqs_hz)?;
    Ok(array(
        py,
        f.iter()
            .map(|x| wheelrail::spectrum::a_weighting_db(*x))
            .collect(),
    ))
}

/// The same calls without the Python layer, timed in Rust (for the overhead measurement of
/// python/examples/overhead.py): `what` is `scenario_run` (`doc` a scenario), `wheel_receptance`
/// or `track_receptance` (`doc` the model, on `freqs_hz`); seconds per call, `repeats` calls.
#[pyfunction]
fn _rust_seconds(
    py: Python<'_>,
    what: &str,
    doc: &Bound<'_, PyAny>,
    freqs_hz: &Bound<'_, PyAny>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let time = |f: &dyn Fn() -> wheelrail::Result<()>| -> wheelrail::Result<Vec<f64>> {
        (0..repeats)
            .map(|_| {
                let t = std::time::Instant::now();
                f()?;
                Ok(t.elapsed().as_secs_f64())
            })
            .collect()
    };
    let f = finite_floats(py, "freqs_hz", freqs_hz)?;
    let on_grid = |r: &dyn Receptance| {
        let mut out = Vec::with_capacity(f.len());
        for x in &f {
            out.push(r.receptance(2.0 * std::f64::consts::PI * x));
        }
        std::hint::black_box(out);
    };
    match what {
        "scenario_run" => {
            let text = crate::json_text(py, "doc", doc)?;
            let s = wheelrail::scenario::Scenario::from_json(&text).py()?;
            py.detach(|| time(&|| s.run_any().map(std::hint::black_box).map(|_| ())))
                .py()
        }
        "wheel_receptance" => {
            let w: AnyWheel = model(py, "wheel", doc)?;
            py.detach(|| {
                time(&|| {
                    on_grid(&w);
                    Ok(())
                })
            })
            .py()
        }
        "track_receptance" => {
            let t = track_model(py, doc)?;
            py.detach(|| {
                time(&|| {
                    t.with(|r| {
                        on_grid(r);
                        Ok(())
                    })
                })
            })
            .py()
        }
        _ => Err(bad_argument("what", format!("`{what}` is not timed here"))),
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Roughness>()?;
    m.add_function(wrap_pyfunction!(_rust_seconds, m)?)?;
    m.add_function(wrap_pyfunction!(wheel_receptance, m)?)?;
    m.add_function(wrap_pyfunction!(track_receptance, m)?)?;
    m.add_function(wrap_pyfunction!(eq3, m)?)?;
    m.add_function(wrap_pyfunction!(equivalent_roughness, m)?)?;
    m.add_function(wrap_pyfunction!(contact_filter_db, m)?)?;
    m.add_function(wrap_pyfunction!(rolling_noise, m)?)?;
    m.add_function(wrap_pyfunction!(analyse_profile, m)?)?;
    m.add_function(wrap_pyfunction!(a_weighting_db, m)?)?;
    Ok(())
}
