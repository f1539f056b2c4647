//! What a map's build found when it judged the map against the
//! blade-element rotor it came from, kept in the file's header.
//!
//! A map is characterised once and then shared (issue 6), and whoever flies
//! it needs to know where it was shown to agree: the level trims by the FAA
//! trim bands and the four standard responses by the short-term bands
//! (`rotorlab rotor-map check`, which produces these verdicts; the numbers
//! behind them are its report). Plain data: rotor-map does not judge.

use serde::{Deserialize, Serialize};

/// One level-flight trim speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimVerdict {
    pub airspeed_kt: f64,
    /// Every difference inside its band (pitch, each control, torque).
    pub inside: bool,
    /// Map − blade-element torque (% of the blade-element one); `None`
    /// when the map did not trim.
    pub torque_diff_pct: Option<f64>,
    /// The largest control difference (% of travel).
    pub worst_control_pct: Option<f64>,
    /// Why a point has no differences, or that it lies beyond the table.
    pub note: Option<String>,
}

impl TrimVerdict {
    /// What was wrong with it, in a few words: its torque difference, or
    /// why there is none.
    fn why(&self) -> String {
        self.torque_diff_pct.map_or_else(
            || self.note.clone().unwrap_or_else(|| "no trim".into()),
            |d| format!("torque {d:+.1} %"),
        )
    }
}

/// One standard response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResponseVerdict {
    pub input: String,
    pub inside: bool,
    /// When the first quantity left its band, and which.
    pub first_out_s: Option<f64>,
    pub first_out: Option<String>,
    pub note: Option<String>,
    /// How large the input may be for the response to stay inside; `None`
    /// in files built before it was measured (session 24).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope: Option<SizeEnvelope>,
}

/// The same input flown at `step_in`, twice that, … up to the standard
/// size ([`ENVELOPE_STEPS`] steps), until a size leaves a band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SizeEnvelope {
    pub step_in: f64,
    /// The largest size up to which every size flown stayed inside every
    /// band (in); `None` when even the smallest left one.
    pub inside_up_to_in: Option<f64>,
}

/// How many steps of [`SizeEnvelope::step_in`] the full size is: the
/// envelope flies 1/10, 2/10, … of the input.
pub const ENVELOPE_STEPS: usize = 10;

impl ResponseVerdict {
    /// Where it holds, for a response that is out at its full size.
    fn envelope_words(&self) -> String {
        match &self.envelope {
            None => String::new(),
            Some(SizeEnvelope {
                inside_up_to_in: Some(x),
                ..
            }) => format!(" (inside up to {x:.2} in)"),
            Some(SizeEnvelope { step_in, .. }) => {
                format!(" (not inside at {step_in:.2} in either)")
            }
        }
    }
}

/// The build's judgement of its map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Qualification {
    /// The bands, in words (their source).
    pub bands: String,
    /// Level trims from hover, every few knots, to the blade-element
    /// rotor's fastest level trim.
    pub trims: Vec<TrimVerdict>,
    pub response_speed_kt: f64,
    pub response_seconds: f64,
    pub responses: Vec<ResponseVerdict>,
}

impl Qualification {
    /// The fastest speed up to which every level trim from hover is
    /// inside its bands (`None` when hover itself is not).
    pub fn trims_inside_to_kt(&self) -> Option<f64> {
        self.trims
            .iter()
            .take_while(|t| t.inside)
            .last()
            .map(|t| t.airspeed_kt)
    }

    /// The first trim outside its bands, past [`Self::trims_inside_to_kt`].
    pub fn first_trim_outside(&self) -> Option<&TrimVerdict> {
        self.trims.iter().find(|t| !t.inside)
    }

    /// What a run trimmed in level flight at `airspeed_kt` should know:
    /// `None` inside the speeds whose trims were all inside their bands,
    /// otherwise where they stopped being so.
    pub fn level_trim_note(&self, airspeed_kt: f64) -> Option<String> {
        let to = self.trims_inside_to_kt();
        if to.is_some_and(|to| airspeed_kt <= to) {
            return None;
        }
        let top = self.trims.last().map_or(0.0, |t| t.airspeed_kt);
        let first = self.first_trim_outside().map_or_else(String::new, |t| {
            format!(", first out at {} kt ({})", t.airspeed_kt, t.why())
        });
        let inside = to.map_or_else(
            || "at no speed from hover".to_string(),
            |to| format!("from hover to {to} kt"),
        );
        Some(format!(
            "the map's qualification found its level trims inside the FAA bands {inside}{first}; {airspeed_kt} kt is {}",
            if airspeed_kt > top {
                format!("beyond the speeds it checked (to {top} kt)")
            } else {
                "outside that".to_string()
            }
        ))
    }

