//! The six actuated joints by name and kind, in the project's fixed order (the joint part of
//! the generalized coordinates, `q[3..9]`).

use serde::{Deserialize, Serialize};

/// One of the six actuated joints, in the project's fixed order
/// [hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum JointName {
    /// Right hip (thigh relative to trunk).
    HipR,
    /// Right knee (shin relative to thigh).
    KneeR,
    /// Right ankle (foot relative to shin).
    AnkleR,
    /// Left hip.
    HipL,
    /// Left knee.
    KneeL,
    /// Left ankle.
    AnkleL,
}

impl JointName {
    /// The six joints in order.
    pub const ALL: [JointName; 6] = [
        JointName::HipR,
        JointName::KneeR,
        JointName::AnkleR,
        JointName::HipL,
        JointName::KneeL,
        JointName::AnkleL,
    ];

    /// Lower-case label: `hip_r`, `knee_r`, `ankle_r`, `hip_l`, `knee_l`, `ankle_l`.
    pub fn name(self) -> &'static str {
        match self {
            JointName::HipR => "hip_r",
            JointName::KneeR => "knee_r",
            JointName::AnkleR => "ankle_r",
            JointName::HipL => "hip_l",
            JointName::KneeL => "knee_l",
            JointName::AnkleL => "ankle_l",
        }
    }

    /// Position in [`JointName::ALL`] (0..6).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Hip, knee or ankle.
    pub fn kind(self) -> JointKind {
        JointKind::ALL[self.index() % 3]
    }
}

/// A joint regardless of the leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum JointKind {
    /// Hip.
    Hip,
    /// Knee.
    Knee,
    /// Ankle.
    Ankle,
}

impl JointKind {
    /// The three kinds in order.
    pub const ALL: [JointKind; 3] = [JointKind::Hip, JointKind::Knee, JointKind::Ankle];

    /// Lower-case label: `hip`, `knee`, `ankle`.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Hip => "hip",
            JointKind::Knee => "knee",
            JointKind::Ankle => "ankle",
        }
    }

    /// The right and left joint of this kind.
    pub fn joints(self) -> [JointName; 2] {
        let i = self as usize;
        [JointName::ALL[i], JointName::ALL[i + 3]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_labels_and_kinds() {
        let names = JointName::ALL.map(JointName::name);
        assert_eq!(
            names,
            ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"]
        );
        for (i, j) in JointName::ALL.iter().enumerate() {
            assert_eq!(j.index(), i);
        }
        assert_eq!(JointName::AnkleL.kind(), JointKind::Ankle);
        assert_eq!(
            JointKind::Knee.joints(),
            [JointName::KneeR, JointName::KneeL]
        );
        assert_eq!(
            JointKind::ALL.map(JointKind::name),
            ["hip", "knee", "ankle"]
        );
    }
}
