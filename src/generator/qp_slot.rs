//! The force-distribution QP as a member of the (cloneable, serialisable) generator state.
//!
//! The clarabel solver inside [`Distributor`] is a cache: a clone or a deserialised
//! generator starts with an empty one, built again at the next QP of a contact
//! configuration, with the friction coefficient taken from the parameters in force.

use super::distribution::{DistributionSettings, Distributor};

/// Owns the distributor; clones and deserialises to a fresh one with the same settings.
pub struct QpSlot(pub Distributor);

impl QpSlot {
    /// A distributor with default settings and friction `mu` (validated by `Params`).
    pub fn with_friction(mu: f64) -> Self {
        let settings = DistributionSettings { friction: mu, ..Default::default() };
        match Distributor::new(settings) {
            Ok(d) => QpSlot(d),
            // Params::validate guarantees mu > 0 and finite; fall back to the defaults.
            Err(_) => QpSlot(Distributor::new(DistributionSettings::default()).unwrap_or_else(|_| unreachable!())),
        }
    }

    /// Make sure the settings follow the parameters (after a change or a deserialisation).
    pub fn sync(&mut self, mu: f64) {
        if self.0.settings().friction.to_bits() != mu.to_bits() {
            *self = QpSlot::with_friction(mu);
        }
    }
}

impl Clone for QpSlot {
    fn clone(&self) -> Self {
        QpSlot::with_friction(self.0.settings().friction)
    }
}

impl Default for QpSlot {
    fn default() -> Self {
        QpSlot::with_friction(DistributionSettings::default().friction)
    }
}

impl std::fmt::Debug for QpSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}
