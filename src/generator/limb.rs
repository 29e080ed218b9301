//! The four limbs the generator knows, with stable names.

use serde::Deserialize;

/// Number of limbs the generator tracks (two feet, two hands).
pub const LIMB_COUNT: usize = 4;

/// A limb that may make contact with the environment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limb {
    /// Left foot (plan name `left_foot`, FMU prefix `leftFoot`).
    LeftFoot,
    /// Right foot (plan name `right_foot`, FMU prefix `rightFoot`).
    RightFoot,
    /// Left hand (plan name `left_hand`, FMU prefix `leftHand`).
    LeftHand,
    /// Right hand (plan name `right_hand`, FMU prefix `rightHand`).
    RightHand,
}

impl Limb {
    /// All limbs in index order.
    pub const ALL: [Limb; LIMB_COUNT] = [Limb::LeftFoot, Limb::RightFoot, Limb::LeftHand, Limb::RightHand];

    /// Position of this limb in per-limb arrays.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The name used in plan files (`left_foot`, ...).
    pub const fn plan_name(self) -> &'static str {
        match self {
            Limb::LeftFoot => "left_foot",
            Limb::RightFoot => "right_foot",
            Limb::LeftHand => "left_hand",
            Limb::RightHand => "right_hand",
        }
    }

    /// The prefix used for FMU variable names (`leftFoot`, ...).
    pub const fn fmi_name(self) -> &'static str {
        match self {
            Limb::LeftFoot => "leftFoot",
            Limb::RightFoot => "rightFoot",
            Limb::LeftHand => "leftHand",
            Limb::RightHand => "rightHand",
        }
    }
}

impl std::fmt::Display for Limb {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.plan_name())
    }
}
