//! The FAA Part 60 dynamic-stability bands (14 CFR Part 60, Appendix C,
//! Table C2A; `../shared/standards/sim-qualification-tolerances.md`) for
//! the modes of one linear model against a reference's: the long-term
//! (phugoid) response and the Dutch roll. Used by `rotorlab rotor-map check
//! --stability` (map against blade-element rotor, each linearised about
//! its own trim).
//!
//! Judged from the eigenvalues: period, and time to half or double
//! amplitude or damping ratio. The Dutch roll's time between bank and
//! sideslip peaks, and the non-periodic cases' time-history bands, need a
//! flown response and are not judged here.

use serde::Serialize;
use sim_core::linear::Mode;

/// Period band, as a fraction of the reference's period.
pub const PERIOD_FRACTION: f64 = 0.10;
/// The Dutch roll's period band may instead be ±0.5 s (the wider holds).
pub const DUTCH_ROLL_PERIOD_S: f64 = 0.5;
/// Time to half or double amplitude, as a fraction of the reference's.
pub const TIME_FRACTION: f64 = 0.10;
/// Damping ratio band, the alternative to the time band.
pub const DAMPING_RATIO: f64 = 0.02;

/// The window (s) Table C2A flies a non-periodic mode over ("±3° pitch
/// and ±5 kt over 20 s"). A mode that does not complete half a cycle in
/// it (period over twice this) shows no oscillation in any flown test, so
/// it is non-periodic there, whatever its eigenvalue's imaginary part:
/// near hover PSH's "Dutch roll" has ζ 0.95–0.99 and periods of 70–340 s,
/// where the period moves by a factor of two for a change of 0.007 in ζ.
pub const NON_PERIODIC_WINDOW_S: f64 = 20.0;

/// The modes the bands judge, by the names `sim_core::linear` gives them.
pub const JUDGED: [&str; 2] = ["phugoid", "Dutch roll"];

/// What one mode's eigenvalue says, as the bands read it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeFigures {
    pub real: f64,
    pub imag: f64,
    /// `None` for a non-periodic mode.
    pub period_s: Option<f64>,
    pub damping_ratio: f64,
    /// Time to half amplitude (stable) or to double it (unstable).
    pub time_to_half_or_double_s: Option<f64>,
    pub unstable: bool,
}

impl ModeFigures {
    pub fn of(m: &Mode) -> ModeFigures {
        ModeFigures {
            real: m.real,
            imag: m.imag,
            period_s: m.period_s,
            damping_ratio: m.damping_ratio,
            time_to_half_or_double_s: m.time_to_half_s.or(m.time_to_double_s),
            unstable: m.real > 0.0,
        }
    }
}

/// One mode of the test model against the reference's, by the bands.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeAgreement {
    pub mode: &'static str,
    pub reference: Option<ModeFigures>,
    pub test: Option<ModeFigures>,
    /// The period band's half-width here (s).
    pub period_band_s: Option<f64>,
    pub period_pass: Option<bool>,
    /// The time band (against the reference's, when both models' modes
    /// grow or both decay) or the damping-ratio band, whichever holds.
    pub damping_pass: Option<bool>,
    /// `None` where the bands do not judge from eigenvalues (the
    /// reference's mode missing or non-periodic); see `note`.
    pub pass: Option<bool>,
    pub note: Option<String>,
}

/// Each of [`JUDGED`] in `test` against `reference` (modes of linear
/// models about the same flight condition).
pub fn judge(reference: &[Mode], test: &[Mode]) -> Vec<ModeAgreement> {
    let find =
        |list: &[Mode], name: &str| list.iter().find(|m| m.name == name).map(ModeFigures::of);
    JUDGED
        .iter()
        .map(|&name| judge_mode(name, find(reference, name), find(test, name)))
        .collect()
}

