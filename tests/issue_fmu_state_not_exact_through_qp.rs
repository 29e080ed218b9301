//! Regression (issue 10): an FMU state serialized while the feasible-ZMP QP was active and
//! restored in a fresh instance continued with 14 outputs off by up to 1.1e-6 (the clarabel
//! solvers were rebuilt on restore and answered differently from ones updated in place), and
//! two identical runs serialized different bytes (the wall-clock compute time was part of
//! the state). Now the warm start of the force distribution is part of the state, the
//! fallback is a fresh solve, and no wall-clock value is in it.

mod fmu_support;
use fmu_support::{Fmu, Slave, OK};
use std::io::Write;

const H: f64 = 0.005;

/// Sensing on, no contact forces: every landing is missed and the QP runs often.
fn started(name: &str) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, false);
    s.init(0.0);
    s
}

/// Step until a cycle in which the QP was solved (qpStatus = 1), after `t_min`; returns the
/// time, summed as the host sums it (so that a restored instance's communication points
/// match).
fn step_to_a_qp_cycle(s: &mut Slave, t_min: f64) -> f64 {
    let mut t = 0.0;
    loop {
        assert_eq!(s.step(H), OK);
        t += H;
        let (st, q) = s.get_int("qpStatus");
        assert_eq!(st, OK);
        if t >= t_min && q == 1 {
            return t;
        }
        assert!(t < 30.0, "no QP cycle found");
    }
}

/// Outputs (all but the wall-clock ones) of `n` further steps, and how many of them ran the QP.
fn run(s: &mut Slave, n: usize) -> (Vec<Vec<u64>>, usize) {
    let mut out = Vec::with_capacity(n);
    let mut qp = 0;
    for _ in 0..n {
        assert_eq!(s.step(H), OK);
        out.push(s.snapshot());
        qp += (s.get_int("qpStatus").1 == 1) as usize;
    }
    (out, qp)
}

fn state_bytes(s: &mut Slave) -> Vec<u8> {
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let bytes = s.serialize(st);
    assert_eq!(s.free_state(&mut st), OK);
    bytes
}

/// A fresh instance restored from `bytes`, taken at time `t`.
fn restored(name: &str, bytes: &[u8], t: f64) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, false);
    s.time = t;
    let (st, mut state) = s.deserialize(bytes);
    assert_eq!(st, OK, "{:?}", s.logs());
    assert_eq!(s.set_state(state), OK, "{:?}", s.logs());
    assert_eq!(s.free_state(&mut state), OK);
    s
}

#[test]
fn a_state_taken_in_a_qp_cycle_continues_bit_identically_in_a_fresh_instance() {
    let mut a = started("a");
    let t = step_to_a_qp_cycle(&mut a, 5.0);
    let bytes = state_bytes(&mut a);
    let (want, qp) = run(&mut a, 600);
    assert!(
        qp > 50,
        "the QP must keep running after the restore point: {qp} QP cycles"
    );
    let mut b = restored("b", &bytes, t);
    let (got, _) = run(&mut b, 600);
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(
            g,
            w,
            "output differs {} s after the restore at {t} s",
            (k + 1) as f64 * H
        );
    }
}

#[test]
fn two_identical_runs_serialize_identical_bytes() {
    let (mut a, mut b) = (started("a"), started("b"));
    let t = step_to_a_qp_cycle(&mut a, 4.0);
    for _ in 0..(t / H).round() as usize {
        assert_eq!(b.step(H), OK);
    }
    assert_eq!(state_bytes(&mut a), state_bytes(&mut b));
}

/// The child of [`a_state_restored_in_another_process_continues_bit_identically`]: restores
/// the state in `MCC_STATE_IN`, runs on and writes the outputs to `MCC_OUTPUTS_OUT`.
fn child(state: &str, out: &str, t: f64) {
    let bytes = std::fs::read(state).unwrap();
    let mut s = restored("child", &bytes, t);
    let (got, _) = run(&mut s, 400);
    let mut f = std::fs::File::create(out).unwrap();
    for row in got {
        writeln!(
            f,
            "{}",
            row.iter().map(|v| format!("{v:x}")).collect::<Vec<_>>().join(" ")
        )
        .unwrap();
    }
}

#[test]
fn a_state_restored_in_another_process_continues_bit_identically() {
    if let (Ok(state), Ok(out), Ok(t)) = (
        std::env::var("MCC_STATE_IN"),
        std::env::var("MCC_OUTPUTS_OUT"),
        std::env::var("MCC_STATE_TIME"),
    ) {
        return child(&state, &out, t.parse().unwrap());
    }
    let mut a = started("parent");
    let t = step_to_a_qp_cycle(&mut a, 6.0);
    let bytes = state_bytes(&mut a);
    let (want, qp) = run(&mut a, 400);
    assert!(qp > 20, "{qp} QP cycles after the restore point");
    let dir = std::env::temp_dir().join(format!("mcc-state-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (state, out) = (dir.join("state.bin"), dir.join("outputs.txt"));
    std::fs::write(&state, &bytes).unwrap();
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "a_state_restored_in_another_process_continues_bit_identically",
            "--test-threads=1",
        ])
        .env("MCC_STATE_IN", &state)
        .env("MCC_OUTPUTS_OUT", &out)
        .env("MCC_STATE_TIME", format!("{t:?}"))
        .status()
        .unwrap();
    assert!(status.success(), "the child process failed: {status}");
    let text = std::fs::read_to_string(&out).unwrap();
    let got: Vec<Vec<u64>> = text
        .lines()
        .map(|l| {
            l.split(' ')
                .map(|v| u64::from_str_radix(v, 16).unwrap())
                .collect()
        })
        .collect();
    assert_eq!(got.len(), want.len());
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(
            g,
            w,
            "output differs {} s after the restore in the other process",
            (k + 1) as f64 * H
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
