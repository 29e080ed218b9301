//! The long-term window of eq. 17-22: the virtual pendulum of every node P = −F … F (node 0
//! = now), the stable two-sweep solver ([`LongTerm`]) and its solution on the current window.
//!
//! **Invariant**: the cached future nodes 0..=F equal the plan re-sampled at their times
//! (with the online CoM-height offset) — [`Window::resampled`] computes that re-sample and
//! `tests/timing.rs` checks the cache against it after every cycle. The policy that keeps it
//! cheap:
//!
//! * every cycle the window slides by one node: only the new front node F is sampled
//!   ([`Window::slide`]);
//! * a late-contact extension (§III-C) delays every later phase by whole cycles, so the
//!   cached nodes after the extended phase are moved, not re-sampled ([`Window::shift`]);
//!   inside a CoM-height ramp the ramp is stretched, so the pendulums up to its end are
//!   recomputed from the per-node contact parts kept in a ring ([`PlanPart`]) and the
//!   stretched cubic, without re-sampling the ratios;
//! * any other change of the plan or timeline (an early end, a landing that moved a contact,
//!   a modification, a replan, a change of σ) re-samples nodes 0..=F ([`Window::refresh`]).
//!
//! Past nodes are history and never change.

use super::contact_timing::TimelineChange;
use super::height::Segment;
use super::height_offset::HeightOffset;
use super::long_term::{LongTerm, LongTermState, NodeDynamics};
use super::params::Params;
use super::pendulum::{node_dynamics, pendulum, PlanPart};
use super::ratio;
use super::sampler::PlanSample;
use super::schedule::Schedule;

/// Where the window's nodes come from at cycle `cycle`: the plan in time plus the online
/// CoM-height offset.
#[derive(Clone, Copy)]
pub(super) struct Nodes<'a> {
    pub params: &'a Params,
    pub schedule: &'a Schedule,
    pub height: &'a HeightOffset,
    pub cycle: u64,
}

impl<'a> Nodes<'a> {
    /// The source at cycle `cycle`.
    pub fn of(params: &'a Params, schedule: &'a Schedule, height: &'a HeightOffset, cycle: u64) -> Self {
        Nodes {
            params,
            schedule,
            height,
            cycle,
        }
    }

    /// Current time k·ΔT.
    fn now(&self) -> f64 {
        self.cycle as f64 * self.params.dt
    }

    /// Time of window node `i` (relative to now), computed one way everywhere so that a node
    /// at a discontinuity of the plan (a height waypoint) is always sampled on the same side.
    fn node_time(&self, i: isize) -> f64 {
        (self.cycle as i64 + i as i64) as f64 * self.params.dt
    }

    /// The plan sampled at absolute time `t`, with the CoM height offset applied.
    fn sample(&self, t: f64, hint: &mut usize) -> PlanSample {
        let mut s = self.schedule.sample(t, hint);
        s.com_z = self.height.add(s.com_z, t);
        s
    }
}

/// The long-term window: node dynamics, their contact parts, and the solution.
#[derive(Clone, Debug)]
pub(super) struct Window {
    pub long: LongTerm,
    /// Contact part of the future window nodes 0..=F, ring indexed by absolute node number
    /// (cycle + i) mod (F + 1): lets a stretched CoM-height ramp recompute the pendulums
    /// without re-sampling the ratios (see [`Window::shift`]).
    pub parts: Vec<PlanPart>,
    /// Phase hint of the front node F.
    pub hint_front: usize,
    /// Phase hint of node 0 (now).
    pub hint_now: usize,
    /// Long-term solution on the current window (kept in step with `long`).
    pub lt: LongTermState,
}

impl Window {
    /// A window whose every node is `d0` (standing still), not yet sampled or solved.
    pub fn new(params: &Params, d0: NodeDynamics) -> Window {
        Window {
            long: LongTerm::new(params.preview_steps, params.dt, d0),
            parts: vec![PlanPart::default(); params.preview_steps + 1],
            hint_front: 0,
            hint_now: 0,
            lt: LongTermState::default(),
        }
    }

    /// The long-term solution on the current window (what the next cycle tracks).
    pub fn solution(&self) -> LongTermState {
        self.lt
    }

