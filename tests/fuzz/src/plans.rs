//! Target `plan`: [`Plan::from_toml_str`] on arbitrary text, or on structured edits of the
//! seed plans; every plan that validates builds a [`Generator`] and runs a few hundred
//! cycles with finite outputs and the CoM near the plan's supports.

use crate::findings::{self, violated, Finding};
use crate::input::Input;
use multicontact_com::generator::limb::Limb;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::{Plan, PlanError, DEFAULT_PLAN_TOML, PLAN_LEVEL};
use multicontact_com::generator::{Generator, Output, StepInput};
use std::borrow::Cow;
use std::sync::atomic::AtomicU64;

/// Longest error message accepted \[bytes\] (see [`crate::host::MAX_MESSAGE_BYTES`]).
pub const MAX_ERROR_BYTES: usize = crate::host::MAX_MESSAGE_BYTES;

/// Control cycles run on every accepted plan (2 s at the default 5 ms).
pub const CYCLES: usize = 400;

/// Farthest the CoM may be from the box around the plan's contacts \[m\]: the CoM of a
/// walking robot stays within a step length of its supports (`MAX_STEP_LENGTH` = 1.5 m).
pub const COM_REACH: f64 = 3.0;

/// Small plans to start from: standing, a biped walk with the optional fields, hands on
/// slopes with own polygons and per-axis ratios, a quadruped trot.
pub const SEED_PLANS: [&str; 4] = [
    "initial_com_height = 0.8
[[phase]]
duration = 2.0
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5
",
    "initial_com_height = 0.8
step_height = 0.05
default_margin = 0.2
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5
[[phase]]
duration = 0.6
com_height = 0.75
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 1.0
[[phase]]
duration = 0.3
min = 0.1
max = 0.5
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.25, -0.1, 0.02]
ratio = 0.5
[[phase]]
duration = 1.0
[phase.contacts.right_foot]
position = [0.25, -0.1, 0.02]
ratio = 1.0
",
    "initial_com_height = 0.8
[limbs.left_hand]
vertices = [[0.05, 0.0], [-0.03, 0.04], [-0.03, -0.04]]
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5
[[phase]]
duration = 0.8
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = [0.4, 0.4, 0.4]
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = [0.4, 0.4, 0.4]
[phase.contacts.left_hand]
position = [0.4, 0.3, 0.9]
normal = [-0.3, 0.0, 1.0]
ratio = [0.2, 0.2, 0.2]
vertices = [[0.06, 0.0], [-0.03, 0.05], [-0.03, -0.05]]
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.0, 0.1, 0.0]
ratio = 0.5
[phase.contacts.right_foot]
position = [0.0, -0.1, 0.0]
ratio = 0.5
",
    "initial_com_height = 0.6
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.3, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_foot]
position = [0.3, -0.15, 0.0]
ratio = 0.25
[phase.contacts.left_hand]
position = [-0.3, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_hand]
position = [-0.3, -0.15, 0.0]
ratio = 0.25
[[phase]]
duration = 0.4
[phase.contacts.left_foot]
position = [0.3, 0.15, 0.0]
ratio = 0.5
[phase.contacts.right_hand]
position = [-0.3, -0.15, 0.0]
ratio = 0.5
[[phase]]
duration = 0.5
[phase.contacts.left_foot]
position = [0.3, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_foot]
position = [0.45, -0.15, 0.0]
ratio = 0.25
[phase.contacts.left_hand]
position = [-0.15, 0.15, 0.0]
ratio = 0.25
[phase.contacts.right_hand]
position = [-0.3, -0.15, 0.0]
ratio = 0.25
",
];

/// The plan a structured input starts from: the seed plans, then the bundled default plan.
pub fn base_plan(k: usize) -> &'static str {
    SEED_PLANS.get(k).copied().unwrap_or(DEFAULT_PLAN_TOML)
}

