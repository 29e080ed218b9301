//! CoM height z_G(t) from the plan's waypoints, with its rate and acceleration (the
//! z_G and z̈_G entering eq. 16 and ω of eq. 18; paper §III-B: "the CoM height with 3rd
//! time polynomial interpolation").
//!
//! Waypoints are `(0, initial_com_height)` and, for every phase `j` with
//! `com_height = Some(z)`, `(end_j, z)` with `end_j` the phase's actual end from the
//! [`Timeline`]. Between consecutive waypoints `(T0, z0)`, `(T1, z1)`:
//!
//! ```text
//! z(t) = z0 + (z1 − z0) s(τ),  ż = (z1 − z0) s'(τ) / T,  z̈ = (z1 − z0) s''(τ) / T²,
//! τ = (t − T0) / T,  T = T1 − T0,  s(τ) = 3τ² − 2τ³
//! ```
//!
//! so the slope is zero at both waypoints. Before t = 0 and after the last waypoint the
//! height is constant (ż = z̈ = 0). Evaluation never allocates and is O(1) amortised with a
//! phase hint (the timeline caches, per phase, the previous and next waypoint phases).

pub use super::cubic::cubic_step;
use super::plan::Plan;
use super::timeline::Timeline;

/// CoM height `[z_G, ż_G, z̈_G]` (\[m\], \[m/s\], \[m/s²\]) at time `t` (see the module
/// documentation). O(log N) without a hint; [`height_at_hint`] is O(1) amortised.
pub fn height_at(plan: &Plan, timeline: &Timeline, t: f64) -> [f64; 3] {
    let mut hint = 0;
    height_at_hint(plan, timeline, t, &mut hint)
}

/// [`height_at`] starting the phase search at `hint` (a phase index near `t`, updated);
/// O(1) when `t` moves monotonically. Never allocates.
pub fn height_at_hint(plan: &Plan, timeline: &Timeline, t: f64, hint: &mut usize) -> [f64; 3] {
    let j = timeline.phase_at(t, *hint);
    *hint = j;
    height_in_phase(plan, timeline, j, t)
}

/// CoM height `[z_G, ż_G, z̈_G]` at time `t`, which should lie in phase `phase` of
/// `timeline` (as given by [`Timeline::phase_at`]; the segment between the waypoints around
/// `phase` is used, so any phase between the same two waypoints works; out-of-range
/// indices are clamped). At a waypoint the following segment is used (right-continuous
/// z̈). Never allocates.
pub fn height_in_phase(plan: &Plan, timeline: &Timeline, phase: usize, t: f64) -> [f64; 3] {
    Segment::in_phase(plan, timeline, phase).at(t)
}

/// The cubic between the two waypoints around one phase, resolved once so that many instants
/// of the same segment are evaluated without looking the waypoints up again (the window
/// update after a late contact stretches a height ramp). [`Segment::at`] is exactly
/// [`height_in_phase`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    z_init: f64,
    t0: f64,
    z0: f64,
    /// End time and height of the segment; `None` = no later waypoint (z0 holds).
    end: Option<(f64, f64)>,
}

impl Segment {
    /// The segment containing phase `phase` (clamped like [`height_in_phase`]).
    pub fn in_phase(plan: &Plan, timeline: &Timeline, phase: usize) -> Self {
        let z_init = plan.initial_com_height;
        let n = plan.phases.len().min(timeline.len());
        let mut seg = Segment {
            z_init,
            t0: 0.0,
            z0: z_init,
            end: None,
        };
        if n == 0 {
            return seg;
        }
        let (prev, next) = timeline.waypoints_around(plan, phase.min(n - 1));
        if let Some(k) = prev {
            seg.t0 = timeline.end(k);
            seg.z0 = waypoint(plan, k, z_init);
        }
        seg.end = next.map(|k1| (timeline.end(k1), waypoint(plan, k1, seg.z0)));
        seg
    }

    /// End time of the segment (its last waypoint), `None` without a later waypoint.
    pub fn end_time(&self) -> Option<f64> {
        self.end.map(|(t1, _)| t1)
    }

    /// The cubic's ends `(t0, z0, t1, z1)` when there is a later waypoint (`None`: z0 holds).
    pub fn ends(&self) -> Option<(f64, f64, f64, f64)> {
        self.end.map(|(t1, z1)| (self.t0, self.z0, t1, z1))
    }

    /// The height changes along the segment (its two waypoints differ).
    pub fn is_ramp(&self) -> bool {
        self.end.is_some_and(|(_, z1)| z1.to_bits() != self.z0.to_bits())
    }

    /// `[z_G, ż_G, z̈_G]` at time `t` on this segment (constant before t = 0 and after its end).
    pub fn at(&self, t: f64) -> [f64; 3] {
        // Without phases `end` is None and z0 = z_init: the initial height holds.
        if t.is_nan() || t < 0.0 {
            return [self.z_init, 0.0, 0.0];
        }
        let Some((t1, z1)) = self.end else {
            return [self.z0, 0.0, 0.0];
        };
        if t >= t1 {
            return [z1, 0.0, 0.0];
        }
        let span = t1 - self.t0;
        if span.is_nan() || span <= 0.0 {
            return [self.z0, 0.0, 0.0];
        }
        let tau = (t - self.t0) / span;
        let [s, ds, dds] = cubic_step(tau);
        let dz = z1 - self.z0;
        [self.z0 + dz * s, dz * ds / span, dz * dds / (span * span)]
    }
}

fn waypoint(plan: &Plan, k: usize, fallback: f64) -> f64 {
    plan.phases.get(k).and_then(|p| p.com_height).unwrap_or(fallback)
}
