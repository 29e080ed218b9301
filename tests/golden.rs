//! Golden outputs: the generator's behaviour pinned bit for bit, so that a refactoring
//! (issue 9: no behaviour change) can prove it changed nothing.
//!
//! Every output of every cycle of several runs of the bundled default plan through
//! `Generator::step` (contacts as planned, an ideal plant, landings early and late, no
//! contact forces at all, online modifications with σ ≠ 0 and a replan), and a serialized
//! FMU state at t = 5 s through the C API, are hashed (FNV-1a over the IEEE bits of a fixed
//! list of fields, per chunk of cycles) and compared with `tests/golden/*.txt`.
//!
//! A deliberate behaviour change regenerates the files with
//! `GOLDEN_BLESS=1 cargo test --release --test golden` and says why in its commit.

mod common;
mod fmu_support;

use common::*;
use fmu_support::{Fmu, Slave};
use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::{Plan, DEFAULT_PLAN_TOML};
use multicontact_com::generator::{Generator, Modification, Output, StepInput};
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Cycles per hash line: a mismatch is located to within this many cycles.
const CHUNK: usize = 20;

struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.word(x.to_bits());
    }
    fn v(&mut self, x: &Vector3<f64>) {
        x.iter().for_each(|&c| self.f(c));
    }
}

/// Every field of one output, in a fixed order independent of the struct's layout.
fn hash_output(h: &mut Fnv, o: &Output) {
    h.f(o.time);
    h.word(o.cycle);
    h.v(&o.com);
    h.v(&o.com_vel);
    h.v(&o.com_acc);
    h.v(&o.zmp);
    h.v(&o.planned_zmp);
    for a in 0..2 {
        h.f(o.long_term[a][0]);
        h.f(o.long_term[a][1]);
        h.f(o.omega[a]);
    }
    h.word(o.phase as u64);
    h.f(o.phase_start);
    h.f(o.phase_time_left);
    h.f(o.timing_shift);
    h.word(u64::from(o.missed_contacts));
    h.word(qp_code(o) as u32 as u64);
    h.word(o.qp_fallbacks);
    h.v(&o.feasible_zmp);
    for l in &o.limbs {
        h.word(u64::from(l.in_contact));
        h.word(u64::from(l.contact_detected));
        h.v(&l.position);
        h.v(&l.velocity);
        h.v(&l.ratio);
        h.v(&l.wrench.force);
        h.v(&l.wrench.moment);
    }
}

fn qp_code(o: &Output) -> i32 {
    multicontact_com::fmi::qp_status_code(&o.qp_status)
}

fn golden_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
        .join(name)
}

/// Compare `text` with the golden file `name` (or write it with `GOLDEN_BLESS=1`), naming
/// the first line that differs.
fn check(name: &str, text: &str) {
    let path = golden_path(name);
    if std::env::var_os("GOLDEN_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (record with GOLDEN_BLESS=1)", path.display()));
    for (k, (a, b)) in want.lines().zip(text.lines()).enumerate() {
        assert_eq!(a, b, "{name}: first difference at line {}", k + 1);
    }
    assert_eq!(want.lines().count(), text.lines().count(), "{name}: line count");
}

/// One run: hash lines `run chunk hash` over every output from t = 0 on.
fn record(out: &mut String, run: &str, outputs: &[Output]) {
    for (k, chunk) in outputs.chunks(CHUNK).enumerate() {
        let mut h = Fnv::new();
        chunk.iter().for_each(|o| hash_output(&mut h, o));
        writeln!(out, "{run} {k} {:016x}", h.0).unwrap();
    }
}

fn default_plan() -> Plan {
    Plan::from_toml_str(DEFAULT_PLAN_TOML).unwrap()
}

/// Run to the end of the plan (+1 s) with `input(gen)` before every cycle.
fn run_with(mut gen: Generator, mut input: impl FnMut(&mut Generator) -> StepInput) -> Vec<Output> {
    let mut out = vec![*gen.output()];
    loop {
        let end = gen.plan_origin() + gen.timeline().plan_end() + 1.0;
        if gen.time() >= end {
            break;
        }
        let i = input(&mut gen);
        out.push(*gen.step(&i).expect("golden runs use valid inputs"));
    }
    out
}

fn fresh() -> Generator {
    Generator::new(Params::default(), default_plan()).unwrap()
}