fn judge_mode(
    mode: &'static str,
    reference: Option<ModeFigures>,
    test: Option<ModeFigures>,
) -> ModeAgreement {
    let unjudged = |note: String| ModeAgreement {
        mode,
        reference,
        test,
        period_band_s: None,
        period_pass: None,
        damping_pass: None,
        pass: None,
        note: Some(note),
    };
    let Some(r) = reference else {
        return unjudged(format!("the reference has no {mode} mode"));
    };
    let Some(r_period) = r.period_s else {
        return unjudged(format!(
            "the reference's {mode} is non-periodic: its bands are on a flown time history"
        ));
    };
    if r_period > 2.0 * NON_PERIODIC_WINDOW_S {
        return unjudged(format!(
            "the reference's {mode}, period {r_period:.0} s, completes less than half a cycle in {NON_PERIODIC_WINDOW_S} s: non-periodic, its bands are on a flown time history"
        ));
    }
    let band = match mode {
        m if m == JUDGED[1] => (PERIOD_FRACTION * r_period).max(DUTCH_ROLL_PERIOD_S),
        _ => PERIOD_FRACTION * r_period,
    };
    let Some(t) = test else {
        return ModeAgreement {
            period_band_s: Some(band),
            pass: Some(false),
            ..unjudged(format!("the map's model has no {mode} mode"))
        };
    };
    let period_pass = t.period_s.is_some_and(|p| (p - r_period).abs() <= band);
    let time_pass = match (r.time_to_half_or_double_s, t.time_to_half_or_double_s) {
        (Some(tr), Some(tt)) if r.unstable == t.unstable => (tt - tr).abs() <= TIME_FRACTION * tr,
        _ => false,
    };
    let damping_pass = time_pass || (t.damping_ratio - r.damping_ratio).abs() <= DAMPING_RATIO;
    ModeAgreement {
        mode,
        reference,
        test,
        period_band_s: Some(band),
        period_pass: Some(period_pass),
        damping_pass: Some(damping_pass),
        pass: Some(period_pass && damping_pass),
        note: t
            .period_s
            .is_none()
            .then(|| format!("the map's {mode} is non-periodic")),
    }
}