    /// Follow what changed this cycle: a pure late-contact extension shifts the window, any
    /// other change (or a modification) re-samples it; phases generated from `steps` on
    /// (the footstep generator re-planned them) re-sample the nodes from that time on.
    /// Returns true when it re-sampled the whole window.
    pub fn follow(
        &mut self,
        change: TimelineChange,
        modified: bool,
        steps: Option<f64>,
        src: &Nodes,
    ) -> bool {
        let shifted = match change {
            TimelineChange::Extended {
                phase,
                old_end,
                new_end,
            } if !modified => self.shift(src, phase, old_end, new_end),
            _ => false,
        };
        if (modified || change != TimelineChange::None) && !shifted {
            self.refresh(src);
            return true;
        }
        if let Some(t) = steps {
            self.refresh_from(src, t);
        }
        false
    }

    /// Re-sample the window nodes at or after time `t` \[s\] (the plan changed from there)
    /// and re-solve.
    pub fn refresh_from(&mut self, src: &Nodes, t: f64) {
        let f = src.params.preview_steps as isize;
        let i0 = (((t - src.now()) / src.params.dt) - 1e-9).ceil().max(0.0);
        if i0 > f as f64 {
            return;
        }
        let mut hint = self.hint_now;
        for i in i0 as isize..=f {
            self.resample_node(src, i, &mut hint);
        }
        self.hint_front = hint;
        self.lt = self.long.solve();
    }

    /// The first `k` phases of the working plan were dropped (phase `k` is now phase 0).
    pub fn reindex(&mut self, k: usize) {
        self.hint_now = self.hint_now.saturating_sub(k);
        self.hint_front = self.hint_front.saturating_sub(k);
    }

    /// Recompute window nodes 0..=F from the plan and timeline (after a change) and re-solve.
    pub fn refresh(&mut self, src: &Nodes) {
        let mut hint = self.hint_now;
        for i in 0..=src.params.preview_steps as isize {
            self.resample_node(src, i, &mut hint);
        }
        self.hint_front = hint;
        self.lt = self.long.solve();
    }

    /// Slide the window by one node at the new cycle `src.cycle` (eq. 17-22 for the next
    /// cycle): sample the new front node F, then solve.
    pub fn slide(&mut self, src: &Nodes) {
        let f = src.params.preview_steps as isize;
        let mut hint = self.hint_front;
        // check_dynamics proved every sample valid; past the plan the end state holds.
        let d = self.sample_node(src, f, &mut hint).unwrap_or(self.long.node(f));
        self.hint_front = hint;
        self.long.push(d);
        self.lt = self.long.solve();
    }

    /// The plan's CoM height `[z, ż, z̈]` at absolute time `t` (now), right-continuous in z̈
    /// at waypoints as node 0 is, so that the outputs are consistent with the ω of eq. 18 used
    /// for this cycle.
    pub fn height_now(&mut self, schedule: &Schedule, t: f64) -> [f64; 3] {
        let mut hint = self.hint_now;
        let z =
            super::height::height_at_hint(&schedule.plan, &schedule.timeline, t - schedule.origin, &mut hint);
        self.hint_now = hint;
        z
    }

    /// Ring slot of the contact part of future window node `i` ∈ 0..=F.
    fn part_slot(&self, cycle: u64, i: isize) -> usize {
        ((cycle as i64 + i as i64) as u64 % self.parts.len() as u64) as usize
    }

    /// Sample window node `i` from the plan, storing its contact part: its pendulum, or
    /// `Err` if the sample gives none (only possible through online height offsets).
    fn sample_node(&mut self, src: &Nodes, i: isize, hint: &mut usize) -> Result<NodeDynamics, String> {
        let s = src.sample(src.node_time(i), hint);
        let slot = self.part_slot(src.cycle, i);
        self.parts[slot] = PlanPart::of(&s);
        pendulum(src.params, &self.parts[slot], &s.com_z)
    }

    /// Sample window node `i` afresh from the plan; without a valid pendulum the previous
    /// node is kept.
    fn resample_node(&mut self, src: &Nodes, i: isize, hint: &mut usize) {
        if let Ok(d) = self.sample_node(src, i, hint) {
            self.long.set_node(i, d);
        }
    }

    /// The window nodes 0..=F sampled afresh from the plan and timeline in force: what the
    /// cached window must equal (for tests and tools; allocates).
    pub fn resampled(&self, src: &Nodes) -> Vec<NodeDynamics> {
        let mut hint = self.hint_now;
        (0..=src.params.preview_steps as isize)
            .map(|i| {
                let s = src.sample(src.node_time(i), &mut hint);
                node_dynamics(src.params, &s).unwrap_or_default()
            })
            .collect()
    }

