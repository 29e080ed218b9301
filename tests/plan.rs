//! Plan parsing and validation: the bundled default plan (paper §IV-B) and every rejection
//! rule, with the phase, field path and TOML line of the error.

mod common;

use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::plan::{
    Contact, Plan, PlanError, DEFAULT_HAND_VERTICES, DEFAULT_PLAN_TOML, MAX_VERTICES, PLAN_LEVEL,
};
use multicontact_com::generator::timeline::Timeline;
use nalgebra::{Matrix3, Vector2, Vector3};

const TOL: f64 = 1e-9;

// ------------------------------------------------------------------------------------
// Default plan

#[test]
fn default_plan_parses_and_validates() {
    let plan = Plan::from_toml_str(DEFAULT_PLAN_TOML).expect("default plan must parse");
    plan.validate().expect("default plan must validate");
    assert_eq!(plan, Plan::default_plan());
    assert_eq!(plan.initial_com_height, 0.8);
    assert_eq!(plan.step_height, 0.05);
    assert_eq!(plan.phases.len(), 41);
    // Every phase line points at its `[[phase]]` header.
    let lines: Vec<&str> = DEFAULT_PLAN_TOML.lines().collect();
    for p in &plan.phases {
        assert!(lines[p.line - 1].starts_with("[[phase]]"), "line {}", p.line);
    }
    // All durations ±0.2 s (default margin).
    for p in &plan.phases {
        assert!((p.min_duration - (p.duration - 0.2)).abs() < TOL);
        assert!((p.max_duration - (p.duration + 0.2)).abs() < TOL);
    }
    assert!((plan.nominal_duration() - 28.85).abs() < TOL);
}

fn feet_only(plan: &Plan, j: usize) -> bool {
    let c = plan.in_contact(j);
    !c[Limb::LeftHand.index()] && !c[Limb::RightHand.index()]
}

fn pos(plan: &Plan, j: usize, l: Limb) -> Vector3<f64> {
    plan.phases[j].contacts[l.index()].as_ref().unwrap().position
}

fn ratio(plan: &Plan, j: usize, l: Limb) -> Vector3<f64> {
    plan.phases[j].contacts[l.index()].as_ref().unwrap().ratio
}

fn count(plan: &Plan, j: usize) -> usize {
    plan.in_contact(j).iter().filter(|&&c| c).count()
}

#[test]
fn default_plan_biped_part() {
    let plan = Plan::default_plan();
    let mut steps = Vec::new();
    let mut ss = 0;
    let mut ds_between = 0;
    for j in 0..plan.phases.len() {
        if !feet_only(&plan, j) {
            continue;
        }
        for l in [Limb::LeftFoot, Limb::RightFoot] {
            if let Some(c) = &plan.phases[j].contacts[l.index()] {
                assert!((c.position.y.abs() - 0.1).abs() < TOL, "feet at y = ±0.1");
                assert_eq!(c.position.y > 0.0, l == Limb::LeftFoot);
                assert_eq!(c.position.z, 0.0);
            }
        }
        if count(&plan, j) == 1 {
            ss += 1;
            assert!(
                (plan.phases[j].duration - 0.9).abs() < TOL,
                "single support 0.9 s"
            );
            let l = if plan.in_contact(j)[0] {
                Limb::LeftFoot
            } else {
                Limb::RightFoot
            };
            assert_eq!(ratio(&plan, j, l), Vector3::repeat(1.0));
        }
        // Double support right after a single support: a landing.
        if j > 0 && count(&plan, j) == 2 && count(&plan, j - 1) == 1 && feet_only(&plan, j - 1) {
            let (lf, rf) = (pos(&plan, j, Limb::LeftFoot), pos(&plan, j, Limb::RightFoot));
            let landed = if plan.in_contact(j - 1)[0] { rf } else { lf };
            let other = if plan.in_contact(j - 1)[0] { lf } else { rf };
            steps.push(landed.x - other.x);
            assert_eq!(ratio(&plan, j, Limb::LeftFoot), Vector3::repeat(0.5));
            assert_eq!(ratio(&plan, j, Limb::RightFoot), Vector3::repeat(0.5));
            if j + 1 < plan.phases.len() && count(&plan, j + 1) == 1 {
                ds_between += 1;
                assert!(
                    (plan.phases[j].duration - 0.35).abs() < TOL,
                    "double support 0.35 s"
                );
            }
        }
    }
    assert_eq!(ss, 10);
    assert_eq!(ds_between, 8);
    // 5 steps of 0.25 m + closing step, 3 steps of 0.25 m + closing step.
    let expected = [0.25, 0.25, 0.25, 0.25, 0.25, 0.0, 0.25, 0.25, 0.25, 0.0];
    assert_eq!(steps.len(), expected.len(), "{steps:?}");
    for (s, e) in steps.iter().zip(expected) {
        assert!((s - e).abs() < TOL, "{steps:?}");
    }
    // Standing phases: first 1.0 s, last >= 2 s, feet side by side, 0.5 / 0.5.
    let last = plan.phases.len() - 1;
    assert_eq!(plan.phases[0].duration, 1.0);
    assert!(plan.phases[last].duration >= 2.0);
    for j in [0, last] {
        assert_eq!(count(&plan, j), 2);
        assert!(feet_only(&plan, j));
        assert_eq!(pos(&plan, j, Limb::LeftFoot).x, pos(&plan, j, Limb::RightFoot).x);
        assert_eq!(ratio(&plan, j, Limb::LeftFoot), Vector3::repeat(0.5));
    }
}

