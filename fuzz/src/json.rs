//! Mutated JSON: every deserialisable configuration type and whole scenarios, starting from
//! valid documents (the guide's snippets, `docs/scenario.json`, serialised presets) and changed
//! one to three times (hostile numbers, wrong types, removed or unknown keys, swapped enum tags,
//! emptied or inflated arrays, truncated text).

use crate::cx::{first_non_finite, Cx, Kind};
use crate::families as fam;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::{json, Value};
use wheelrail::config::{AnyContact, AnyExcitation, AnyIntegrator, AnyTrack, AnyWheel};
use wheelrail::contact::{ContactGeometry, LinearContact};
use wheelrail::defect::{Passage, Profile, RailJoint, WheelFlat};
use wheelrail::excitation::{ProfileAtSpeed, SampledProfile, Sinusoid};
use wheelrail::fit::FitOptions;
use wheelrail::integrate::{DormandPrince, Rk4};
use wheelrail::presets;
use wheelrail::roughness::{RoughnessHistory, RoughnessSpectrum, Synthesis};
use wheelrail::scenario::{from_json_str, Scenario, ScenarioSpec};
use wheelrail::solver::RunSettings;
use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
use wheelrail::study::StudyConfig;
use wheelrail::track::{EulerBernoulliTrack, Foundation, Rail, SupportLayer, TimoshenkoTrack};
use wheelrail::wheel::{ModalWheel, RigidWheel};

const GUIDE: &str = include_str!("../../docs/scenario.md");
pub const SCENARIO: &str = include_str!("../../docs/scenario.json");

const NUMBERS: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "0.5",
    "1.5",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-300",
    "1e300",
    "4294967296",
    "18446744073709551615",
    "-9223372036854775808",
    "9007199254740993",
    "1e20",
    "100000000000",
    "1e-12",
];

/// The guide's JSON snippets with the configuration type their section names.
fn snippets() -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    let mut kind = "scenario";
    let mut block: Option<String> = None;
    for line in GUIDE.lines() {
        let t = line.trim();
        if let Some(k) = t
            .strip_prefix("<!-- type: ")
            .and_then(|r| r.strip_suffix(" -->"))
        {
            kind = k;
        } else if t == "```json" {
            block = Some(String::new());
        } else if t == "```" && block.is_some() {
            out.push((kind, block.take().unwrap_or_default()));
        } else if let Some(b) = block.as_mut() {
            b.push_str(line);
            b.push('\n');
        }
    }
    out
}

fn paths(v: &Value, here: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                here.push(Seg::Key(k.clone()));
                paths(c, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                here.push(Seg::Index(i));
                paths(c, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

fn node<'a>(v: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match s {
            Seg::Key(k) => cur.get_mut(k.as_str())?,
            Seg::Index(i) => cur.get_mut(*i)?,
        };
    }
    Some(cur)
}

fn strings(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => out.push(s.clone()),
        Value::Object(m) => {
            for (k, c) in m {
                out.push(k.clone());
                strings(c, out);
            }
        }
        Value::Array(a) => a.iter().for_each(|c| strings(c, out)),
        _ => {}
    }
}