    /// Fast path of a late-contact extension (§III-C): phase `j` now ends at `new_end`
    /// instead of `old_end` and every later phase is delayed by the same whole number of
    /// cycles, so the window nodes after `new_end` are the old ones moved by that many nodes,
    /// with their contact parts. Where phase `j` lies inside a CoM-height ramp, the ramp is
    /// stretched by the extension: the nodes up to its end get their pendulum recomputed from
    /// the stored contact part and the stretched cubic (no ratio re-sampling). Exact when
    /// phase `j` has a constant ratio and no online height blend is running; otherwise
    /// returns false and the caller re-samples the window.
    pub fn shift(&mut self, src: &Nodes, j: usize, old_end: f64, new_end: f64) -> bool {
        let dt = src.params.dt;
        let now = src.now();
        let plan = &src.schedule.plan;
        let timeline = &src.schedule.timeline;
        let origin = src.schedule.origin;
        let steps = ((new_end - old_end) / dt).round();
        if steps < 1.0 || ((new_end - old_end) - steps * dt).abs() > 1e-9 || src.height.running_after(now) {
            return false;
        }
        let target = ratio::target_ratios(plan, j);
        if ratio::boundary_ratios(plan, j) != target || ratio::boundary_ratios(plan, j + 1) != target {
            return false;
        }
        // The CoM-height segment through phase j (already stretched by the new timeline).
        let seg = Segment::in_phase(plan, timeline, j);
        let ramp = seg.is_ramp();
        let f = src.params.preview_steps as isize;
        let first = |t: f64| (((t - now) / dt) - 1e-9).ceil().max(0.0) as isize;
        let (i_old, i_new) = (first(old_end), first(new_end));
        let by = steps as usize;
        self.long.shift_nodes(i_new, by);
        let lo = i_new.max(by as isize);
        if lo <= f {
            let n = self.parts.len();
            let (mut dst, mut src_slot) = (
                self.part_slot(src.cycle, f),
                self.part_slot(src.cycle, f - by as isize),
            );
            for _ in lo..=f {
                self.parts[dst] = self.parts[src_slot];
                dst = if dst == 0 { n - 1 } else { dst - 1 };
                src_slot = if src_slot == 0 { n - 1 } else { src_slot - 1 };
            }
        }
        // Nodes now inside the extension were the start of phase j+1: sample them again.
        // Without a ramp the nodes before them are unchanged and the first moved node (i_new,
        // re-sampled) is the last whose predecessor changed. On a ramp every node before the
        // ramp's (new) end is re-evaluated, then the first node after it is re-set for its
        // changed predecessor.
        let seg_end = seg.end_time().unwrap_or(f64::NEG_INFINITY);
        let mut hint = j;
        let start = if ramp { 0 } else { i_old };
        let mut slot = self.part_slot(src.cycle, start);
        for i in start..=f {
            let this = slot;
            slot = if slot + 1 == self.parts.len() { 0 } else { slot + 1 };
            // (Nodes before `by` had no moved contact part: only when old_end was in the past.)
            if i >= i_old && (i <= i_new || i < by as isize) {
                self.resample_node(src, i, &mut hint);
                continue;
            }
            if !ramp {
                break;
            }
            let t = src.node_time(i);
            if t - origin >= seg_end {
                self.long.remix(i);
                break;
            }
            let z = src.height.add(seg.at(t - origin), t);
            if let Ok(d) = pendulum(src.params, &self.parts[this], &z) {
                self.long.set_node(i, d);
            }
        }
        // A moved node on a later phase boundary (the plan's durations are whole cycles, so
        // most boundaries fall on a node) may be on the other side of it than a fresh sample
        // (rounding of k·ΔT against the shifted phase starts), and the CoM-height cubic
        // jumps in z̈ at a waypoint: sample such nodes again, then re-set their successor.
        let horizon = src.node_time(f) + dt;
        let mut m = j + 2;
        while m < timeline.len() {
            let tb = src.schedule.start(m);
            if tb > horizon {
                break;
            }
            let ib = ((tb - now) / dt).round() as isize;
            if ib > i_new && ib <= f && (src.node_time(ib) - tb).abs() < 1e-9 {
                let mut hint = m;
                self.resample_node(src, ib, &mut hint);
                if ib < f {
                    self.long.remix(ib + 1);
                }
            }
            m += 1;
        }
        self.lt = self.long.solve();
        true
    }
}