#[test]
fn default_plan_quadruped_part() {
    let plan = Plan::default_plan();
    let n = plan.phases.len();
    let hands = |j: usize| plan.in_contact(j)[2] || plan.in_contact(j)[3];
    let first_hands = (0..n).find(|&j| hands(j)).unwrap();
    // Hands land together 0.45 m ahead of the feet centre, y = ±0.25, z = 0, finger triangle.
    assert_eq!(count(&plan, first_hands), 4);
    let feet_x =
        0.5 * (pos(&plan, first_hands, Limb::LeftFoot).x + pos(&plan, first_hands, Limb::RightFoot).x);
    for (l, y) in [(Limb::LeftHand, 0.25), (Limb::RightHand, -0.25)] {
        let c = plan.phases[first_hands].contacts[l.index()].as_ref().unwrap();
        assert!((c.position.x - feet_x - 0.45).abs() < TOL);
        assert!((c.position.y - y).abs() < TOL);
        assert_eq!(c.position.z, 0.0);
        assert_eq!(c.n_vertices, 3);
        for (v, d) in c.polygon().iter().zip(DEFAULT_HAND_VERTICES) {
            assert_eq!([v.x, v.y], d);
        }
    }
    // The phase before is a double support where both hands swing, 0.9 s.
    assert_eq!(count(&plan, first_hands - 1), 2);
    assert!((plan.phases[first_hands - 1].duration - 0.9).abs() < TOL);

    let mut two_limb = 0;
    let mut four_steady = 0;
    let mut hand_steps = Vec::new();
    let mut foot_steps = Vec::new();
    for j in first_hands..n {
        if !hands(j) {
            continue;
        }
        let c = plan.in_contact(j);
        if count(&plan, j) == 2 {
            two_limb += 1;
            assert!(
                (plan.phases[j].duration - 0.9).abs() < TOL,
                "two-limb support 0.9 s"
            );
            // Diagonal pair: left hand + right foot or right hand + left foot.
            let (h, f) = if c[Limb::LeftHand.index()] {
                (Limb::LeftHand, Limb::RightFoot)
            } else {
                (Limb::RightHand, Limb::LeftFoot)
            };
            assert!(c[h.index()] && c[f.index()], "diagonal pair in phase {j}");
            assert_eq!(ratio(&plan, j, h), Vector3::repeat(0.4));
            assert_eq!(ratio(&plan, j, f), Vector3::repeat(0.6));
        }
        if count(&plan, j) == 4 {
            for l in Limb::ALL {
                let want = if matches!(l, Limb::LeftHand | Limb::RightHand) {
                    0.2
                } else {
                    0.3
                };
                assert_eq!(ratio(&plan, j, l), Vector3::repeat(want));
            }
            if count(&plan, j - 1) == 2 && hands(j - 1) {
                // A trot landing: the landed hand / foot 0.15 m ahead of the other one.
                let landed_left_hand = !plan.in_contact(j - 1)[Limb::LeftHand.index()];
                let (lh, rh) = (pos(&plan, j, Limb::LeftHand).x, pos(&plan, j, Limb::RightHand).x);
                let (lf, rf) = (pos(&plan, j, Limb::LeftFoot).x, pos(&plan, j, Limb::RightFoot).x);
                if landed_left_hand {
                    hand_steps.push(lh - rh);
                    foot_steps.push(rf - lf);
                } else {
                    hand_steps.push(rh - lh);
                    foot_steps.push(lf - rf);
                }
                if j + 1 < n && count(&plan, j + 1) == 2 && hands(j + 1) {
                    four_steady += 1;
                    assert!(
                        (plan.phases[j].duration - 0.25).abs() < TOL,
                        "four-limb support 0.25 s"
                    );
                }
            }
        }
    }
    assert_eq!(two_limb, 8, "8 trot steps");
    assert_eq!(four_steady, 7);
    assert_eq!(hand_steps.len(), 8);
    for s in hand_steps.iter().chain(&foot_steps) {
        assert!(
            (s - 0.15).abs() < TOL,
            "trot step 0.15 m: {hand_steps:?} {foot_steps:?}"
        );
    }
}

