//! Shared helpers of the tests: plan builders, contact signals, the seeded random numbers
//! and the counting allocator ([`counting`]).
#![allow(dead_code)]

pub mod counting;
pub mod steer;

use multicontact_com::generator::limb::{Limb, LIMB_COUNT};
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Output, StepInput};

/// A plan's TOML text (README "Plan file format"), written phase by phase.
pub struct PlanText(String);

impl PlanText {
    /// A plan starting at CoM height `initial_com_height` [m].
    pub fn new(initial_com_height: f64) -> PlanText {
        PlanText(format!("initial_com_height = {initial_com_height}\n"))
    }

    /// Start the next `[[phase]]`, of nominal `duration` [s].
    pub fn phase(&mut self, duration: f64) -> &mut PlanText {
        self.0 += &format!("[[phase]]\nduration = {duration}\n");
        self
    }

    /// A field of the current phase (`min`, `max`, `com_height`).
    pub fn field(&mut self, key: &str, value: f64) -> &mut PlanText {
        self.0 += &format!("{key} = {value}\n");
        self
    }

    /// A contact of the current phase: `limb` (plan name) at `p` (world) with force
    /// distribution ratio `ratio` (a number or `[ax, ay, az]`).
    pub fn contact(&mut self, limb: &str, p: [f64; 3], ratio: impl std::fmt::Display) -> &mut PlanText {
        self.0 += &format!(
            "[phase.contacts.{limb}]\nposition = [{}, {}, {}]\nratio = {ratio}\n",
            p[0], p[1], p[2]
        );
        self
    }

    /// The text.
    pub fn text(&self) -> &str {
        &self.0
    }

    /// The parsed plan (panics when it is invalid).
    pub fn plan(&self) -> Plan {
        Plan::from_toml_str(&self.0).unwrap_or_else(|e| panic!("{e}\n{}", self.0))
    }
}

/// Biped walk: 1 s standing, `steps` steps of `len` m with single support `ss` s and double
/// support `ds` s, then 3 s standing with the feet side by side.
pub fn biped_toml(ss: f64, ds: f64, steps: usize, len: f64) -> String {
    let mut p = PlanText::new(0.8);
    p.phase(1.0)
        .contact("left_foot", [0.0, 0.1, 0.0], 0.5)
        .contact("right_foot", [0.0, -0.1, 0.0], 0.5);
    let (mut xl, mut xr) = (0.0, 0.0);
    for k in 0..=steps {
        let last = k == steps;
        let right_swings = k % 2 == 0;
        p.phase(ss);
        if right_swings {
            p.contact("left_foot", [xl, 0.1, 0.0], 1.0);
            xr = if last { xl } else { xl + len };
        } else {
            p.contact("right_foot", [xr, -0.1, 0.0], 1.0);
            xl = if last { xr } else { xr + len };
        }
        let d = if last { 3.0 } else { ds };
        p.phase(d)
            .field("min", (d - 0.2f64).max(0.05))
            .field("max", d + 0.2)
            .contact("left_foot", [xl, 0.1, 0.0], 0.5)
            .contact("right_foot", [xr, -0.1, 0.0], 0.5);
    }
    p.0
}

/// The scripted contact signal of [`Scripted`] for the generator's current cycle.
pub fn scripted_input(g: &Generator, landing: impl Fn(Limb, usize, f64) -> bool) -> StepInput {
    let o = g.output();
    let j = o.phase;
    let ph = &g.plan().phases;
    let t_in = g.time() - g.plan_origin() - g.timeline().start(j);
    let mut input = StepInput {
        contact_sensing: true,
        ..StepInput::default()
    };
    for l in Limb::ALL {
        let i = l.index();
        let lands = j + 1 < ph.len() && ph[j].contacts[i].is_none() && ph[j + 1].contacts[i].is_some();
        let on = o.limbs[i].in_contact || (lands && landing(l, j, t_in));
        input.wrench[i].force.z = if on { 200.0 } else { 0.0 };
    }
    input
}

/// Closed loop with a scripted contact signal: a limb reports a normal force of 200 N when
/// the plan has it in contact, and a landing limb (swinging in the current phase) from
/// `landing(limb, phase, t_in_phase)` on.
pub struct Scripted<F: Fn(Limb, usize, f64) -> bool> {
    pub gen: Generator,
    pub landing: F,
    pub out: Vec<Output>,
}

impl<F: Fn(Limb, usize, f64) -> bool> Scripted<F> {
    pub fn new(plan: Plan, params: Params, landing: F) -> Self {
        let gen = Generator::new(params, plan).unwrap();
        let out = vec![*gen.output()];
        Scripted { gen, landing, out }
    }

    pub fn input(&self) -> StepInput {
        scripted_input(&self.gen, &self.landing)
    }

    pub fn step(&mut self) -> Output {
        let input = self.input();
        let o = *self.gen.step(&input).unwrap();
        self.out.push(o);
        o
    }

    pub fn run_to_end(&mut self, tail: f64) {
        loop {
            let end = self.gen.plan_origin() + self.gen.timeline().plan_end() + tail;
            if self.gen.time() >= end {
                break;
            }
            self.step();
        }
    }
}

/// Largest velocity change of the CoM between consecutive cycles [m/s].
pub fn max_dv(out: &[Output]) -> f64 {
    out.windows(2)
        .map(|w| (w[1].com_vel - w[0].com_vel).norm())
        .fold(0.0, f64::max)
}

/// Every output is finite.
pub fn all_finite(out: &[Output]) -> bool {
    out.iter().all(|o| {
        o.com
            .iter()
            .chain(o.com_vel.iter())
            .chain(o.zmp.iter())
            .chain(o.feasible_zmp.iter())
            .all(|v| v.is_finite())
            && (0..LIMB_COUNT).all(|i| o.limbs[i].position.iter().all(|v| v.is_finite()))
    })
}

/// The seeded random numbers of the randomised tests (fastrand's wyrand).
pub fn rng(seed: u64) -> fastrand::Rng {
    fastrand::Rng::with_seed(seed)
}

/// Uniform in [a, b).
pub fn uniform(rng: &mut fastrand::Rng, a: f64, b: f64) -> f64 {
    a + (b - a) * rng.f64()
}