    /// What a run of the standard response `input` at `airspeed_kt`, its
    /// input `amplitude_in` (in), should know: `None` where the envelope
    /// kept has every size up to it inside, or where nothing was judged
    /// (another speed, another input, a file without the envelope);
    /// otherwise how far the envelope goes. A negative size flies the
    /// mirror input, which the envelope (positive sizes) did not.
    pub fn response_note(
        &self,
        input: &str,
        airspeed_kt: f64,
        amplitude_in: f64,
    ) -> Option<String> {
        let v = self.responses.iter().find(|r| r.input == input)?;
        let e = v.envelope.as_ref()?;
        if (airspeed_kt - self.response_speed_kt).abs() > 0.5 {
            return None;
        }
        let size = amplitude_in.abs();
        let tolerance = 1e-9 * e.step_in;
        if amplitude_in >= 0.0 && e.inside_up_to_in.is_some_and(|x| size <= x + tolerance) {
            return None;
        }
        let largest = e.step_in * ENVELOPE_STEPS as f64;
        let found = match e.inside_up_to_in {
            Some(x) => format!("inside the FAA bands up to {x:.2} in"),
            None => format!(
                "outside the FAA bands at every size from {:.2} in",
                e.step_in
            ),
        };
        let this = if amplitude_in < 0.0 {
            format!("{amplitude_in} in flies the mirror input, which it did not check")
        } else if size > largest + tolerance
            && e.inside_up_to_in.is_some_and(|x| x + tolerance >= largest)
        {
            format!("{amplitude_in} in is beyond the sizes it checked")
        } else {
            format!("{amplitude_in} in is outside that")
        };
        Some(format!(
            "the map's qualification found the {input} at {} kt {found} for {} s; {this}",
            self.response_speed_kt, self.response_seconds
        ))
    }