#[test]
fn core_outputs_are_unchanged() {
    let mut text = String::new();
    // Contacts exactly as planned (sensing off).
    record(&mut text, "planned", &run_with(fresh(), |_| StepInput::default()));
    // An ideal plant: the measured wrench is the reference wrench of the last cycle.
    let ideal = run_with(fresh(), |g| {
        let mut i = StepInput {
            contact_sensing: true,
            ..StepInput::default()
        };
        for (w, l) in i.wrench.iter_mut().zip(g.output().limbs.iter()) {
            *w = l.wrench;
        }
        i
    });
    record(&mut text, "ideal", &ideal);
    // Every landing 0.05 s early / 0.1 s late (Fig. 8 b, c).
    for (name, dt) in [("early", -0.05), ("late", 0.1)] {
        let out = run_with(fresh(), |g| {
            scripted_input(g, |_, j, t_in| t_in >= g_duration(g, j) + dt - 1e-9)
        });
        record(&mut text, name, &out);
    }
    // No contact forces at all: every landing missed, the QP runs.
    let none = run_with(fresh(), |_| StepInput {
        contact_sensing: true,
        ..StepInput::default()
    });
    assert!(
        none.iter().any(|o| qp_code(o) == 1),
        "the QP must run in this run"
    );
    record(&mut text, "no_contact", &none);
    // Online changes: landing offset, duration changes, height offset, σ ≠ 0, replan.
    let mut replanned = false;
    let online = run_with(fresh(), |g| {
        let t = g.time();
        if (t - 5.0).abs() < 1e-9 {
            let mut p = g.params().clone();
            p.sigma = [1.5, -2.0];
            p.friction = 0.6;
            g.set_params(p).unwrap();
        }
        if !replanned && t >= 9.0 - 1e-9 && g.output().limbs[0].in_contact && g.output().limbs[1].in_contact {
            let o = *g.output();
            let (l, r) = (
                o.limbs[Limb::LeftFoot.index()].position,
                o.limbs[Limb::RightFoot.index()].position,
            );
            let toml = format!(
                "initial_com_height = 0.7\n\
                 [[phase]]\nduration = 0.4\n[phase.contacts.left_foot]\nposition = [{lx}, {ly}, {lz}]\nratio = 0.5\n[phase.contacts.right_foot]\nposition = [{rx}, {ry}, {rz}]\nratio = 0.5\n\
                 [[phase]]\nduration = 0.8\n[phase.contacts.left_foot]\nposition = [{lx}, {ly}, {lz}]\nratio = 1\n\
                 [[phase]]\nduration = 3.0\ncom_height = 0.75\n[phase.contacts.left_foot]\nposition = [{lx}, {ly}, {lz}]\nratio = 0.5\n[phase.contacts.right_foot]\nposition = [{rx2}, {ry}, {lz}]\nratio = 0.5\n",
                lx = l.x, ly = l.y, lz = l.z, rx = r.x, ry = r.y, rz = r.z, rx2 = l.x + 0.1
            );
            g.replan(Plan::from_toml_str(&toml).unwrap()).unwrap();
            replanned = true;
        }
        let mut m = Modification::default();
        if t >= 2.0 {
            m.next_landing_offset = Vector3::new(0.03, -0.02, 0.0);
        }
        if t >= 3.0 {
            m.next_duration_change = 0.1;
        }
        if t >= 3.7 {
            m.current_duration_change = -0.05;
        }
        if t >= 4.0 {
            m.com_height_offset = -0.05;
        }
        StepInput {
            modification: m,
            ..StepInput::default()
        }
    });
    assert!(replanned);
    record(&mut text, "online", &online);
    check("core.txt", &text);
}

/// Nominal duration of phase `j` of the working plan.
fn g_duration(g: &Generator, j: usize) -> f64 {
    g.plan().phases[j].duration
}

#[test]
fn fmu_state_at_5_s_is_unchanged() {
    let fmu = Fmu::get();
    let mut text = String::new();
    for (name, sensing) in [("planned", false), ("no_contact", true)] {
        let mut s = Slave::new(fmu, name, false);
        assert_eq!(s.set_bool("contactSensing", sensing), fmu_support::OK);
        s.init(0.0);
        for _ in 0..1000 {
            assert_eq!(s.step(0.005), fmu_support::OK);
        }
        let mut st = std::ptr::null_mut();
        assert_eq!(s.get_state(&mut st), fmu_support::OK);
        let bytes = s.serialize(st);
        s.free_state(&mut st);
        // Every byte (no wall-clock time is part of a state since format version 3).
        let mut h = Fnv::new();
        for b in &bytes {
            h.word(u64::from(*b));
        }
        writeln!(text, "{name} {} {:016x}", bytes.len(), h.0).unwrap();
        let mut h = Fnv::new();
        for v in s.snapshot() {
            h.word(v);
        }
        writeln!(text, "{name} outputs {:016x}", h.0).unwrap();
    }
    let _ = LIMB_COUNT;
    check("fmu_state.txt", &text);
}
