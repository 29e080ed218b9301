//! Write the seed inputs of the fuzz targets (run once; `cargo fuzz cmin` then keeps what
//! adds coverage): `seeds <corpus dir>` writes `<dir>/plan/`, `<dir>/fmu_state/` and
//! `<dir>/fmi_calls/`.

use mcc_fuzz::plans::SEED_PLANS;
use mcc_fuzz::state::{serialized, walked};
use multicontact_com::generator::plan::DEFAULT_PLAN_TOML;
use std::path::Path;

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).expect("corpus dir");
    std::fs::write(dir.join(name), bytes).expect("write seed");
}

fn main() {
    let root = std::env::args().nth(1).expect("usage: seeds <corpus dir>");
    let root = Path::new(&root);

    let plan = root.join("plan");
    for (k, p) in SEED_PLANS.iter().enumerate() {
        write(&plan, &format!("seed_{k}"), p.as_bytes());
    }
    write(&plan, "default_plan", DEFAULT_PLAN_TOML.as_bytes());
    // Structured edits (0xFF, base plan, edits) and gentle ones (0xFE) of every base.
    for k in 0..=SEED_PLANS.len() as u8 {
        write(&plan, &format!("edit_{k}"), &[0xFF, k, 3, 0, 1, 7, 9, 2, 0]);
        write(
            &plan,
            &format!("gentle_{k}"),
            &[0xFE, k, 1, 0, 0, 4, 2, 1, 2, 3, 3, 0, 3, 2],
        );
    }

    // States at several times of the default walk (flag byte 0: reframed, 1 cycle): standing,
    // shifting the weight, swinging, later in the walk. A 0.1 s preview window (F = 20)
    // keeps them at 37 kB (the default 1.6 s makes 143 kB; the target's own instance runs
    // the default, and the decoder reads both alike).
    let state = root.join("fmu_state");
    for cycles in [0usize, 150, 300, 1100] {
        let s = walked("seeds", cycles, Some(0.1));
        let mut b = vec![0u8];
        b.extend(serialized(&s));
        write(&state, &format!("walk_f20_{cycles}"), &b);
    }

    // FMI call sequences: instantiate, init (setup, enter, exit), steps, state calls.
    let calls = root.join("fmi_calls");
    // Byte 0: instantiate; op 0 (setup) and its five arguments; op 1 (enter); op 2 (exit).
    let init = [0u8, 0, 0, 0, 0, 0, 0, 1, 2];
    let step = [4u8, 0, 0, 0];
    let mut walk = init.to_vec();
    for _ in 0..20 {
        walk.extend([28, 2]);
        walk.extend(step);
    }
    write(&calls, "walk", &walk);
    let mut states = init.to_vec();
    states.extend(step);
    // Get into slot 0, serialize it, deserialize into slot 1, set slot 1.
    states.extend([18, 0, 22, 0, 1, 3, 23, 0, 0, 1, 19, 2, 1]);
    states.extend(step);
    states.extend([21, 1, 0, 21, 1, 1]);
    write(&calls, "states", &states);
    let mut replan = init.to_vec();
    replan.extend(step);
    // Set `plan` to seed plan 1 inline, step, then to an edited plan.
    replan.extend([16, 1, 1, 1, 2]);
    replan.extend(step);
    replan.extend([16, 1, 1, 1, 13, 1, 4, 0, 0, 5, 2]);
    write(&calls, "replan", &replan);
}