/// Lines inserted by the structured edits.
const LINES: [&str; 22] = [
    "[[phase]]",
    "duration = 0.3",
    "min = 0.1",
    "max = 0.6",
    "com_height = 0.7",
    "[phase.contacts.left_foot]",
    "[phase.contacts.right_foot]",
    "[phase.contacts.left_hand]",
    "[phase.contacts.right_hand]",
    "position = [0.0, 0.1, 0.0]",
    "position = [0.3, -0.1, 0.05]",
    "ratio = 0.5",
    "ratio = 1.0",
    "ratio = [0.5, 0.25, 0.5]",
    "normal = [0.2, 0.0, 1.0]",
    "vertices = [[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]]",
    "[limbs.right_foot]",
    "initial_com_height = 0.8",
    "step_height = 0.1",
    "default_margin = 0.05",
    "[phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 1.0",
    "[[phase]]\nduration = 0.5\n[phase.contacts.left_foot]\nposition = [0.0, 0.1, 0.0]\nratio = 0.5\n[phase.contacts.right_foot]\nposition = [0.0, -0.1, 0.0]\nratio = 0.5",
];

/// Values written over a number or a whole right-hand side.
const VALUES: [&str; 30] = [
    "0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "1e-9",
    "1e-300",
    "1e300",
    "1e309",
    "nan",
    "inf",
    "-inf",
    "0.005",
    "3600",
    "3600.0000001",
    "1000",
    "1000.1",
    "100",
    "1.5",
    "1.50001",
    "2",
    "0.2",
    "9007199254740993",
    "[]",
    "[0.0]",
    "[1, 2, 3, 4]",
    "\"x\"",
    "true",
    "{}",
    "[[0.1, 0.0], [0.0, 0.1], [-0.1, 0.0]]",
];

/// Replace the `k`-th number of `line` by `v`.
fn replace_number(line: &str, k: usize, v: &str) -> Option<String> {
    let b = line.as_bytes();
    let mut starts = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start_of_number = (c.is_ascii_digit() || c == b'-' || c == b'+' || c == b'.')
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.'));
        if start_of_number {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || matches!(b[i], b'.' | b'-' | b'+' | b'_')) {
                i += 1;
            }
            starts.push((s, i));
        } else {
            i += 1;
        }
    }
    if starts.is_empty() {
        return None;
    }
    let (s, e) = starts[k % starts.len()];
    Some(format!("{}{v}{}", &line[..s], &line[e..]))
}

/// Structured edits of a base plan (byte 0: which base, then up to 32 edits of 3-4 bytes).
pub fn edited(inp: &mut Input<'_>) -> String {
    let base = base_plan(inp.below(SEED_PLANS.len() + 1));
    let mut lines: Vec<String> = base.lines().map(str::to_string).collect();
    for _ in 0..32 {
        if inp.is_empty() || lines.is_empty() {
            break;
        }
        let at = inp.below(lines.len());
        match inp.byte() % 8 {
            0 | 1 => {
                let k = inp.below(8);
                let v = VALUES[inp.below(VALUES.len())];
                if let Some(l) = replace_number(&lines[at], k, v) {
                    lines[at] = l;
                }
            }
            2 => {
                let v = VALUES[inp.below(VALUES.len())];
                if let Some(eq) = lines[at].find('=') {
                    lines[at] = format!("{}= {v}", &lines[at][..eq]);
                }
            }
            3 => {
                lines.remove(at);
            }
            4 => {
                let l = lines[at].clone();
                let to = inp.below(lines.len() + 1);
                lines.insert(to, l);
            }
            5 => {
                let to = inp.below(lines.len());
                lines.swap(at, to);
            }
            6 => lines.insert(at, LINES[inp.below(LINES.len())].to_string()),
            _ => {
                // Repeat a block of lines (more phases), up to 64 times.
                let n = 1 + inp.below(12);
                let times = 1 + inp.below(64);
                let block: Vec<String> = lines[at..(at + n).min(lines.len())].to_vec();
                for _ in 0..times {
                    lines.extend(block.iter().cloned());
                }
            }
        }
    }
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

/// Map the `k`-th number of `line` through `f` (shortest round-trip form).
fn map_number(line: &str, k: usize, f: impl Fn(f64) -> f64) -> Option<String> {
    let mut nums = Vec::new();
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+')) {
                i += 1;
            }
            nums.push((s, i));
        } else {
            i += 1;
        }
    }
    let (s, e) = *nums.get(k % nums.len().max(1))?;
    let v: f64 = line[s..e].parse().ok()?;
    Some(format!("{}{:?}{}", &line[..s], f(v), &line[e..]))
}