    /// One line for people: where the trims agree and what the responses
    /// did.
    pub fn summary(&self) -> String {
        let top = self.trims.last().map_or(0.0, |t| t.airspeed_kt);
        let n = self.trims.len();
        let n_inside = self.trims.iter().filter(|t| t.inside).count();
        let trims = match (self.trims_inside_to_kt(), self.first_trim_outside()) {
            (_, None) => format!(
                "level trims inside the bands at all {n} speeds checked, hover to {top} kt"
            ),
            (to, Some(out)) => format!(
                "level trims inside the bands {}; first out at {} kt ({}); {n_inside} of {n} speeds inside, hover to {top} kt checked",
                to.map_or_else(|| "nowhere from hover".to_string(), |to| format!("from hover to {to} kt")),
                out.airspeed_kt,
                out.why()
            ),
        };
        let inside = self.responses.iter().filter(|r| r.inside).count();
        let outs: Vec<String> = self
            .responses
            .iter()
            .filter(|r| !r.inside)
            .map(|r| {
                let out = match (r.first_out_s, &r.first_out) {
                    (Some(t), Some(q)) => format!("{} out from {t:.2} s, {q} first", r.input),
                    _ => format!(
                        "{} out ({})",
                        r.input,
                        r.note.as_deref().unwrap_or("no run")
                    ),
                };
                out + &r.envelope_words()
            })
            .collect();
        let responses = if outs.is_empty() {
            format!(
                "all {} standard responses at {} kt inside for {} s",
                self.responses.len(),
                self.response_speed_kt,
                self.response_seconds
            )
        } else {
            format!(
                "{inside} of {} standard responses at {} kt inside for {} s; {}",
                self.responses.len(),
                self.response_speed_kt,
                self.response_seconds,
                outs.join(", ")
            )
        };
        format!("{trims}; {responses}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trim(kt: f64, inside: bool, torque: Option<f64>) -> TrimVerdict {
        TrimVerdict {
            airspeed_kt: kt,
            inside,
            torque_diff_pct: torque,
            worst_control_pct: torque.map(|_| 0.1),
            note: torque.is_none().then(|| "the map does not trim".into()),
        }
    }

    fn q(trims: Vec<TrimVerdict>, responses: Vec<ResponseVerdict>) -> Qualification {
        Qualification {
            bands: "test".into(),
            trims,
            response_speed_kt: 115.0,
            response_seconds: 5.0,
            responses,
        }
    }

    #[test]
    fn the_trims_are_inside_up_to_the_first_that_is_not() {
        let a = q(
            vec![
                trim(0.0, true, Some(0.1)),
                trim(2.5, true, Some(0.2)),
                trim(5.0, false, Some(10.6)),
                trim(7.5, true, Some(0.2)),
            ],
            vec![],
        );
        assert_eq!(a.trims_inside_to_kt(), Some(2.5));
        let s = a.summary();
        assert!(
            s.contains(
                "from hover to 2.5 kt; first out at 5 kt (torque +10.6 %); 3 of 4 speeds inside, hover to 7.5 kt checked"
            ),
            "{s}"
        );
        let none = q(vec![trim(0.0, false, None)], vec![]);
        assert_eq!(none.trims_inside_to_kt(), None);
        let s = none.summary();
        assert!(
            s.starts_with("level trims inside the bands nowhere from hover; first out at 0 kt (the map does not trim)"),
            "{s}"
        );
    }

    #[test]
    fn a_level_trim_past_the_inside_speeds_gets_a_note() {
        let a = q(
            vec![
                trim(0.0, true, Some(0.1)),
                trim(2.5, true, Some(0.2)),
                trim(5.0, false, Some(10.6)),
            ],
            vec![],
        );
        assert_eq!(a.level_trim_note(0.0), None);
        assert_eq!(a.level_trim_note(2.5), None);
        let n = a.level_trim_note(4.0).unwrap();
        assert!(
            n.contains(
                "from hover to 2.5 kt, first out at 5 kt (torque +10.6 %); 4 kt is outside that"
            ),
            "{n}"
        );
        let n = a.level_trim_note(9.0).unwrap();
        assert!(
            n.ends_with("9 kt is beyond the speeds it checked (to 5 kt)"),
            "{n}"
        );
    }

    #[test]
    fn the_summary_names_each_response_out_and_when() {
        let r = |input: &str, out: Option<(f64, &str)>| ResponseVerdict {
            input: input.into(),
            inside: out.is_none(),
            first_out_s: out.map(|o| o.0),
            first_out: out.map(|o| o.1.to_string()),
            note: None,
            envelope: None,
        };
        let a = q(
            vec![trim(0.0, true, Some(0.0))],
            vec![
                r("long-impulse", None),
                r("lat-step", Some((2.9, "roll rate (deg/s)"))),
            ],
        );
        let s = a.summary();
        assert!(
            s.contains("1 of 2 standard responses at 115 kt inside for 5 s; lat-step out from 2.90 s, roll rate (deg/s) first"),
            "{s}"
        );
        // With its envelope, where it holds; and a file from before the
        // envelope was kept still reads.
        let mut b = a.clone();
        b.responses[1].envelope = Some(SizeEnvelope {
            step_in: 0.1,
            inside_up_to_in: Some(0.3),
        });
        b.responses[0].envelope = Some(SizeEnvelope {
            step_in: 0.1,
            inside_up_to_in: Some(1.0),
        });
        let s = b.summary();
        assert!(
            s.ends_with("lat-step out from 2.90 s, roll rate (deg/s) first (inside up to 0.30 in)"),
            "{s}"
        );
        b.responses[1].envelope.as_mut().unwrap().inside_up_to_in = None;
        assert!(
            b.summary()
                .ends_with("first (not inside at 0.10 in either)"),
            "{}",
            b.summary()
        );
        let old = r#"{"input":"lat-step","inside":false,"first_out_s":2.9,"first_out":"roll rate (deg/s)","note":null}"#;
        let v: ResponseVerdict = serde_json::from_str(old).unwrap();
        assert_eq!(v.envelope, None);
        let back: ResponseVerdict =
            serde_json::from_str(&serde_json::to_string(&b.responses[1]).unwrap()).unwrap();
        assert_eq!(back, b.responses[1]);
    }

    #[test]
    fn a_response_past_its_envelope_gets_a_note() {
        let r = |input: &str, inside_up_to_in: Option<f64>| ResponseVerdict {
            input: input.into(),
            inside: inside_up_to_in == Some(1.0),
            first_out_s: None,
            first_out: None,
            note: None,
            envelope: Some(SizeEnvelope {
                step_in: 0.1,
                inside_up_to_in,
            }),
        };
        let a = q(
            vec![trim(0.0, true, Some(0.0))],
            vec![
                r("long-impulse", Some(1.0)),
                r("lat-step", Some(0.3)),
                r("pedal-doublet", None),
            ],
        );
        // Inside its envelope, another speed, an input not judged: nothing.
        assert_eq!(a.response_note("lat-step", 115.0, 0.3), None);
        assert_eq!(a.response_note("lat-step", 115.0, 0.25), None);
        assert_eq!(a.response_note("lat-step", 80.0, 1.0), None);
        assert_eq!(a.response_note("coll-step", 115.0, 1.0), None);
        assert_eq!(a.response_note("long-impulse", 115.0, 1.0), None);
        let n = a.response_note("lat-step", 115.0, 1.0).unwrap();
        assert_eq!(
            n,
            "the map's qualification found the lat-step at 115 kt inside the FAA bands up to 0.30 in for 5 s; 1 in is outside that"
        );
        let n = a.response_note("long-impulse", 115.0, 2.0).unwrap();
        assert!(
            n.ends_with("up to 1.00 in for 5 s; 2 in is beyond the sizes it checked"),
            "{n}"
        );
        let n = a.response_note("pedal-doublet", 115.0, 0.1).unwrap();
        assert!(
            n.contains("outside the FAA bands at every size from 0.10 in"),
            "{n}"
        );
        let n = a.response_note("lat-step", 115.0, -0.2).unwrap();
        assert!(
            n.ends_with("-0.2 in flies the mirror input, which it did not check"),
            "{n}"
        );
        // A file from before the envelope: no claim either way.
        let mut old = a.clone();
        old.responses[1].envelope = None;
        assert_eq!(old.response_note("lat-step", 115.0, 1.0), None);
    }
}