#[test]
fn default_plan_com_heights() {
    let plan = Plan::default_plan();
    let hands = |j: usize| plan.in_contact(j)[2] || plan.in_contact(j)[3];
    let first_hands = (0..plan.phases.len()).find(|&j| hands(j)).unwrap();
    let biped: Vec<f64> = plan.phases[..first_hands - 1]
        .iter()
        .filter_map(|p| p.com_height)
        .collect();
    let low = biped.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        (plan.initial_com_height - low - 0.2).abs() < TOL,
        "waist drop of 0.2 m: {biped:?}"
    );
    assert_eq!(*biped.last().unwrap(), 0.8, "raised again");
    let quad: Vec<f64> = (0..plan.phases.len())
        .filter(|&j| hands(j))
        .filter_map(|j| plan.phases[j].com_height)
        .collect();
    assert!(!quad.is_empty());
    assert!(quad.iter().all(|&z| (z - 0.55).abs() < TOL), "{quad:?}");
    let last = plan.phases.iter().rev().find_map(|p| p.com_height).unwrap();
    assert_eq!(last, 0.8);
}

// ------------------------------------------------------------------------------------
// Invalid plans

const BASE: &str = "\
initial_com_height = 0.8
step_height = 0.05

[[phase]]
duration = 1.0
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5

[[phase]]
duration = 0.9
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 1.0
";

/// 1-based line of the only line of `text` containing `needle`.
fn line_with(text: &str, needle: &str) -> usize {
    let hits: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(hits.len(), 1, "`{needle}` must occur once in\n{text}");
    hits[0]
}

/// Replace the `nth` (0-based) occurrence of `from` by `to`.
fn replace_nth(text: &str, from: &str, to: &str, nth: usize) -> String {
    let (i, _) = text.match_indices(from).nth(nth).expect("pattern present");
    format!("{}{}{}", &text[..i], to, &text[i + from.len()..])
}

/// Assert an `Invalid` error with this phase, field, line (that of `line_needle`) and a
/// message containing `msg`.
#[track_caller]
fn assert_invalid(text: &str, phase: usize, field: &str, line_needle: Option<&str>, msg: &str) {
    let err = Plan::from_toml_str(text).expect_err("plan must be rejected");
    let want_line = line_needle.map_or(0, |n| line_with(text, n));
    match &err {
        PlanError::Invalid {
            phase: p,
            line,
            field: f,
            message,
        } => {
            assert_eq!(*p, phase, "{err}");
            assert_eq!(f, field, "{err}");
            assert_eq!(*line, want_line, "{err}");
            assert!(message.contains(msg), "message `{message}` lacks `{msg}`");
        }
        _ => panic!("expected Invalid, got {err:?}"),
    }
    // The Display form names everything too.
    let shown = err.to_string();
    assert!(shown.contains(field), "{shown}");
}

#[track_caller]
fn assert_parse(text: &str, line_needle: &str, msg: &str) {
    let err = Plan::from_toml_str(text).expect_err("plan must be rejected");
    match &err {
        PlanError::Parse { line, message } => {
            assert_eq!(*line, line_with(text, line_needle), "{err}");
            assert!(message.contains(msg), "message `{message}` lacks `{msg}`");
        }
        _ => panic!("expected Parse, got {err:?}"),
    }
}

#[test]
fn base_plan_is_valid() {
    let plan = Plan::from_toml_str(BASE).unwrap();
    assert_eq!(plan.phases.len(), 2);
    assert_eq!(plan.phases[0].line, 4);
    assert_eq!(plan.phases[1].line, 13);
    assert!((plan.phases[1].min_duration - 0.7).abs() < TOL);
    assert!((plan.phases[1].max_duration - 1.1).abs() < TOL);
    let c = plan.phases[0].contacts[0].as_ref().unwrap();
    assert_eq!(c.normal, Vector3::z());
    assert_eq!(c.rotation, Matrix3::identity());
    assert_eq!(c.n_vertices, 4);
    assert!(plan.phases[0].contacts[2].is_none());
}

#[test]
fn empty_plan() {
    assert_invalid(
        "initial_com_height = 0.8\n",
        PLAN_LEVEL,
        "phase",
        None,
        "no phases",
    );
    assert_invalid(
        "initial_com_height = 0.8\nphase = []\n",
        PLAN_LEVEL,
        "phase",
        None,
        "no phases",
    );
}