/// One mutation at a random node; with `numbers_only`, a hostile value for a random number.
pub fn mutate(cx: &mut Cx, doc: &mut Value, numbers_only: bool) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    if numbers_only {
        all.retain(|p| matches!(node(doc, p), Some(Value::Number(_))));
        if all.is_empty() {
            return;
        }
        let path = all[cx.rng_index(all.len())].clone();
        if let Some(n) = node(doc, &path) {
            let t = NUMBERS[cx.rng_index(NUMBERS.len())];
            *n = if cx.coin(0.5) {
                serde_json::from_str(t).unwrap_or(Value::Null)
            } else {
                let f = n.as_f64().unwrap_or(1.0) * 10f64.powf(cx.rng_f64(-3.0, 3.0));
                json!(f)
            };
        }
        return;
    }
    let mut words = vec![
        "rigid".to_string(),
        "mass_spring".into(),
        "modal".into(),
        "hertz".into(),
        "linear".into(),
        "rk4".into(),
        "dormand_prince".into(),
        "exponential".into(),
        "event_substeps".into(),
        "smooth".into(),
        "sinusoid".into(),
        "standard_fit".into(),
        "fit".into(),
        "model".into(),
        "rational".into(),
        "NaN".into(),
        "inf".into(),
        "".into(),
    ];
    strings(doc, &mut words);
    let path = all[cx.rng_index(all.len())].clone();
    let Some(n) = node(doc, &path) else { return };
    let op = cx.rng_index(10);
    match (op, &mut *n) {
        (0 | 1, _) => {
            let t = NUMBERS[cx.rng_index(NUMBERS.len())];
            *n = serde_json::from_str(t).unwrap_or(Value::Null);
        }
        (2, Value::Number(x)) => {
            let f = x.as_f64().unwrap_or(1.0) * 10f64.powf(cx.rng_f64(-12.0, 12.0));
            let f = if cx.coin(0.3) { -f } else { f };
            *n = json!(f);
        }
        (3, Value::Object(m)) if !m.is_empty() => {
            let k = m
                .keys()
                .nth(cx.rng_index(m.len()))
                .cloned()
                .unwrap_or_default();
            m.remove(&k);
        }
        (4, Value::Object(m)) => {
            let w = words[cx.rng_index(words.len())].clone();
            m.insert(w, json!(1.0));
        }
        (5, Value::Array(a)) => match cx.rng_index(4) {
            0 => a.clear(),
            1 => a.reverse(),
            2 if !a.is_empty() => {
                let reps = cx.pick(&[2usize, 10, 1000, 100_000]);
                let first = a[0].clone();
                a.resize(reps.max(a.len()), first);
            }
            _ => {
                a.pop();
            }
        },
        (6, Value::String(_)) | (7, _) => {
            *n = Value::String(words[cx.rng_index(words.len())].clone());
        }
        (8, _) => {
            let odd = [Value::Null, json!(true), json!([]), json!({}), json!("1.0")];
            *n = odd[cx.rng_index(odd.len())].clone();
        }
        _ => {
            // wrap in an object keyed by a known word: a plausible but wrong enum form
            let w = words[cx.rng_index(words.len())].clone();
            let inner = n.take();
            *n = json!({ w: inner });
        }
    }
}

fn text_mutate(cx: &mut Cx, s: &str) -> String {
    let b: Vec<char> = s.chars().collect();
    if b.is_empty() {
        return String::new();
    }
    let i = cx.rng_index(b.len());
    match cx.rng_index(3) {
        0 => b[..i].iter().collect(),
        1 => {
            let mut v = b.clone();
            v.insert(
                i,
                cx.pick(&['{', '}', '"', ',', ':', '-', 'e', '9', '\u{0}', 'é']),
            );
            v.into_iter().collect()
        }
        _ => {
            let mut v = b.clone();
            v.remove(i);
            v.into_iter().collect()
        }
    }
}

fn mutated(cx: &mut Cx, valid: &str) -> String {
    let mut doc: Value = serde_json::from_str(valid).unwrap_or(Value::Null);
    let k = 1 + cx.rng_index(3);
    let numbers_only = cx.coin(0.4);
    if cx.hostility > 0.0 || cx.coin(0.8) {
        for _ in 0..k {
            mutate(cx, &mut doc, numbers_only);
        }
    }
    let text = doc.to_string();
    if cx.coin(0.1) {
        text_mutate(cx, &text)
    } else {
        text
    }
}

/// Deserialise a mutated `valid`; whatever is accepted is audited, round-tripped and used.
fn one<T: Serialize + DeserializeOwned>(
    cx: &mut Cx,
    name: &str,
    valid: &T,
    exercise: impl FnOnce(&mut Cx, &T),
) {
    let Ok(text) = serde_json::to_string(valid) else {
        cx.find(
            Kind::RoundTrip,
            name,
            "a valid value does not serialise".into(),
        );
        return;
    };
    let doc = mutated(cx, &text);
    let call = format!("from_json_str::<{name}>");
    let Some(v) = cx.call_with(&call, || from_json_str::<T>(&doc), |_| Vec::new()) else {
        return;
    };
    if let Some(p) = first_non_finite(&v) {
        cx.find(
            Kind::NonFinite,
            &call,
            format!("accepted a value holding {p}"),
        );
    }
    round_trip(cx, &call, &v);
    exercise(cx, &v);
}

