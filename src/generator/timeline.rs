//! Actual start times of the plan's phases. Nominal at construction; the contact-timing
//! adjustment (§III-C) moves phase ends, which shifts every later phase.

use super::plan::Plan;

/// Marker for "no waypoint" in the waypoint caches.
const NONE: usize = usize::MAX;

/// Phase start times \[s\]; phase `j` spans `[start(j), start(j+1))`.
///
/// Also caches, per phase, which phases carry the CoM height waypoints around it, so that
/// [`super::height`] evaluation is O(1). A timeline must be used with the plan it
/// was built from (with another plan results are meaningless, but nothing panics).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timeline {
    starts: Vec<f64>,
    /// Per phase `j`: last phase `k < j` with a `com_height` waypoint, or `NONE`.
    wp_prev: Vec<usize>,
    /// Per phase `j`: first phase `k >= j` with a `com_height` waypoint, or `NONE`.
    wp_next: Vec<usize>,
}

impl Timeline {
    /// Phase starts from the nominal durations; phase 0 starts at t = 0.
    pub fn nominal(plan: &Plan) -> Self {
        let n = plan.phases.len();
        let mut starts = Vec::with_capacity(n + 1);
        let mut t = 0.0;
        starts.push(t);
        for p in &plan.phases {
            t += p.duration;
            starts.push(t);
        }
        let mut wp_prev = vec![NONE; n];
        let mut wp_next = vec![NONE; n];
        let mut last = NONE;
        for (j, p) in plan.phases.iter().enumerate() {
            wp_prev[j] = last;
            if p.com_height.is_some() {
                last = j;
            }
        }
        let mut next = NONE;
        for (j, p) in plan.phases.iter().enumerate().rev() {
            if p.com_height.is_some() {
                next = j;
            }
            wp_next[j] = next;
        }
        Timeline {
            starts,
            wp_prev,
            wp_next,
        }
    }

    /// Start time of phase `j` (`j == len` gives the plan's end; larger `j` is clamped).
    pub fn start(&self, j: usize) -> f64 {
        let last = self.starts.len().saturating_sub(1);
        self.starts.get(j.min(last)).copied().unwrap_or(0.0)
    }

    /// End time of phase `j` = start of phase `j + 1` (clamped to the plan's end).
    pub fn end(&self, j: usize) -> f64 {
        self.start(j.saturating_add(1))
    }

    /// The plan's end time (end of the last phase) \[s\].
    pub fn plan_end(&self) -> f64 {
        self.start(self.len())
    }