#[test]
fn non_finite_numbers() {
    let cases: &[(&str, &str, usize, usize, &str)] = &[
        // (from, to, occurrence, phase, field)
        (
            "initial_com_height = 0.8",
            "initial_com_height = nan",
            0,
            PLAN_LEVEL,
            "initial_com_height",
        ),
        (
            "step_height = 0.05",
            "step_height = inf",
            0,
            PLAN_LEVEL,
            "step_height",
        ),
        ("duration = 0.9", "duration = nan", 0, 1, "phase[1].duration"),
        ("duration = 1.0", "duration = +inf", 0, 0, "phase[0].duration"),
        (
            "position = [0.0, -0.1, 0.0]",
            "position = [0.0, -inf, 0.0]",
            0,
            0,
            "phase[0].contacts.right_foot.position",
        ),
        (
            "ratio = 1.0",
            "ratio = [1.0, nan, 1.0]",
            0,
            1,
            "phase[1].contacts.left_foot.ratio",
        ),
        (
            "ratio = 0.5",
            "ratio = nan",
            0,
            0,
            "phase[0].contacts.left_foot.ratio",
        ),
    ];
    for &(from, to, nth, phase, field) in cases {
        let text = replace_nth(BASE, from, to, nth);
        let needle = to.to_string();
        assert_invalid(&text, phase, field, Some(&needle), "finite");
    }
    // Optional fields added with a non-finite value.
    let adds: &[(&str, &str, usize, &str)] = &[
        ("duration = 0.9", "duration = 0.9\nmin = nan", 1, "phase[1].min"),
        ("duration = 0.9", "duration = 0.9\nmax = -inf", 1, "phase[1].max"),
        (
            "duration = 0.9",
            "duration = 0.9\ncom_height = nan",
            1,
            "phase[1].com_height",
        ),
        (
            "position = [0.0, 0.1, 0.0]\nratio = 1.0",
            "position = [0.0, 0.1, 0.0]\nnormal = [0.0, nan, 1.0]\nratio = 1.0",
            1,
            "phase[1].contacts.left_foot.normal",
        ),
        (
            "position = [0.0, 0.1, 0.0]\nratio = 1.0",
            "position = [0.0, 0.1, 0.0]\nratio = 1.0\nvertices = [[0.1, 0.1], [-0.1, inf], [0.0, -0.1]]",
            1,
            "phase[1].contacts.left_foot.vertices",
        ),
    ];
    for &(from, to, phase, field) in adds {
        let text = BASE.replace(from, to);
        let needle = to.lines().last().unwrap().to_string();
        let needle = if needle.starts_with("ratio") {
            to.lines().nth(1).unwrap().to_string()
        } else {
            needle
        };
        assert_invalid(&text, phase, field, Some(&needle), "finite");
    }
    let text = BASE.replace("step_height = 0.05", "step_height = 0.05\ndefault_margin = nan");
    assert_invalid(
        &text,
        PLAN_LEVEL,
        "default_margin",
        Some("default_margin"),
        "finite",
    );
}

#[test]
fn durations() {
    let t = BASE.replace("duration = 0.9", "duration = 0.0");
    assert_invalid(&t, 1, "phase[1].duration", Some("duration = 0.0"), "> 0");
    let t = BASE.replace("duration = 0.9", "duration = -1");
    assert_invalid(&t, 1, "phase[1].duration", Some("duration = -1"), "> 0");
    let t = BASE.replace("duration = 0.9", "duration = 0.9\nmin = 0.0");
    assert_invalid(&t, 1, "phase[1].min", Some("min = 0.0"), "> 0");
    let t = BASE.replace("duration = 0.9", "duration = 0.9\nmin = 1.0");
    assert_invalid(&t, 1, "phase[1].min", Some("min = 1.0"), "min <= duration <= max");
    let t = BASE.replace("duration = 1.0", "duration = 1.0\nmax = 0.8");
    assert_invalid(&t, 0, "phase[0].max", Some("max = 0.8"), "min <= duration <= max");
    // Explicit min/max are kept.
    let t = BASE.replace("duration = 0.9", "duration = 0.9\nmin = 0.5\nmax = 2.0");
    let plan = Plan::from_toml_str(&t).unwrap();
    assert_eq!(
        (plan.phases[1].min_duration, plan.phases[1].max_duration),
        (0.5, 2.0)
    );
    // Derived min <= 0: the error names `min` at the duration line.
    let t = BASE.replace("duration = 0.9", "duration = 0.15");
    assert_invalid(&t, 1, "phase[1].min", Some("duration = 0.15"), "default_margin");
    // ... and a smaller margin fixes it.
    let t = t.replace("step_height = 0.05", "default_margin = 0.1");
    let plan = Plan::from_toml_str(&t).unwrap();
    assert!((plan.phases[1].min_duration - 0.05).abs() < TOL);
    let t = BASE.replace("step_height = 0.05", "default_margin = -0.1");
    assert_invalid(&t, PLAN_LEVEL, "default_margin", Some("default_margin"), ">= 0");
}