impl ModeAgreement {
    /// One line for people: period, damping ratio and time to half or
    /// double, reference / test, and the verdict.
    pub fn line(&self) -> String {
        let f = |m: Option<ModeFigures>, g: &dyn Fn(ModeFigures) -> Option<f64>, prec: usize| {
            m.and_then(g)
                .map_or("—".to_string(), |v| format!("{v:.prec$}"))
        };
        let (r, t) = (self.reference, self.test);
        let sense =
            |m: Option<ModeFigures>| m.map(|m| if m.unstable { "doubles" } else { "halves" });
        let time = |m: ModeFigures| m.time_to_half_or_double_s;
        let times = match (sense(r), sense(t)) {
            (Some(a), Some(b)) if a == b => {
                format!("{a} in {} / {} s", f(r, &time, 2), f(t, &time, 2))
            }
            (a, b) => format!(
                "{} in {} s / {} in {} s",
                a.unwrap_or("—"),
                f(r, &time, 2),
                b.unwrap_or("—"),
                f(t, &time, 2)
            ),
        };
        let verdict = match self.pass {
            Some(true) => "ok",
            Some(false) => "OUT",
            None => "not judged",
        };
        let mut s = format!(
            "{:<10} period {} / {} s (band ±{} s), ζ {} / {}, {times}  {verdict}",
            self.mode,
            f(r, &|m| m.period_s, 2),
            f(t, &|m| m.period_s, 2),
            self.period_band_s
                .map_or("—".to_string(), |b| format!("{b:.2}")),
            f(r, &|m| Some(m.damping_ratio), 3),
            f(t, &|m| Some(m.damping_ratio), 3),
        );
        if let Some(n) = &self.note {
            s += &format!(" ({n})");
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mode with eigenvalue `re ± im·i`, figures as `sim_core::linear`
    /// derives them.
    fn mode(name: &str, re: f64, im: f64) -> Mode {
        let w = re.hypot(im);
        let ln2 = std::f64::consts::LN_2;
        Mode {
            name: name.to_string(),
            real: re,
            imag: im,
            frequency_rad_s: w,
            damping_ratio: -re / w,
            period_s: (im > 0.0).then(|| 2.0 * std::f64::consts::PI / im),
            time_to_half_s: (re < 0.0).then(|| ln2 / -re),
            time_to_double_s: (re > 0.0).then(|| ln2 / re),
            eigenvector: Vec::new(),
        }
    }

    fn verdicts(reference: &[Mode], test: &[Mode]) -> Vec<Option<bool>> {
        judge(reference, test).iter().map(|a| a.pass).collect()
    }

    #[test]
    fn the_phugoid_is_judged_by_period_and_by_time_or_damping() {
        let be = [
            mode("phugoid", 0.0578, 0.3298),
            mode("Dutch roll", -0.6168, 2.2406),
        ];
        // Itself: inside.
        assert_eq!(verdicts(&be, &be), [Some(true), Some(true)]);
        // Time to double 12.0 against 5.8 s, ζ −0.173 against −0.309: out,
        // though the period (19.05 against 17.17 s) is inside its 1.9 s.
        let map = [mode("phugoid", 0.1187, 0.3659), be[1].clone()];
        let a = &judge(&be, &map)[0];
        assert_eq!(
            (a.period_pass, a.damping_pass, a.pass),
            (Some(true), Some(false), Some(false))
        );
        // ζ within 0.02 passes where the time to double is a third off (a
        // lightly damped mode: 69 against 46 s, ζ −0.030 against −0.045).
        let light = [mode("phugoid", 0.010, 0.33), be[1].clone()];
        let near = [mode("phugoid", 0.015, 0.33), be[1].clone()];
        let a = &judge(&light, &near)[0];
        assert!((a.test.unwrap().damping_ratio - a.reference.unwrap().damping_ratio).abs() < 0.02);
        assert_eq!(a.pass, Some(true));
        // A period 12 % long is out.
        let slow = [mode("phugoid", 0.0578, 0.3298 / 1.12), be[1].clone()];
        assert_eq!(verdicts(&be, &slow)[0], Some(false));
    }

    #[test]
    fn the_dutch_roll_period_band_is_the_wider_of_half_a_second_and_ten_percent() {
        let be = [
            mode("phugoid", 0.0578, 0.3298),
            mode("Dutch roll", -0.6168, 2.2406),
        ];
        // Period 2.80 s: the band is 0.5 s, not 0.28 s.
        let longer = |dt: f64| {
            let im = 2.0 * std::f64::consts::PI / (2.0 * std::f64::consts::PI / 2.2406 + dt);
            [be[0].clone(), mode("Dutch roll", -0.6168, im)]
        };
        let a = &judge(&be, &longer(0.45))[1];
        assert_eq!(a.period_band_s.map(|b| (b * 100.0).round()), Some(50.0));
        assert_eq!(a.period_pass, Some(true));
        assert_eq!(judge(&be, &longer(0.55))[1].period_pass, Some(false));
    }

    #[test]
    fn a_missing_or_non_periodic_mode_is_named() {
        let be = [
            mode("phugoid", 0.0578, 0.3298),
            mode("Dutch roll", -0.6168, 2.2406),
        ];
        // The map without a Dutch roll fails; a reference without one is
        // not judged.
        let only = [be[0].clone()];
        assert_eq!(verdicts(&be, &only), [Some(true), Some(false)]);
        let a = &judge(&only, &be)[1];
        assert_eq!(a.pass, None);
        assert!(a.line().contains("not judged"), "{}", a.line());
        // A non-periodic reference phugoid: its bands need a time history.
        let aperiodic = [mode("phugoid", 0.05, 0.0), be[1].clone()];
        let a = &judge(&aperiodic, &be)[0];
        assert_eq!(a.pass, None);
        assert!(a
            .note
            .as_deref()
            .is_some_and(|n| n.contains("non-periodic")));
        // Nor is one that completes less than half a cycle in the 20 s a
        // non-periodic mode is flown over (PSH's at 10 kt: period 171 s,
        // ζ 0.991; the map's 344 s, ζ 0.998).
        let slow = [be[0].clone(), mode("Dutch roll", -0.2656, 0.03664)];
        let near = [be[0].clone(), mode("Dutch roll", -0.2784, 0.01824)];
        let a = &judge(&slow, &near)[1];
        assert_eq!((a.pass, a.period_band_s), (None, None));
        assert!(
            a.note
                .as_deref()
                .is_some_and(|n| n.contains("less than half a cycle")),
            "{:?}",
            a.note
        );
        // At 40 s it is still judged.
        let forty = [
            be[0].clone(),
            mode("Dutch roll", -0.05, 2.0 * std::f64::consts::PI / 40.0),
        ];
        assert_eq!(judge(&forty, &forty)[1].pass, Some(true));
        // A time to double is not compared with a time to half.
        let stable = [mode("phugoid", -0.0578, 0.3298), be[1].clone()];
        let a = &judge(&be, &stable)[0];
        assert_eq!((a.period_pass, a.damping_pass), (Some(true), Some(false)));
    }
}