/// Gentle edits of a base plan that mostly keep it valid (byte 0: which base, then up to 32
/// edits): durations, heights, positions, normals and polygons scaled or shifted a little,
/// phases repeated. They reach the generator with unusual but accepted plans (short or long
/// phases, steps near the length limits, tilted contacts, many phases).
pub fn gentle(inp: &mut Input<'_>) -> String {
    const SCALE: [f64; 10] = [0.5, 0.9, 0.99, 1.01, 1.1, 2.0, 0.1, 10.0, 0.001, 3.0];
    const SHIFT: [f64; 8] = [0.05, -0.05, 0.3, -0.3, 0.7, -0.7, 1.4, -1.4];
    let base = base_plan(inp.below(SEED_PLANS.len() + 1));
    let mut lines: Vec<String> = base.lines().map(str::to_string).collect();
    let editable: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            lines[i].contains('=') && !lines[i].trim_start().starts_with('#') && !lines[i].contains("ratio")
        })
        .collect();
    if editable.is_empty() {
        return base.to_string();
    }
    for _ in 0..32 {
        if inp.is_empty() {
            break;
        }
        let at = editable[inp.below(editable.len())];
        let k = inp.below(8);
        let op = inp.byte();
        let edited = match op % 4 {
            0 | 1 => {
                let c = SCALE[inp.below(SCALE.len())];
                map_number(&lines[at], k, |v| v * c)
            }
            2 => {
                let d = SHIFT[inp.below(SHIFT.len())];
                map_number(&lines[at], k, |v| v + d)
            }
            _ => {
                // Repeat the phases from a `[[phase]]` header on (more phases, same shape).
                let from = (0..=at)
                    .rev()
                    .find(|&i| lines[i].starts_with("[[phase]]"))
                    .unwrap_or(at);
                let to = (from + 1..lines.len())
                    .find(|&i| lines[i].starts_with("[[phase]]"))
                    .unwrap_or(lines.len());
                let block: Vec<String> = lines[from..to].to_vec();
                for _ in 0..1 + inp.below(16) {
                    lines.extend(block.iter().cloned());
                }
                None
            }
        };
        if let Some(l) = edited {
            // Every identical line changes with it: a limb in contact over consecutive
            // phases keeps its position, so its `position` lines move together.
            let old = lines[at].clone();
            for line in lines.iter_mut().filter(|x| **x == old) {
                line.clone_from(&l);
            }
        }
    }
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

/// The plan text of an input: structured edits when it starts with 0xFF, gentle edits with
/// 0xFE (neither is the first byte of UTF-8 text), else the bytes as text.
pub fn text_of(data: &[u8]) -> Cow<'_, str> {
    match data.split_first() {
        Some((0xFF, rest)) => Cow::Owned(edited(&mut Input::new(rest))),
        Some((0xFE, rest)) => Cow::Owned(gentle(&mut Input::new(rest))),
        _ => String::from_utf8_lossy(data),
    }
}

/// Plans accepted by `Plan::from_toml_str`.
pub static ACCEPTED: AtomicU64 = AtomicU64::new(0);
/// Accepted plans a generator was built from (and run).
pub static RUN: AtomicU64 = AtomicU64::new(0);

fn report() -> String {
    format!(
        "plan: {} plans accepted, {} of them built a generator and ran {CYCLES} cycles",
        findings::get(&ACCEPTED),
        findings::get(&RUN)
    )
}

/// The fuzz target.
pub fn run(data: &[u8]) {
    findings::report_at_exit(report);
    check_plan_text(&text_of(data));
}

/// Parse, validate and (when accepted) run `text`; panics on a broken invariant.
pub fn check_plan_text(text: &str) {
    match Plan::from_toml_str(text) {
        Err(e) => check_error(&e, text),
        Ok(plan) => {
            findings::count(&ACCEPTED);
            if let Err(e) = plan.validate() {
                panic!("a parsed plan fails Plan::validate: {e}");
            }
            run_generator(plan, text.len() % 2 == 1);
        }
    }
}