#[test]
fn heights() {
    let t = BASE.replace("initial_com_height = 0.8", "initial_com_height = 0");
    assert_invalid(
        &t,
        PLAN_LEVEL,
        "initial_com_height",
        Some("initial_com_height"),
        "> 0",
    );
    let t = BASE.replace("initial_com_height = 0.8", "initial_com_height = -0.8");
    assert_invalid(
        &t,
        PLAN_LEVEL,
        "initial_com_height",
        Some("initial_com_height"),
        "> 0",
    );
    let t = BASE.replace("duration = 0.9", "duration = 0.9\ncom_height = 0.0");
    assert_invalid(&t, 1, "phase[1].com_height", Some("com_height = 0.0"), "> 0");
    let t = BASE.replace("step_height = 0.05", "step_height = -0.01");
    assert_invalid(&t, PLAN_LEVEL, "step_height", Some("step_height"), ">= 0");
    let t = BASE.replace("step_height = 0.05", "step_height = 0");
    assert_eq!(Plan::from_toml_str(&t).unwrap().step_height, 0.0);
    let t = BASE.replace("step_height = 0.05\n", "");
    assert_eq!(Plan::from_toml_str(&t).unwrap().step_height, 0.05);
    let t = BASE.replace("duration = 0.9", "duration = 0.9\ncom_height = 0.6");
    assert_eq!(Plan::from_toml_str(&t).unwrap().phases[1].com_height, Some(0.6));
}

#[test]
fn ratios() {
    // Sum != 1 (eq. 13): named at the last limb in contact.
    let t = replace_nth(BASE, "ratio = 0.5", "ratio = 0.4", 1);
    assert_invalid(
        &t,
        0,
        "phase[0].contacts.right_foot.ratio",
        Some("ratio = 0.4"),
        "sum to 1",
    );
    let t = replace_nth(BASE, "ratio = 0.5", "ratio = [0.5, 0.4, 0.5]", 1);
    assert_invalid(
        &t,
        0,
        "phase[0].contacts.right_foot.ratio",
        Some("ratio = [0.5, 0.4"),
        "α_y sums to 0.9",
    );
    let t = BASE.replace("ratio = 1.0", "ratio = 0.999");
    assert_invalid(
        &t,
        1,
        "phase[1].contacts.left_foot.ratio",
        Some("ratio = 0.999"),
        "eq. 13",
    );
    // Within the 1e-9 tolerance it is accepted.
    let t = BASE.replace("ratio = 1.0", "ratio = 0.9999999999");
    assert!(Plan::from_toml_str(&t).is_ok());
    // Out of [0, 1] even though the sum is 1.
    let t = replace_nth(
        replace_nth(BASE, "ratio = 0.5", "ratio = -0.5", 0).as_str(),
        "ratio = 0.5",
        "ratio = 1.5",
        0,
    );
    assert_invalid(
        &t,
        0,
        "phase[0].contacts.left_foot.ratio",
        Some("ratio = -0.5"),
        "outside [0, 1]",
    );
    let t = replace_nth(BASE, "ratio = 0.5", "ratio = [1.2, 0.5, 0.5]", 0);
    let t = replace_nth(&t, "ratio = 0.5", "ratio = [-0.2, 0.5, 0.5]", 0);
    assert_invalid(
        &t,
        0,
        "phase[0].contacts.left_foot.ratio",
        Some("ratio = [1.2"),
        "α_x = 1.2",
    );
    // Per-axis ratios are stored per axis; integers are accepted.
    let t = replace_nth(BASE, "ratio = 0.5", "ratio = [1, 0.25, 0.5]", 0);
    let t = replace_nth(&t, "ratio = 0.5", "ratio = [0, 0.75, 0.5]", 0);
    let plan = Plan::from_toml_str(&t).unwrap();
    assert_eq!(
        plan.phases[0].contacts[0].as_ref().unwrap().ratio,
        Vector3::new(1.0, 0.25, 0.5)
    );
    // Wrong shapes are parse errors.
    let t = BASE.replace("ratio = 1.0", "ratio = [1.0, 1.0]");
    assert_parse(&t, "ratio = [1.0, 1.0]", "exactly 3");
    let t = BASE.replace("ratio = 1.0", "ratio = \"all\"");
    assert_parse(&t, "ratio = \"all\"", "ratio");
    // Missing ratio.
    let t = BASE.replace("ratio = 1.0\n", "");
    let err = Plan::from_toml_str(&t).unwrap_err();
    // Reported at the `[phase.contacts.left_foot]` table of phase 1 (line 15).
    assert_eq!(
        err,
        PlanError::Parse {
            line: 15,
            message: "missing field `ratio`".to_string()
        }
    );
}

