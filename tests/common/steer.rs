//! Helpers of the velocity-command tests (issue 12): runs with a command script, the
//! support polygon of the current phase, sole overlap, yaw of an orientation quaternion.

use multicontact_com::generator::limb::LIMB_COUNT;
use multicontact_com::generator::plan::Contact;
use multicontact_com::generator::{Command, CommandMode, Generator, Output, StepInput};
use nalgebra::{Vector2, Vector3};

pub const DT: f64 = 0.005;

/// A walking command.
pub fn walk(vx: f64, vy: f64, yaw_rate: f64) -> Command {
    Command {
        mode: CommandMode::Walk,
        velocity: [vx, vy],
        yaw_rate,
    }
}

/// The stop command.
pub fn stop() -> Command {
    Command {
        mode: CommandMode::Stop,
        ..Command::default()
    }
}

/// The world polygon (horizontal projection) of a contact.
pub fn world_polygon(c: &Contact) -> Vec<Vector2<f64>> {
    (0..c.n_vertices)
        .filter_map(|k| c.world_vertex(k))
        .map(|v| v.xy())
        .collect()
}

/// Convex hull (counter-clockwise, monotone chain).
pub fn hull(mut p: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| (a - o).perp(&(b - o));
    let mut lower: Vec<Vector2<f64>> = Vec::new();
    for q in &p {
        while lower.len() >= 2 && cross(&lower[lower.len() - 2], &lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(*q);
    }
    let mut upper: Vec<Vector2<f64>> = Vec::new();
    for q in p.iter().rev() {
        while upper.len() >= 2 && cross(&upper[upper.len() - 2], &upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(*q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Signed distance of `q` inside the convex polygon `h` (counter-clockwise): > 0 inside.
pub fn depth(h: &[Vector2<f64>], q: &Vector2<f64>) -> f64 {
    let n = h.len();
    let mut d = f64::INFINITY;
    for k in 0..n {
        let (a, b) = (h[k], h[(k + 1) % n]);
        let e = b - a;
        d = d.min(e.perp(&(q - a)) / e.norm());
    }
    d
}

/// The support polygon of the generator's current phase (convex hull of the contacts'
/// rotated world polygons).
pub fn support(g: &Generator) -> Vec<Vector2<f64>> {
    let ph = &g.plan().phases[g.phase_index()];
    hull(ph.contacts.iter().flatten().flat_map(world_polygon).collect())
}

/// The two feet of the current phase both stand and their soles overlap.
pub fn feet_overlap(g: &Generator) -> bool {
    let ph = &g.plan().phases[g.phase_index()];
    match (&ph.contacts[0], &ph.contacts[1]) {
        (Some(l), Some(r)) => l.overlaps(r),
        _ => false,
    }
}

/// Every phase of the working plan with both feet has disjoint soles.
pub fn any_planned_overlap(g: &Generator) -> Option<usize> {
    g.plan()
        .phases
        .iter()
        .position(|ph| match (&ph.contacts[0], &ph.contacts[1]) {
            (Some(l), Some(r)) => l.overlaps(r),
            _ => false,
        })
}

/// Heading of an orientation quaternion `[w, x, y, z]`: the angle of its x axis in the
/// horizontal plane \[rad\], in (−π, π].
pub fn heading(q: &[f64; 4]) -> f64 {
    let [w, x, y, z] = *q;
    let r00 = 1.0 - 2.0 * (y * y + z * z);
    let r10 = 2.0 * (x * y + w * z);
    r10.atan2(r00)
}

/// `a` wrapped into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// The cached long-term window equals the plan re-sampled with the timeline in force;
/// returns the largest difference of (u, ω).
pub fn window_error(g: &Generator) -> f64 {
    let fresh = g.resampled_window();
    let mut worst = 0.0f64;
    for (i, d) in fresh.iter().enumerate() {
        let w = g.window_node(i as isize);
        for a in 0..2 {
            worst = worst
                .max((w.u[a] - d.u[a]).abs())
                .max((w.omega[a] - d.omega[a]).abs());
        }
    }
    worst
}

/// A scripted contact signal for command-mode runs (plan index = the generator's current
/// phase): limbs in contact report 200 N; a landing limb reports it from `landing(t_in)` on,
/// `t_in` being the time into its swing phase.
pub fn sensed(g: &Generator, command: Command, landing: impl Fn(f64) -> bool) -> StepInput {
    let o = g.output();
    let j = g.phase_index();
    let ph = &g.plan().phases;
    let t_in = g.time() - g.plan_origin() - g.timeline().start(j);
    let mut input = StepInput {
        contact_sensing: true,
        command,
        ..StepInput::default()
    };
    for i in 0..LIMB_COUNT {
        let lands = j + 1 < ph.len() && ph[j].contacts[i].is_none() && ph[j + 1].contacts[i].is_some();
        let on = o.limbs[i].in_contact || (lands && landing(t_in));
        input.wrench[i].force = Vector3::new(0.0, 0.0, if on { 200.0 } else { 0.0 });
    }
    input
}

/// Run `g` with `command(t)` (sensing off) until `t_end`, calling `each` after every cycle.
pub fn run(
    g: &mut Generator,
    t_end: f64,
    mut command: impl FnMut(f64) -> Command,
    mut each: impl FnMut(&Generator, &Output),
) -> Vec<Output> {
    let mut out = vec![*g.output()];
    while g.time() < t_end - 1e-9 {
        let input = StepInput {
            command: command(g.time()),
            ..StepInput::default()
        };
        let o = *g.step(&input).unwrap();
        each(g, &o);
        out.push(o);
    }
    out
}