fn round_trip<T: Serialize + DeserializeOwned>(cx: &mut Cx, call: &str, v: &T) {
    let Ok(s1) = serde_json::to_string(v) else {
        cx.find(
            Kind::RoundTrip,
            call,
            "an accepted value does not serialise".into(),
        );
        return;
    };
    match from_json_str::<T>(&s1) {
        Ok(v2) => {
            let s2 = serde_json::to_string(&v2).unwrap_or_default();
            if s1 != s2 {
                cx.find(Kind::RoundTrip, call, format!("{s1} became {s2}"));
            }
        }
        Err(e) => cx.find(
            Kind::RoundTrip,
            call,
            format!("{s1} is refused when read back: {e}"),
        ),
    }
}

fn spectrum() -> BandSpectrum {
    let b = BandSet::rolling_noise();
    let levels = (0..b.len()).map(|i| 60.0 + i as f64).collect();
    BandSpectrum::from_levels_db(b, levels, Reference::Force).expect("valid spectrum")
}

/// One configuration type, deserialised from a mutated valid document.
pub fn typed(cx: &mut Cx) {
    let settings = RunSettings::builder()
        .preload_n(5e4)
        .sample_rate_hz(20_000.0)
        .duration_s(0.02)
        .build()
        .expect("valid settings");
    let passage = Passage::builder()
        .speed_m_per_s(20.0)
        .duration_s(0.05)
        .build()
        .expect("valid passage");
    let profile = SampledProfile::new(0.0, 1e-3, vec![0.0, 1e-5, 0.0]).expect("valid profile");
    match cx.rng_index(33) {
        0 => one(cx, "RigidWheel", &RigidWheel::default(), |cx, w| {
            fam::exercise_state_space(cx, "RigidWheel", w)
        }),
        1 => one(
            cx,
            "MassSpringWheel",
            &presets::mass_spring_wheel(),
            |cx, w| fam::exercise_state_space(cx, "MassSpringWheel", w),
        ),
        2 => one(cx, "ModalWheel", &presets::modal_wheel(), |cx, w| {
            fam::exercise_state_space(cx, "ModalWheel", w)
        }),
        3 => one(
            cx,
            "WheelMode",
            &ModalWheel::synthetic_freight().modes()[0],
            |_, _| (),
        ),
        4 => one(cx, "Hertz", &presets::hertz(), |cx, h| {
            fam::exercise_contact(cx, h)
        }),
        5 => one(
            cx,
            "LinearContact",
            &LinearContact::new(1.4e9, 0.0).expect("valid"),
            fam::exercise_contact,
        ),
        6 => one(
            cx,
            "ContactGeometry",
            &ContactGeometry::reference(),
            |cx, g| {
                cx.call("Hertz::from_geometry", || {
                    wheelrail::contact::Hertz::from_geometry(g)
                });
            },
        ),
        7 => one(cx, "Rail", &Rail::uic60(), |_, _| ()),
        8 => one(
            cx,
            "SupportLayer",
            &SupportLayer::hysteretic(3.5e8, 0.25).expect("valid"),
            |_, _| (),
        ),
        9 => one(
            cx,
            "Foundation",
            &Foundation::standard_ballasted(),
            |_, _| (),
        ),
        10 => one(
            cx,
            "TimoshenkoTrack",
            &TimoshenkoTrack::standard(),
            |cx, t| fam::exercise_receptance(cx, "TimoshenkoTrack", t),
        ),
        11 => one(
            cx,
            "EulerBernoulliTrack",
            &EulerBernoulliTrack::standard(),
            |cx, t| fam::exercise_receptance(cx, "EulerBernoulliTrack", t),
        ),
        12 => one(
            cx,
            "RationalTrack",
            &presets::standard_track_fit(),
            |cx, t| fam::exercise_state_space(cx, "RationalTrack", t),
        ),
        13 => one(cx, "Rk4", &Rk4::default(), |_, _| ()),
        14 => one(
            cx,
            "DormandPrince",
            &DormandPrince::builder().build().expect("valid"),
            |_, _| (),
        ),
        15 => one(cx, "RunSettings", &settings, |_, _| ()),
        16 => one(cx, "FitOptions", &FitOptions::default(), |_, _| ()),
        17 => one(
            cx,
            "StudyConfig",
            &StudyConfig::builder()
                .sample_rate_hz(20_000.0)
                .duration_s(0.1)
                .build()
                .expect("valid"),
            |_, _| (),
        ),
        18 => one(
            cx,
            "Synthesis",
            &Synthesis::builder()
                .speed_m_per_s(30.0)
                .sample_rate_hz(20_000.0)
                .samples(1024)
                .build()
                .expect("valid"),
            |cx, s| {
                cx.call("Synthesis::bands", || s.bands());
            },
        ),
        19 => one(
            cx,
            "RoughnessSpectrum",
            &RoughnessSpectrum::iso3095_limit(),
            |cx, s| {
                let b = BandSet::rolling_noise();
                cx.call("RoughnessSpectrum::to_frequency_bands", || {
                    s.to_frequency_bands(30.0, b)
                });
            },
        ),
        20 => one(
            cx,
            "RoughnessHistory",
            &RoughnessHistory::new(1000.0, vec![0.0, 1e-6, -1e-6, 0.0]).expect("valid"),
            |cx, h| {
                cx.eval("RoughnessHistory::rms_m", || h.rms_m());
            },
        ),
        21 => one(cx, "BandSet", &BandSet::rolling_noise(), |cx, b| {
            cx.eval("BandSet::lower_hz", || b.lower_hz());
        }),
        22 => one(cx, "BandSpectrum", &spectrum(), |cx, s| {
            fam::exercise_spectrum(cx, s)
        }),
        23 => one(
            cx,
            "Sinusoid",
            &Sinusoid::new(1e-5, 500.0).expect("valid"),
            |_, _| (),
        ),
        24 => one(cx, "SampledProfile", &profile, |cx, p| {
            cx.eval("SampledProfile::value_at", || p.value_at(1e-3));
        }),
        25 => one(
            cx,
            "ProfileAtSpeed",
            &ProfileAtSpeed::new(profile.clone(), 20.0, 0.0).expect("valid"),
            |cx, p| {
                cx.eval("ProfileAtSpeed::end_time_s", || p.end_time_s());
            },
        ),
        26 => one(
            cx,
            "Profile",
            &Profile::new(vec![0.0, 0.01, 0.02], vec![0.0, 1e-4, 0.0]).expect("valid"),
            |cx, p| {
                cx.call("geometric_filter", || {
                    wheelrail::defect::geometric_filter(p, 0.46)
                });
            },
        ),
        27 => one(cx, "Passage", &passage, |_, _| ()),
        28 => one(
            cx,
            "WheelFlat",
            &WheelFlat::builder().depth_m(1e-3).build().expect("valid"),
            |cx, f| {
                cx.call("WheelFlat::excitation", || f.excitation(&passage));
            },
        ),
        29 => one(
            cx,
            "RailJoint",
            &RailJoint::builder().build().expect("valid"),
            |cx, j| {
                cx.call("RailJoint::excitation", || j.excitation(&passage, 0.46));
            },
        ),
        30 => one(
            cx,
            "AnyWheel",
            &AnyWheel::Modal(presets::modal_wheel()),
            |cx, w| fam::exercise_state_space(cx, "AnyWheel", w),
        ),
        31 => one(
            cx,
            "AnyTrack",
            &AnyTrack::Rational(presets::standard_track_fit()),
            |cx, t| fam::exercise_state_space(cx, "AnyTrack", t),
        ),
        _ => match cx.rng_index(4) {
            3 => one(
                cx,
                "Mattress",
                &wheelrail::contact::Mattress::matched(&presets::hertz(), 1e5).expect("valid"),
                |cx, m| {
                    cx.eval("Mattress::smooth_force", || m.smooth_force(1e-4));
                },
            ),
            0 => one(
                cx,
                "AnyContact",
                &AnyContact::Hertz(presets::hertz()),
                fam::exercise_contact,
            ),
            1 => one(
                cx,
                "AnyIntegrator",
                &AnyIntegrator::Rk4(Rk4::default()),
                |_, _| (),
            ),
            _ => one(
                cx,
                "AnyExcitation",
                &AnyExcitation::Sinusoid(Sinusoid::new(1e-5, 500.0).expect("valid")),
                |_, _| (),
            ),
        },
    }
}