#[test]
fn phase_without_contact() {
    let t = format!("{BASE}\n[[phase]]\nduration = 1.0\n");
    let err = Plan::from_toml_str(&t).unwrap_err();
    let PlanError::Invalid {
        phase,
        line,
        field,
        message,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!((phase, field.as_str()), (2, "phase[2].contacts"));
    assert_eq!(line, BASE.lines().count() + 2);
    assert!(message.contains("no contact"), "{message}");
}

fn with_vertices(v: &str) -> String {
    BASE.replace(
        "position = [0.0, 0.1, 0.0]\nratio = 1.0",
        &format!("position = [0.0, 0.1, 0.0]\nratio = 1.0\nvertices = {v}"),
    )
}

#[test]
fn polygons() {
    let field = "phase[1].contacts.left_foot.vertices";
    let cases: &[(&str, &str)] = &[
        ("[[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]]", "area"), // collinear
        ("[[0.0, 0.0], [0.001, 0.0], [0.0, 0.001]]", "area"), // 5e-7 m²
        ("[[0.0, 0.0], [0.1, 0.0]]", "at least 3"),       // 2 vertices
        ("[]", "at least 3"),
        ("[[0.1, 0.0], [0.0, 0.0], [0.1, 0.1], [0.05, 0.02]]", "convex"), // reflex vertex
        ("[[0.0, 0.0], [0.2, 0.1], [0.2, 0.0], [0.0, 0.05]]", "convex"),  // bow tie
        ("[[0.0, 0.0], [0.1, 0.0], [0.1, 0.0], [0.0, 0.1]]", "convex"),   // repeated vertex
        (
            // pentagram: all turns the same way, winds twice
            "[[1.0, 0.0], [-0.809, 0.588], [0.309, -0.951], [0.309, 0.951], [-0.809, -0.588]]",
            "self-intersecting",
        ),
    ];
    for &(v, msg) in cases {
        let t = with_vertices(v);
        assert_invalid(&t, 1, field, Some("vertices = "), msg);
    }
    let nine: Vec<String> = (0..9)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 9.0;
            format!("[{}, {}]", 0.1 * a.cos(), 0.1 * a.sin())
        })
        .collect();
    let t = with_vertices(&format!("[{}]", nine.join(", ")));
    assert_invalid(
        &t,
        1,
        field,
        Some("vertices = "),
        &format!("at most {MAX_VERTICES}"),
    );
    // Eight is fine; clockwise input is stored counter-clockwise.
    let cw = "[[0.1, 0.05], [0.1, -0.05], [-0.1, -0.05], [-0.1, 0.05]]";
    let plan = Plan::from_toml_str(&with_vertices(cw)).unwrap();
    let c = plan.phases[1].contacts[0].as_ref().unwrap();
    let stored: Vec<[f64; 2]> = c.polygon().iter().map(|v| [v.x, v.y]).collect();
    assert_eq!(
        stored,
        vec![[-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05], [0.1, 0.05]]
    );
    // Limb defaults are checked where they are written.
    let t = BASE.replace(
        "step_height = 0.05",
        "step_height = 0.05\n[limbs.right_hand]\nvertices = [[0.0, 0.0], [0.1, 0.0]]",
    );
    assert_invalid(
        &t,
        PLAN_LEVEL,
        "limbs.right_hand.vertices",
        Some("vertices = [[0.0, 0.0], [0.1"),
        "at least 3",
    );
    // ... and used by contacts without their own polygon.
    let t = BASE.replace(
        "step_height = 0.05",
        "step_height = 0.05\n[limbs.left_foot]\nvertices = [[0.1, 0.0], [0.0, 0.1], [-0.1, 0.0]]",
    );
    let plan = Plan::from_toml_str(&t).unwrap();
    assert_eq!(plan.phases[1].contacts[0].as_ref().unwrap().n_vertices, 3);
    assert_eq!(plan.phases[1].contacts[1], None);
    assert_eq!(plan.phases[0].contacts[1].as_ref().unwrap().n_vertices, 4);
}

fn with_normal(n: &str) -> String {
    BASE.replace(
        "position = [0.0, 0.1, 0.0]\nratio = 1.0",
        &format!("position = [0.0, 0.1, 0.0]\nnormal = {n}\nratio = 1.0"),
    )
}

