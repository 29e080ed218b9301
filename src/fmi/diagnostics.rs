//! What an instance reports besides its outputs, and never puts into an FMU state: the
//! wall-clock compute times of `fmi2DoStep` (`computeTime`, `computeTimeMax`) and the
//! warnings it logs once per occasion (category `logStatusWarning`; the step itself still
//! returns fmi2OK, the computation being valid):
//!
//! * a limb whose measured normal force pulls on its surface (below −`contactThreshold`,
//!   e.g. a toe scraping the side of a block): taken as "not in contact", once per contact
//!   episode of the limb;
//! * the landing-offset input outside its range, clamped (once while it stays outside);
//! * a phase that ended at its maximum duration without its contact (every time), the first
//!   time with the hint that the `measured.*` inputs may be unconnected.

use super::logger::Logger;
use crate::generator::limb::{Limb, LIMB_COUNT};
use crate::generator::{Output, MAX_LANDING_OFFSET, MAX_LANDING_RISE};

/// Compute times \[µs\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Of the last `fmi2DoStep`.
    pub last_us: f64,
    /// Largest since instantiation or the last reset.
    pub max_us: f64,
}

impl Diagnostics {
    /// Record one step's compute time.
    pub fn record(&mut self, us: f64) {
        self.last_us = us;
        self.max_us = self.max_us.max(us);
    }
}

/// What has been warned about.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Warnings {
    /// Per limb: its pulling force was reported in its current contact episode.
    pulling: [bool; LIMB_COUNT],
    /// The planned contact of each limb at the last cycle (a new episode resets `pulling`).
    in_contact: [bool; LIMB_COUNT],
    /// The landing offset is being clamped (reported when it starts).
    clamping: bool,
    /// A missed contact has been reported once (the hint goes with the first).
    missed_once: bool,
    /// The velocity command is being clamped (reported when it starts).
    command_clamping: bool,
}

impl Warnings {
    /// Log what cycle output `o` calls for (`threshold`: the contact threshold \[N\]).
    pub fn after_cycle(&mut self, logger: &Logger, o: &Output, sensing: bool, threshold: f64) {
        for l in Limb::ALL {
            let i = l.index();
            let lo = &o.limbs[i];
            if lo.in_contact != self.in_contact[i] {
                self.in_contact[i] = lo.in_contact;
                self.pulling[i] = false;
            }
            if sensing && lo.normal_force < -threshold && !self.pulling[i] {
                self.pulling[i] = true;
                logger.warning_with(|| {
                    format!(
                        "t = {:?} s: the measured normal force of `{}` is {:?} N, pulling on its surface (e.g. a toe \
                         scraping the side of a block): taken as not in contact",
                        o.time,
                        l.fmi_name(),
                        lo.normal_force
                    )
                });
            }
        }
        let clamped = o.notices.landing_offset_clamped;
        if clamped && !self.clamping {
            logger.warning_with(|| {
                format!(
                    "t = {:?} s: input `modification.nextLandingOffset` is outside its range (horizontal norm <= \
                     {MAX_LANDING_OFFSET} m, |z| <= {MAX_LANDING_RISE} m) and is clamped to it",
                    o.time
                )
            });
        }
        self.clamping = clamped;
        let clamped = o.notices.command_clamped;
        if clamped && !self.command_clamping {
            logger.warning_with(|| {
                format!(
                    "t = {:?} s: the velocity command (`command.velocity.*`, `command.yawRate`) is outside the step \
                     limits (`step.maxForward`, `step.maxBackward`, `step.maxSideways`, `step.maxTurn` over the step \
                     duration) and is clamped to them",
                    o.time
                )
            });
        }
        self.command_clamping = clamped;
        if let Some((mode, at)) = o.notices.command_switch {
            logger.event(|| {
                format!(
                    "t = {:?} s: `command.mode` = {} takes effect at the step boundary t = {at:?} s",
                    o.time,
                    mode.code()
                )
            });
        }
        if let Some(m) = o.notices.missed_contact {
            let first = !self.missed_once;
            self.missed_once = true;
            logger.warning_with(|| {
                let limbs: Vec<&str> = Limb::ALL
                    .iter()
                    .filter(|l| m.limbs[l.index()])
                    .map(|l| l.fmi_name())
                    .collect();
                let mut msg = format!(
                    "t = {:?} s: phase {} ended at its maximum duration without the contact of {} (planned end {:?} s, \
                     extended to {:?} s); missedContacts = {}",
                    o.time,
                    m.phase,
                    limbs.join(", "),
                    m.planned_end,
                    m.end,
                    o.missed_contacts
                );
                if first {
                    msg.push_str(
                        ". With contactSensing = true the contacts come from the `<limb>.measured.force.*` inputs: \
                         they may be unconnected (all zero); set contactSensing = false to run the plan open-loop",
                    );
                }
                msg
            });
        }
    }
}