/// A whole scenario: the guide's fragments combined into `docs/scenario.json`, mutated, parsed,
/// round-tripped and run under a deadline.
pub fn scenario(cx: &mut Cx) {
    let mut doc: Value = serde_json::from_str(SCENARIO).unwrap_or(Value::Null);
    let parts = snippets();
    for (kind, key) in [
        ("wheel", "wheel"),
        ("track", "track"),
        ("contact", "contact"),
        ("integrator", "integrator"),
        ("excitation", "excitation"),
    ] {
        let choices: Vec<&String> = parts
            .iter()
            .filter(|(k, _)| *k == kind)
            .map(|(_, s)| s)
            .collect();
        if !choices.is_empty() && cx.coin(0.5) {
            let s = choices[cx.rng_index(choices.len())];
            if let Ok(v) = serde_json::from_str::<Value>(s) {
                doc[key] = v;
            }
        }
    }
    // sometimes several wheels or lateral coupling (refused on most tracks and wheels: the
    // refusals are checked too)
    for kind in ["wheels", "lateral"] {
        let choices: Vec<&String> = parts
            .iter()
            .filter(|(k, _)| *k == kind)
            .map(|(_, s)| s)
            .collect();
        if !choices.is_empty() && cx.coin(0.1) {
            let s = choices[cx.rng_index(choices.len())];
            if let Ok(v) = serde_json::from_str::<Value>(s) {
                doc[kind] = v;
            }
        }
    }
    // short runs by default, so that the deadline is the exception
    doc["settings"]["duration_s"] = json!(0.1);
    doc["settings"]["settle_s"] = json!(0.01);
    let text = mutated(cx, &doc.to_string());
    let Some(sc) = cx.call_with(
        "Scenario::from_json",
        || Scenario::from_json(&text),
        |_| Vec::new(),
    ) else {
        // the same document through the other entry points must be refused too
        if cx.coin(0.2) {
            cx.call_with(
                "from_json_str::<ScenarioSpec>",
                || from_json_str::<ScenarioSpec>(&text),
                |_| Vec::new(),
            );
        }
        return;
    };
    round_trip(cx, "Scenario::to_json", sc.spec());
    if let Some(j) = cx.call("Scenario::to_json", || sc.to_json()) {
        cx.call_with(
            "Scenario::from_json",
            || Scenario::from_json(&j),
            |_| Vec::new(),
        );
    }
    cx.call("Scenario::excitation", || sc.excitation());
    if cx.coin(0.2) {
        cx.cancellable("TrackConfig::build_observed", |d| {
            sc.spec().track.build_observed(d)
        });
    }
    if cx.coin(0.5) {
        cx.cancellable_with(
            "Scenario::run_observed",
            |d| sc.run_observed(d),
            |o| {
                let mut v = Vec::new();
                if first_non_finite(o.simulation()).is_some()
                    || first_non_finite(o.summary()).is_some()
                {
                    v.push(f64::NAN);
                }
                v
            },
        );
    } else {
        run_any(cx, &sc);
    }
}