#[test]
fn normals() {
    let field = "phase[1].contacts.left_foot.normal";
    assert_invalid(
        &with_normal("[0.0, 0.0, 0.0]"),
        1,
        field,
        Some("normal = "),
        "non-zero",
    );
    assert_invalid(
        &with_normal("[0.0, 0.0, -1.0]"),
        1,
        field,
        Some("normal = "),
        "z > 0",
    );
    assert_invalid(
        &with_normal("[1.0, 0.0, 0.0]"),
        1,
        field,
        Some("normal = "),
        "vertical reaction force",
    );
    // Normalised; rotation z column = normal, x column = world x projected on the surface.
    let plan = Plan::from_toml_str(&with_normal("[0.0, 0.0, 2.0]")).unwrap();
    assert_eq!(plan.phases[1].contacts[0].as_ref().unwrap().normal, Vector3::z());
    let plan = Plan::from_toml_str(&with_normal("[0.3, 0.1, 1.0]")).unwrap();
    let c = plan.phases[1].contacts[0].as_ref().unwrap();
    let n = Vector3::new(0.3, 0.1, 1.0).normalize();
    assert!((c.normal - n).norm() < 1e-15);
    let r = c.rotation;
    assert!((r.column(2) - n).norm() < 1e-15);
    assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
    let x_proj = (Vector3::x() - n * n.x).normalize();
    assert!((r.column(0) - x_proj).norm() < 1e-12);
    // Normal nearly parallel to world x: fallback to world y.
    let plan = Plan::from_toml_str(&with_normal("[1.0, 0.0, 1e-9]")).unwrap();
    let r = plan.phases[1].contacts[0].as_ref().unwrap().rotation;
    assert!((r.column(0) - Vector3::y()).norm() < 1e-6);
    assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    // World vertex from eq. 4.
    let c = plan.phases[0].contacts[0].as_ref().unwrap();
    assert!((c.world_vertex(0).unwrap() - Vector3::new(0.12, 0.17, 0.0)).norm() < 1e-15);
    assert_eq!(c.world_vertex(4), None);
}