    /// Number of phases.
    pub fn len(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// True when there are no phases (never for a validated plan).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Move the end of phase `j` to `t_end` and shift every later start by the same amount
    /// (contact-timing adjustment, §III-C: a detected early contact ends the phase now, a
    /// missing one extends it). `t_end` is clamped to be `>= start(j)`; a non-finite
    /// `t_end` or `j >= len()` changes nothing. Duration limits (`min`/`max`) are the
    /// caller's business.
    pub fn set_end(&mut self, j: usize, t_end: f64) {
        if j >= self.len() || !t_end.is_finite() {
            return;
        }
        let t_end = t_end.max(self.starts[j]);
        let delta = t_end - self.starts[j + 1];
        for s in &mut self.starts[j + 1..] {
            *s += delta;
        }
    }

    /// Room for `phases` phases in total without reallocation (the receding horizon of the
    /// footstep generator appends phases in control cycles).
    pub(super) fn reserve(&mut self, phases: usize) {
        let n = self.len();
        if phases > n {
            self.starts.reserve_exact(phases + 1 - self.starts.len());
            self.wp_prev.reserve_exact(phases - self.wp_prev.len());
            self.wp_next.reserve_exact(phases - self.wp_next.len());
        }
    }

    /// Storage capacity in phases.
    pub(super) fn capacity(&self) -> usize {
        self.starts
            .capacity()
            .saturating_sub(1)
            .min(self.wp_prev.capacity())
            .min(self.wp_next.capacity())
    }

    /// Append a phase of `duration` after the last one (`waypoint`: it carries a CoM height
    /// waypoint). Within the reserved capacity this never allocates.
    pub(super) fn push_phase(&mut self, duration: f64, waypoint: bool) {
        let n = self.len();
        let end = self.start(n);
        self.starts.push(end + duration);
        let prev = match n {
            0 => NONE,
            _ if self.has_waypoint(n - 1) => n - 1,
            _ => self.wp_prev[n - 1],
        };
        self.wp_prev.push(prev);
        self.wp_next.push(if waypoint { n } else { NONE });
        if waypoint {
            // Earlier phases without a later waypoint now have this one.
            for k in (0..n).rev() {
                if self.wp_next[k] != NONE {
                    break;
                }
                self.wp_next[k] = n;
            }
        }
    }

    /// The last phase now carries a CoM height waypoint (the caches follow).
    pub(super) fn mark_last_waypoint(&mut self) {
        let n = self.len();
        if n == 0 || self.has_waypoint(n - 1) {
            return;
        }
        self.wp_next[n - 1] = n - 1;
        for k in (0..n - 1).rev() {
            if self.wp_next[k] != NONE {
                break;
            }
            self.wp_next[k] = n - 1;
        }
    }

    /// Phase `k` carries a waypoint (per the caches: `wp_next[k] == k`).
    fn has_waypoint(&self, k: usize) -> bool {
        self.wp_next.get(k) == Some(&k)
    }

    /// Keep the first `n` phases.
    pub(super) fn truncate(&mut self, n: usize) {
        if n >= self.len() {
            return;
        }
        self.starts.truncate(n + 1);
        self.wp_prev.truncate(n);
        self.wp_next.truncate(n);
        for k in (0..n).rev() {
            if self.wp_next[k] == NONE || self.wp_next[k] < n {
                break;
            }
            self.wp_next[k] = NONE;
        }
    }

    /// Drop the first `k` phases (phase `k` becomes phase 0; times are unchanged).
    pub(super) fn drop_front(&mut self, k: usize) {
        let k = k.min(self.len());
        if k == 0 {
            return;
        }
        self.starts.drain(..k);
        self.wp_prev.drain(..k);
        self.wp_next.drain(..k);
        for w in self.wp_prev.iter_mut() {
            *w = if *w == NONE || *w < k { NONE } else { *w - k };
        }
        for w in self.wp_next.iter_mut() {
            *w = if *w == NONE { NONE } else { *w - k };
        }
    }

    /// Index of the phase containing `t` (clamped: `t < 0` gives 0, `t >=` plan end gives
    /// the last phase), starting the search at `hint`. O(1) when `hint` is within a few
    /// phases of the answer, O(log N) otherwise. Zero-length phases are never returned
    /// for `t` inside the plan. NaN `t` returns the (clamped) hint.
    pub fn phase_at(&self, t: f64, hint: usize) -> usize {
        let n = self.len();
        if n == 0 {
            return 0;
        }
        let hint = hint.min(n - 1);
        if t.is_nan() {
            return hint;
        }
        if t < self.starts[0] {
            return 0;
        }
        if t >= self.starts[n] {
            return n - 1;
        }
        // Here starts[0] <= t < starts[n]: with monotone starts walking stays in 0..n.
        let mut j = hint;
        for _ in 0..4 {
            if t < self.starts[j] {
                if j == 0 {
                    break; // only with non-monotone starts (invalid plan)
                }
                j -= 1;
            } else if t >= self.starts[j + 1] {
                j += 1;
                if j >= n {
                    break; // only with non-monotone starts (invalid plan)
                }
            } else {
                return j;
            }
        }
        self.starts[..n]
            .partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(n - 1)
    }

    /// Phases carrying the CoM height waypoints around phase `j`: the last `k < j` and the
    /// first `k >= j` with `com_height` set (`None` = the initial height / no later
    /// waypoint). O(1) from the cache; falls back to a scan if `plan` does not match it.
    pub fn waypoints_around(&self, plan: &Plan, j: usize) -> (Option<usize>, Option<usize>) {
        let has = |k: usize| plan.phases.get(k).is_some_and(|p| p.com_height.is_some());
        let opt = |k: usize| (k != NONE).then_some(k);
        if let (Some(&p), Some(&q)) = (self.wp_prev.get(j), self.wp_next.get(j)) {
            if self.wp_prev.len() == plan.phases.len() && (p == NONE || has(p)) && (q == NONE || has(q)) {
                return (opt(p), opt(q));
            }
        }
        let n = plan.phases.len();
        let prev = (0..j.min(n)).rev().find(|&k| has(k));
        let next = (j..n).find(|&k| has(k));
        (prev, next)
    }
}