/// A scenario of any configuration through `run_any_observed`, its files and its report: no
/// non-finite number in a summary, a CSV file or a printed line.
fn run_any(cx: &mut Cx, sc: &Scenario) {
    use wheelrail::scenario::AnyOutput;
    let audit = |o: &AnyOutput| {
        let bad = match o {
            AnyOutput::Single(o) => {
                first_non_finite(o.simulation()).is_some()
                    || first_non_finite(o.summary()).is_some()
            }
            AnyOutput::WheelSet(o) => first_non_finite(o.summary()).is_some(),
            AnyOutput::Lateral(o) => first_non_finite(o.summary()).is_some(),
            _ => false,
        };
        if bad {
            vec![f64::NAN]
        } else {
            Vec::new()
        }
    };
    let Some(o) = cx.cancellable_with(
        "Scenario::run_any_observed",
        |d| sc.run_any_observed(d),
        |r| audit(r.output()),
    ) else {
        return;
    };
    let non_finite_text = |t: &str| t.contains("NaN") || t.contains("inf");
    cx.call_with(
        "ScenarioRun::files",
        || o.files(),
        |files| {
            let bad = files
                .iter()
                .any(|(name, text)| name.ends_with(".csv") && non_finite_text(text));
            if bad {
                vec![f64::NAN]
            } else {
                Vec::new()
            }
        },
    );
    let lines = o.report();
    if lines.iter().any(|l| non_finite_text(l)) {
        cx.find(
            crate::cx::Kind::NonFinite,
            "ScenarioRun::report",
            lines.join(" / "),
        );
    }
}