#[test]
fn contact_changes() {
    // {LF, RF} -> {LF} -> {RF}: not nested at phase 2.
    let t = format!(
        "{BASE}\n[[phase]]\nduration = 0.9\n[phase.contacts.right_foot]\nposition = [0.0, -0.1, 0.0]\nratio = 1.0\n"
    );
    let header = BASE.lines().count() + 2;
    let err = Plan::from_toml_str(&t).unwrap_err();
    let PlanError::Invalid {
        phase,
        line,
        field,
        message,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!((phase, line, field.as_str()), (2, header, "phase[2].contacts"));
    assert!(message.contains("common support"), "{message}");
    assert!(
        message.contains("{left_foot}") && message.contains("{right_foot}"),
        "{message}"
    );
    // A limb that stays in contact must not slide.
    let t = replace_nth(
        BASE,
        "position = [0.0, 0.1, 0.0]",
        "position = [0.01, 0.1, 0.0]",
        1,
    );
    assert_invalid(
        &t,
        1,
        "phase[1].contacts.left_foot.position",
        Some("position = [0.01"),
        "cannot slide",
    );
    // Nested both ways is fine: {LF,RF} -> {LF} -> {LF, RF moved}.
    let t = format!(
        "{BASE}\n[[phase]]\nduration = 0.35\n[phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 0.5\n\
         [phase.contacts.right_foot]\nposition = [0.25, -0.1, 0.0]\nratio = 0.5\n"
    );
    assert_eq!(Plan::from_toml_str(&t).unwrap().phases.len(), 3);
}

#[test]
fn schema_errors() {
    let t = BASE.replace("[phase.contacts.right_foot]", "[phase.contacts.left_knee]");
    assert_parse(&t, "left_knee", "unknown limb `left_knee`");
    let t = BASE.replace(
        "step_height = 0.05",
        "step_height = 0.05\n[limbs.tail]\nvertices = []",
    );
    assert_parse(&t, "[limbs.tail]", "unknown limb `tail`");
    let t = BASE.replace("duration = 0.9", "durration = 0.9");
    assert_parse(&t, "durration", "unknown field `durration`");
    let t = BASE.replace("step_height = 0.05", "step_hieght = 0.05");
    assert_parse(&t, "step_hieght", "unknown field `step_hieght`");
    let t = replace_nth(BASE, "ratio = 0.5", "ratio = 0.5\nforce = 1.0", 0);
    assert_parse(&t, "force = 1.0", "unknown field `force`");
    let t = BASE.replace("duration = 0.9", "duration = \"long\"");
    assert_parse(&t, "duration = \"long\"", "invalid type");
    let t = BASE.replace("position = [0.0, -0.1, 0.0]", "position = [0.0, -0.1]");
    assert_parse(&t, "position = [0.0, -0.1]", "length");
    let t = BASE.replace("duration = 0.9", "duration = 0.9\nduration = 0.77");
    assert_parse(&t, "duration = 0.77", "duplicate");
    let t = BASE.replace("initial_com_height = 0.8\n", "");
    let err = Plan::from_toml_str(&t).unwrap_err();
    assert!(
        matches!(&err, PlanError::Parse { message, .. } if message.contains("initial_com_height")),
        "{err:?}"
    );
    let t = BASE.replace("duration = 0.9", "duration = 0.9 ]");
    assert_parse(&t, "duration = 0.9 ]", "");
}

#[test]
fn code_built_plans_are_validated() {
    let mut plan = Plan::from_toml_str(BASE).unwrap();
    assert!(plan.validate().is_ok());
    // Clockwise polygon built in code.
    let mut bad = plan.clone();
    let c = bad.phases[1].contacts[0].as_mut().unwrap();
    c.vertices[..4].reverse();
    let err = bad.validate().unwrap_err();
    assert!(
        matches!(&err, PlanError::Invalid { phase: 1, line: 13, field, message }
            if field == "phase[1].contacts.left_foot.vertices" && message.contains("clockwise")),
        "{err:?}"
    );
    // Rotation inconsistent with the normal.
    let mut bad = plan.clone();
    bad.phases[0].contacts[1].as_mut().unwrap().rotation =
        Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    let err = bad.validate().unwrap_err();
    assert!(
        matches!(&err, PlanError::Invalid { phase: 0, line: 4, field, .. } if field == "phase[0].contacts.right_foot.rotation"),
        "{err:?}"
    );
    // Non-unit normal.
    let mut bad = plan.clone();
    bad.phases[0].contacts[1].as_mut().unwrap().normal = Vector3::new(0.0, 0.0, 2.0);
    assert!(
        matches!(bad.validate(), Err(PlanError::Invalid { field, .. }) if field == "phase[0].contacts.right_foot.normal")
    );
    // n_vertices out of range.
    let mut bad = plan.clone();
    bad.phases[0].contacts[1].as_mut().unwrap().n_vertices = MAX_VERTICES + 1;
    assert!(
        matches!(bad.validate(), Err(PlanError::Invalid { field, .. }) if field == "phase[0].contacts.right_foot.vertices")
    );
    // Contact::new builds a consistent contact.
    let sq = [
        Vector2::new(0.1, 0.1),
        Vector2::new(0.1, -0.1),
        Vector2::new(-0.1, -0.1),
        Vector2::new(-0.1, 0.1),
    ];
    let c = Contact::new(
        Vector3::new(0.0, 0.1, 0.0),
        Vector3::new(0.0, 0.0, 3.0),
        &sq,
        Vector3::repeat(1.0),
    )
    .unwrap();
    assert_eq!(c.normal, Vector3::z());
    assert_eq!(
        c.polygon()[0],
        Vector2::new(-0.1, 0.1),
        "reversed to counter-clockwise"
    );
    assert!(Contact::new(Vector3::zeros(), Vector3::zeros(), &sq, Vector3::zeros()).is_none());
    plan.phases[1].contacts[0] = Some(c);
    assert!(plan.validate().is_ok());
    // Empty code-built plan.
    let empty = Plan {
        phases: vec![],
        initial_com_height: 0.8,
        step_height: 0.05,
    };
    assert!(matches!(
        empty.validate(),
        Err(PlanError::Invalid {
            phase: PLAN_LEVEL,
            line: 0,
            ..
        })
    ));
}

// ------------------------------------------------------------------------------------
// Fuzz-ish robustness

#[test]
fn mutated_default_plan_never_panics() {
    let base: Vec<&str> = DEFAULT_PLAN_TOML.lines().collect();
    let mut rng = common::rng(0x5eed_1234);
    let (mut ok, mut parse, mut invalid) = (0, 0, 0);
    for case in 0..200 {
        let mut lines: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        for _ in 0..1 + rng.usize(..3) {
            let i = rng.usize(..lines.len());
            match rng.usize(..4) {
                0 => {
                    lines.remove(i);
                }
                1 => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                2 => {
                    let k = rng.usize(..lines.len());
                    lines.swap(i, k);
                }
                _ => {
                    // Flip one digit.
                    let l = &lines[i];
                    if let Some(p) = l.find(|c: char| c.is_ascii_digit()) {
                        let d = (rng.usize(..10) as u8 + b'0') as char;
                        let mut s = l.clone();
                        s.replace_range(p..p + 1, &d.to_string());
                        lines[i] = s;
                    }
                }
            }
        }
        let text = lines.join("\n");
        let n_lines = lines.len();
        match Plan::from_toml_str(&text) {
            Ok(plan) => {
                ok += 1;
                assert!(plan.validate().is_ok(), "case {case}");
                let tl = Timeline::nominal(&plan);
                let mut hint = 0;
                let s = multicontact_com::generator::sampler::sample(&plan, &tl, 5.0, &mut hint);
                for axis in 0..3 {
                    let sum: f64 = (0..LIMB_COUNT).map(|i| s.alpha[i][axis]).sum();
                    assert!((sum - 1.0).abs() < 1e-9, "case {case}");
                }
            }
            Err(PlanError::Parse { line, .. }) => {
                parse += 1;
                assert!(line <= n_lines + 1, "case {case}: line {line} of {n_lines}");
            }
            Err(PlanError::Invalid { line, phase, .. }) => {
                invalid += 1;
                assert!(
                    line >= 1 && line <= n_lines,
                    "case {case}: line {line} of {n_lines}"
                );
                assert!(phase == PLAN_LEVEL || phase < 60, "case {case}");
            }
        }
    }
    assert!(
        ok > 0 && parse > 0 && invalid > 0,
        "ok {ok}, parse {parse}, invalid {invalid}"
    );
}
