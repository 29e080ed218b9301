//! Online modification of the plan through the per-cycle input (§I: any locomotion parameter
//! may change at any control cycle): the next landing position, the current and next phase
//! durations, and the CoM height. The input holds absolute offsets from the plan as loaded;
//! this stage applies the difference to the last value it saw.

use super::height_offset::{HeightOffset, HEIGHT_BLEND_TIME};
use super::input::Modification;
use super::limb::LIMB_COUNT;
use super::params::Params;
use super::schedule::Schedule;
use nalgebra::Vector3;

/// The modification stage: the last modification input applied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Modifications {
    pub last: Modification,
}

impl Modifications {
    /// Apply a change of the modification input at time `t` in phase `current` (the landing
    /// offset clamped to its range, [`Modification::clamped_landing_offset`]); returns whether
    /// anything was applied (the input differs from the last one) and whether the landing
    /// offset was clamped.
    pub fn apply(
        &mut self,
        m: &Modification,
        t: f64,
        current: usize,
        schedule: &mut Schedule,
        height: &mut HeightOffset,
        params: &Params,
    ) -> (bool, bool) {
        let (offset, clamped) = m.clamped_landing_offset();
        let m = &Modification {
            next_landing_offset: offset,
            ..*m
        };
        let last = self.last;
        if *m == last {
            return (false, clamped);
        }
        self.last = *m;
        let j = current;
        let d_land = m.next_landing_offset - last.next_landing_offset;
        if d_land != Vector3::zeros() {
            // The next landing: the first phase from now whose end has landing limbs.
            if let Some(jl) = (j..schedule.len()).find(|&k| schedule.landing_limbs(k).iter().any(|&l| l)) {
                let landing = schedule.landing_limbs(jl);
                for i in (0..LIMB_COUNT).filter(|&i| landing[i]) {
                    // Never so high that a pendulum of eq. 18 gets too short.
                    let mut d_land = d_land;
                    d_land.z = schedule.raise(params, i, jl + 1, m.com_height_offset, d_land.z);
                    for p in schedule.plan.phases[jl + 1..].iter_mut() {
                        match &mut p.contacts[i] {
                            Some(c) => c.position += d_land,
                            None => break,
                        }
                    }
                }
            }
        }
        let set_duration = |s: &mut Schedule, k: usize, delta: f64| {
            if delta == 0.0 || k >= s.len() {
                return;
            }
            let start = s.start(k);
            let p = &mut s.plan.phases[k];
            let lo = p.min_duration.max(t - start);
            let new = (p.duration + delta).clamp(lo, p.max_duration.max(lo));
            p.duration = new;
            s.set_end(k, start + new);
        };
        set_duration(
            schedule,
            j,
            m.current_duration_change - last.current_duration_change,
        );
        set_duration(
            schedule,
            j + 1,
            m.next_duration_change - last.next_duration_change,
        );
        let d_h = m.com_height_offset - last.com_height_offset;
        if d_h != 0.0 {
            let to = height.target() + d_h;
            height.retarget(t, to, t + HEIGHT_BLEND_TIME);
        }
        (true, clamped)
    }
}