/// An error names a line of the text and stays short.
pub fn check_error(e: &PlanError, text: &str) {
    let msg = e.to_string();
    let lines = text.lines().count() + 1;
    let head: String = msg.chars().take(300).collect();
    if msg.len() > MAX_ERROR_BYTES {
        violated(
            Finding::LongMessage,
            &format!(
                "plan error of {} bytes for {} bytes of text: {head} …",
                msg.len(),
                text.len()
            ),
        );
    }
    crate::host::check_numbers(&msg);
    match e {
        PlanError::Parse { line, .. } => assert!(*line <= lines, "line {line} of {lines}: {head}"),
        PlanError::Invalid {
            phase, line, field, ..
        } => {
            // Issue 11 §3: the plan-level placeholder phase (usize::MAX) is never printed.
            let named = msg.starts_with(&format!("plan phase {phase}"));
            assert_eq!(named, *phase != PLAN_LEVEL, "phase {phase} in: {head}");
            assert!(*line <= lines, "line {line} of {lines}: {head}");
            assert!(!field.is_empty(), "no field named: {head}");
            assert!(*phase == PLAN_LEVEL || *phase < 10_001, "phase {phase}: {head}");
        }
    }
}

/// The box around every contact of the plan \[m\]: (min, max) per axis.
fn contact_box(plan: &Plan) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for ph in &plan.phases {
        for c in ph.contacts.iter().flatten() {
            for k in 0..3 {
                lo[k] = lo[k].min(c.position[k]);
                hi[k] = hi[k].max(c.position[k]);
            }
        }
    }
    (lo, hi)
}

fn output_finite(o: &Output) -> Option<&'static str> {
    let vecs = [
        ("com", o.com),
        ("com_vel", o.com_vel),
        ("com_acc", o.com_acc),
        ("zmp", o.zmp),
        ("planned_zmp", o.planned_zmp),
        ("feasible_zmp", o.feasible_zmp),
    ];
    for (name, v) in vecs {
        if !v.iter().all(|x| x.is_finite()) {
            return Some(name);
        }
    }
    if !(o.time.is_finite() && o.phase_time_left.is_finite() && o.timing_shift.is_finite()) {
        return Some("time/phase_time_left/timing_shift");
    }
    if !o
        .omega
        .iter()
        .chain(o.long_term.iter().flatten())
        .all(|x| x.is_finite())
    {
        return Some("omega/long_term");
    }
    for l in &o.limbs {
        let w = &l.wrench;
        if !l
            .position
            .iter()
            .chain(l.velocity.iter())
            .chain(l.ratio.iter())
            .chain(w.force.iter())
            .chain(w.moment.iter())
            .all(|x| x.is_finite())
        {
            return Some("limbs");
        }
    }
    None
}

/// Build the generator of an accepted plan and run [`CYCLES`] cycles, with the contacts as
/// planned or (`sensing`) with each limb's own reference wrench fed back as measured.
pub fn run_generator(plan: Plan, sensing: bool) {
    let (lo, hi) = contact_box(&plan);
    let z_top = hi[2].max(plan.initial_com_height).max(
        plan.phases
            .iter()
            .filter_map(|p| p.com_height)
            .fold(f64::NEG_INFINITY, f64::max),
    );
    let mut g = match Generator::new(Params::default(), plan) {
        Ok(g) => g,
        Err(e) => {
            let msg = e.to_string();
            if msg.len() > MAX_ERROR_BYTES {
                violated(
                    Finding::LongMessage,
                    &format!("generator error of {} bytes", msg.len()),
                );
            }
            crate::host::check_numbers(&msg);
            return;
        }
    };
    findings::count(&RUN);
    let mut input = StepInput {
        contact_sensing: sensing,
        ..StepInput::default()
    };
    for k in 0..CYCLES {
        let o = match g.step(&input) {
            Ok(o) => *o,
            Err(e) => {
                // Only a pulling reference wrench can be refused (issue 11 §1 makes that
                // "not in contact"); the refusal must still be a short message.
                assert!(sensing, "cycle {k} refused the default input: {e}");
                assert!(e.to_string().len() <= MAX_ERROR_BYTES);
                return;
            }
        };
        if let Some(what) = output_finite(&o) {
            panic!("cycle {k}: non-finite output `{what}`: {o:?}");
        }
        for a in 0..3 {
            let (l, h) = if a == 2 { (lo[2], z_top) } else { (lo[a], hi[a]) };
            assert!(
                o.com[a] >= l - COM_REACH && o.com[a] <= h + COM_REACH,
                "cycle {k}: CoM[{a}] = {} outside the contacts' box [{l}, {h}] ± {COM_REACH} m",
                o.com[a]
            );
        }
        if sensing {
            for l in Limb::ALL {
                let i = l.index();
                input.wrench[i] = o.limbs[i].wrench;
            }
        }
    }
}
